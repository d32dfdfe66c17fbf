#include "footsteps/planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "footsteps/ceres_timing.h"
#include "footsteps/greedy_search.h"
#include "footsteps/ipopt_timing.h"
#include "footsteps/timing_problem.h"

namespace steplab::footsteps {

namespace {

constexpr double kFeasibilityTolerance = 1e-9;

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Largest α ∈ [0, 1] found by bisection with greedy + α(opt − greedy)
// feasible (α = 0, the greedy plan, is).
std::vector<double> RestoreTowards(const TimingProblem& problem, const std::vector<double>& greedy,
                                   const std::vector<double>& opt) {
  auto mix = [&](double a) {
    std::vector<double> t(greedy.size());
    for (size_t i = 0; i < t.size(); ++i) t[i] = greedy[i] + a * (opt[i] - greedy[i]);
    return t;
  };
  double lo = 0, hi = 1;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (problem.Violation(mix(mid)).Largest() <= kFeasibilityTolerance) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return mix(lo);
}

}  // namespace

FootstepPlanner::FootstepPlanner(const PlannerSettings& settings) : settings_(settings) {
  ValidatePlannerSettings(settings_);
}

PlanResult FootstepPlanner::Plan(const WalkRequest& walk, TimingMethod method) {
  if (walk.num_steps < 0) {
    throw std::invalid_argument("WalkRequest: num_steps must be >= 0, got " +
                                std::to_string(walk.num_steps));
  }
  // The two initial feet at the start pose: steps[0] at t_start, steps[1]
  // initial_double_support later (the first swing's clock starts there).
  walk::FootstepPlan base;
  base.double_support_fraction = settings_.double_support_fraction;
  const double pose[3] = {walk.start.x(), walk.start.y(), walk.start_yaw_rad};
  for (walk::Foot foot : {settings_.first_swing_foot, walk::Other(settings_.first_swing_foot)}) {
    double f[3];
    FootFromPose(pose, foot == walk::Foot::kLeft, settings_.ell_m, f);
    walk::Footstep step;
    step.position = {f[0], f[1]};
    step.yaw_rad = f[2];
    step.foot = foot;
    step.t_impact_s =
        walk.t_start_s + (base.steps.empty() ? 0.0 : settings_.initial_double_support_s);
    base.steps.push_back(step);
  }
  return PlanFrom(std::move(base), walk.start, walk.start_yaw_rad, walk, method);
}

PlanResult FootstepPlanner::Replan(const walk::FootstepPlan& current, int last_kept,
                                   const WalkRequest& walk, TimingMethod method) {
  if (last_kept < 1 || last_kept >= current.size()) {
    throw std::invalid_argument(
        "FootstepPlanner::Replan: last_kept = " + std::to_string(last_kept) + " outside [1, " +
        std::to_string(current.size() - 1) + "]");
  }
  walk::FootstepPlan base = current;
  base.steps.resize(last_kept + 1);
  const walk::Footstep& anchor = base.steps.back();
  // The unicycle pose whose foot (seed Eq. 1) is the anchor.
  const double half =
      anchor.foot == walk::Foot::kLeft ? 0.5 * settings_.ell_m : -0.5 * settings_.ell_m;
  const Eigen::Vector2d centre =
      anchor.position - half * Eigen::Vector2d(-std::sin(anchor.yaw_rad), std::cos(anchor.yaw_rad));
  return PlanFrom(std::move(base), centre, anchor.yaw_rad, walk, method);
}

PlanResult FootstepPlanner::PlanFrom(walk::FootstepPlan base, const Eigen::Vector2d& start,
                                     double start_yaw, const WalkRequest& walk,
                                     TimingMethod method) {
  const PlannerSettings& s = settings_;
  const auto t_begin = std::chrono::steady_clock::now();
  const walk::Footstep anchor = base.steps.back();
  PlanResult result;
  result.method = method;
  result.first_planned = base.size();
  // Steps still to plan (< 0: until the walk closes at the goal).
  const int max_new = walk.num_steps > 0 ? std::max(0, 2 + walk.num_steps - base.size()) : -1;
  walk::FootstepPlan plan = base;
  GreedyOutcome greedy;
  if (max_new != 0) {
    trajectory_ = UnicycleTrajectory::Simulate(start, start_yaw, anchor.t_impact_s, walk.goal, s,
                                               2.0 * s.t_max_s + s.sample_time_s);
    greedy = GreedySearch(trajectory_, s, max_new, &plan);
  }
  result.plan = plan;
  result.reached_goal = greedy.reached_goal;
  result.status = "greedy";
  if (plan.size() == base.size()) {  // nothing left to plan
    result.solve_time_s = Seconds(t_begin);
    return result;
  }
  result.cost = result.greedy_cost = PlanCost(plan, s, result.first_planned);
  result.violation = PlanViolation(plan, s, result.first_planned);
  result.solve_time_s = Seconds(t_begin);
  if (method == TimingMethod::kGreedy) return result;

  TimingProblem problem;
  problem.trajectory = &trajectory_;
  problem.settings = s;
  problem.anchor = anchor;
  std::vector<double> greedy_times;
  for (int j = base.size(); j < plan.size(); ++j) {
    problem.feet.push_back(plan.steps[j].foot);
    greedy_times.push_back(plan.steps[j].t_impact_s);
  }
  problem.closed = greedy.reached_goal;
  problem.arrival_time_s = trajectory_.arrival_time_s();

  const auto t_opt = std::chrono::steady_clock::now();
  const TimingSolution sol = method == TimingMethod::kCeres
                                 ? OptimizeTimingCeres(problem, greedy_times)
                                 : OptimizeTimingIpopt(problem, greedy_times);
  std::vector<double> times = sol.impact_times_s;
  std::string status = sol.status;
  if (problem.Violation(times).Largest() > kFeasibilityTolerance) {
    times = RestoreTowards(problem, greedy_times, times);
    status += " (restored)";
  }
  result.iterations = sol.iterations;
  if (problem.Cost(times) <= problem.Cost(greedy_times)) {
    result.plan = problem.ToPlan(base, times);
    result.cost = PlanCost(result.plan, s, result.first_planned);
    result.violation = problem.Violation(times);
  } else {
    status += " (kept greedy)";
    result.violation = problem.Violation(greedy_times);
  }
  result.status = status;
  result.solve_time_s = Seconds(t_opt);
  return result;
}

}  // namespace steplab::footsteps
