#include "footsteps/ceres_timing.h"

#include <ceres/ceres.h>

#include <chrono>
#include <cmath>
#include <memory>

namespace steplab::footsteps {

namespace {

// Residuals of free step j over the durations Δt_0..Δt_j.
struct StepResidual {
  const TimingProblem* problem;
  int j;
  const double* weight;  // penalty weight w, changed between rounds

  template <typename T>
  bool operator()(T const* const* durations, T* r) const {
    T t_j = T(problem->anchor.t_impact_s);
    for (int i = 0; i <= j; ++i) t_j += durations[i][0];
    const T t_prev = t_j - durations[j][0];
    T dt, dx[2], dth;
    problem->StepQuantities(j, t_prev, t_j, &dt, dx, &dth);
    const PlannerSettings& s = problem->settings;
    const double sqrt_w = std::sqrt(*weight);
    r[0] = T(std::sqrt(s.k_t)) / dt;
    r[1] = T(std::sqrt(s.k_x)) * dx[0];
    r[2] = T(std::sqrt(s.k_x)) * dx[1];
    using std::sqrt;
    const T dist = sqrt(dx[0] * dx[0] + dx[1] * dx[1]);
    r[3] = dist > T(s.d_max_m) ? T(sqrt_w) * (dist - T(s.d_max_m)) : T(0.0) * dist;
    const T turn = dth < T(0.0) ? -dth : dth;
    r[4] = turn > T(s.theta_max_rad) ? T(sqrt_w) * (turn - T(s.theta_max_rad)) : T(0.0) * turn;
    return true;
  }
};

// √w · max(0, t_arrival − t_j) over Δt_0..Δt_j.
struct ArrivalResidual {
  const TimingProblem* problem;
  int j;
  const double* weight;

  template <typename T>
  bool operator()(T const* const* durations, T* r) const {
    T t_j = T(problem->anchor.t_impact_s);
    for (int i = 0; i <= j; ++i) t_j += durations[i][0];
    const T early = T(problem->arrival_time_s) - t_j;
    r[0] = early > T(0.0) ? T(std::sqrt(*weight)) * early : T(0.0) * early;
    return true;
  }
};

constexpr int kStride = 4;

}  // namespace

TimingSolution OptimizeTimingCeres(const TimingProblem& problem,
                                   const std::vector<double>& initial_times,
                                   const CeresTimingOptions& options) {
  CheckTimingProblem(problem, initial_times);
  const auto start = std::chrono::steady_clock::now();
  const int m = problem.num_free();
  const PlannerSettings& s = problem.settings;
  std::vector<double> durations(m);
  for (int j = 0; j < m; ++j) {
    const double prev = j == 0 ? problem.anchor.t_impact_s : initial_times[j - 1];
    // Start inside the box (the greedy start is; this guards other starts).
    durations[j] = std::min(std::max(initial_times[j] - prev, s.t_min_s), s.t_max_s);
  }
  double weight = 1e2;

  ceres::Problem::Options problem_options;
  ceres::Problem cp(problem_options);
  for (int j = 0; j < m; ++j) {
    cp.AddParameterBlock(&durations[j], 1);
    cp.SetParameterLowerBound(&durations[j], 0, s.t_min_s);
    cp.SetParameterUpperBound(&durations[j], 0, s.t_max_s);
  }
  for (int j = 0; j < m; ++j) {
    auto* cost = new ceres::DynamicAutoDiffCostFunction<StepResidual, kStride>(
        new StepResidual{&problem, j, &weight});
    std::vector<double*> blocks;
    for (int i = 0; i <= j; ++i) {
      cost->AddParameterBlock(1);
      blocks.push_back(&durations[i]);
    }
    cost->SetNumResiduals(5);
    cp.AddResidualBlock(cost, nullptr, blocks);
  }
  if (problem.closed) {
    const int j = std::max(0, m - 2);
    auto* cost = new ceres::DynamicAutoDiffCostFunction<ArrivalResidual, kStride>(
        new ArrivalResidual{&problem, j, &weight});
    std::vector<double*> blocks;
    for (int i = 0; i <= j; ++i) {
      cost->AddParameterBlock(1);
      blocks.push_back(&durations[i]);
    }
    cost->SetNumResiduals(1);
    cp.AddResidualBlock(cost, nullptr, blocks);
  }

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations_per_round;
  so.function_tolerance = 1e-14;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-12;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;

  TimingSolution out;
  auto times_of = [&]() {
    std::vector<double> t(m);
    double acc = problem.anchor.t_impact_s;
    for (int j = 0; j < m; ++j) t[j] = acc += durations[j];
    return t;
  };
  bool usable = true;
  std::string status;
  for (; weight <= 1e12; weight *= 1e2) {
    ceres::Solver::Summary summary;
    ceres::Solve(so, &cp, &summary);
    out.iterations += static_cast<int>(summary.iterations.size());
    status = ceres::TerminationTypeToString(summary.termination_type);
    usable = summary.IsSolutionUsable();
    if (!usable) break;
    if (problem.Violation(times_of()).Largest() <= options.tolerance) break;
  }
  // Ceres projects its steps onto the box, and the trust region collapses
  // when a step pushes against a bound (seen on the turning walk, 1e-5 of the
  // cost short of Ipopt's optimum). Polish: hold the durations at a bound
  // fixed and solve for the others, then once more with all free (Ceres only
  // accepts decreases, so neither pass can make the solution worse).
  if (usable) {
    std::vector<int> held;
    for (int j = 0; j < m; ++j) {
      const double d = durations[j];
      if (d - s.t_min_s < 1e-10 || s.t_max_s - d < 1e-10) held.push_back(j);
    }
    if (!held.empty() && static_cast<int>(held.size()) < m) {
      for (int j : held) cp.SetParameterBlockConstant(&durations[j]);
      for (int pass = 0; pass < 2 && usable; ++pass) {
        ceres::Solver::Summary summary;
        ceres::Solve(so, &cp, &summary);
        out.iterations += static_cast<int>(summary.iterations.size());
        usable = summary.IsSolutionUsable();
        status = ceres::TerminationTypeToString(summary.termination_type);
        for (int j : held) cp.SetParameterBlockVariable(&durations[j]);
      }
    }
  }
  out.impact_times_s = times_of();
  out.status = status;
  out.converged = usable && problem.Violation(out.impact_times_s).Largest() <= options.tolerance;
  out.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace steplab::footsteps
