// A short constrained LIP trajectory (sagittal axis), written as a steplab
// formulation and solved by Ipopt:
//
//   state s_k = (x_c, ẋ_c, x_z)_k, k = 0..N     (CoM position, velocity, ZMP)
//   input u_k = ẋ_z over [kδ, (k+1)δ), k = 0..N−1 (ZMP velocity)
//   dynamics  s_{k+1} = A s_k + B u_k   exact discretisation of
//             ẍ_c = η²(x_c − x_z), η = sqrt(g/h)  (docs/../formulations.md §1)
//   s_0 fixed: the robot was pushed, ẋ_c(0) = 0.3 m/s with the ZMP at 0
//   ZMP in the support foot: |x_z − c_k| ≤ d_z/2, the foot moving from 0 to
//             0.25 m when a step lands at t = 0.5 s
//   terminal  ξ_N = x_z,N (the DCM ends on the ZMP: the motion is captured)
//   cost      ½ Σ u_k²
//
// Printed: one row per sample, and the largest deviation of the discrete
// states from a fine RK4 integration of the continuous LIP driven by the
// same piecewise-linear ZMP (the discretisation is exact, so only the
// integrator's error remains).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <vector>

#include "model/problem.h"
#include "solvers/registry.h"

namespace {

using steplab::model::SparseMatrix;

constexpr int kSamples = 20;         // N
constexpr double kDelta_s = 0.05;    // δ
constexpr double kGravity = 9.81;    // m/s²
constexpr double kComHeight_m = 0.75;
constexpr double kFootHalfLength_m = 0.05;  // d_z/2
constexpr double kStepTime_s = 0.5;
constexpr double kStepLength_m = 0.25;
constexpr double kPushVelocity_mps = 0.3;

double FootCentre_m(double t_s) { return t_s < kStepTime_s - 1e-9 ? 0.0 : kStepLength_m; }

}  // namespace

int main() {
  using namespace steplab;
  try {
    const int N = kSamples;
    const double eta = std::sqrt(kGravity / kComHeight_m);
    const double ch = std::cosh(eta * kDelta_s), sh = std::sinh(eta * kDelta_s);
    Eigen::Matrix3d A;
    A << ch, sh / eta, 1 - ch,  //
        eta * sh, ch, -eta * sh,  //
        0, 0, 1;
    const Eigen::Vector3d B(kDelta_s - sh / eta, 1 - ch, kDelta_s);

    model::Problem problem;
    // State bounds: s_0 fixed; the ZMP entries x_z,k (k ≥ 1) inside the foot.
    const int ns = 3 * (N + 1);
    Eigen::VectorXd lo = Eigen::VectorXd::Constant(ns, -model::kInfinity);
    Eigen::VectorXd up = Eigen::VectorXd::Constant(ns, model::kInfinity);
    const Eigen::Vector3d s0(0.0, kPushVelocity_mps, 0.0);
    lo.head(3) = up.head(3) = s0;
    for (int k = 1; k <= N; ++k) {
      const double c = FootCentre_m(k * kDelta_s);
      lo[3 * k + 2] = c - kFootHalfLength_m;
      up[3 * k + 2] = c + kFootHalfLength_m;
    }
    Eigen::VectorXd initial = Eigen::VectorXd::Zero(ns);
    initial.head(3) = s0;
    const auto state = problem.AddVariables("state", ns, lo, up, initial);
    const auto zmp_velocity = problem.AddVariables("zmp_velocity", N);

    // Dynamics: s_{k+1} − A s_k − B u_k = 0 over x_local = [state; zmp_velocity].
    std::vector<Eigen::Triplet<double>> t;
    for (int k = 0; k < N; ++k)
      for (int i = 0; i < 3; ++i) {
        const int row = 3 * k + i;
        t.emplace_back(row, 3 * (k + 1) + i, 1.0);
        for (int j = 0; j < 3; ++j)
          if (A(i, j) != 0) t.emplace_back(row, 3 * k + j, -A(i, j));
        t.emplace_back(row, ns + k, -B[i]);
      }
    SparseMatrix dynamics(3 * N, ns + N);
    dynamics.setFromTriplets(t.begin(), t.end());
    problem.AddLinearConstraint("lip_dynamics", {state, zmp_velocity}, dynamics,
                                Eigen::VectorXd::Zero(3 * N), Eigen::VectorXd::Zero(3 * N));
    // Capture: x_c,N + ẋ_c,N / η − x_z,N = 0.
    SparseMatrix capture(1, ns);
    capture.insert(0, 3 * N) = 1.0;
    capture.insert(0, 3 * N + 1) = 1.0 / eta;
    capture.insert(0, 3 * N + 2) = -1.0;
    capture.makeCompressed();
    problem.AddLinearConstraint("capture", {state}, capture, Eigen::VectorXd::Zero(1),
                                Eigen::VectorXd::Zero(1));
    SparseMatrix effort(N, N);
    effort.setIdentity();
    problem.AddQuadraticCost("zmp_velocity_effort", {zmp_velocity}, effort,
                             Eigen::VectorXd::Zero(N));

    // Ipopt relaxes bounds by bound_relax_factor (1e-8 relative) and moves the
    // result back inside them at the end, which leaves the dynamics rows off
    // by ~1e-8 (amplified along the unstable LIP to ~3e-7 m). Exactly feasible
    // trajectories need it off; steplab passes the option through unchanged.
    auto solver = solvers::MakeSolver("ipopt", {{"bound_relax_factor", 0.0}});
    model::Solution solution;
    solver->Solve(problem, &solution);
    const auto s = model::BlockValue(problem, solution, "state");
    const auto u = model::BlockValue(problem, solution, "zmp_velocity");

    std::printf("LIP trajectory: %s, %d variables, %d rows, eta = %.4f 1/s, delta = %.3f s\n",
                model::ToString(problem.type()), problem.num_variables(), problem.nlp_num_rows(),
                eta, kDelta_s);
    std::printf("status %s (%s), %d iterations, cost %.6f\n", model::ToString(solution.status),
                solution.solver_status, solution.iterations, solution.objective);
    std::printf("\n  k   t[s]   com[m]  comdot[m/s]  zmp[m]   dcm[m]   foot[m]  zmpdot[m/s]\n");
    for (int k = 0; k <= N; ++k) {
      const double xc = s[3 * k], vc = s[3 * k + 1], xz = s[3 * k + 2];
      std::printf(" %2d  %5.2f  %7.4f  %8.4f   %7.4f  %7.4f  %6.3f", k, k * kDelta_s, xc, vc, xz,
                  xc + vc / eta, FootCentre_m(k * kDelta_s));
      if (k < N) std::printf("  %9.4f", u[k]);
      std::printf("\n");
    }

    // RK4 of ẍ_c = η²(x_c − x_z) with x_z(t) = x_z,k + u_k (t − kδ).
    const int substeps = 200;
    const double h = kDelta_s / substeps;
    double xc = s0[0], vc = s0[1], max_error = 0;
    for (int k = 0; k < N; ++k) {
      for (int j = 0; j < substeps; ++j) {
        const double t0 = j * h;
        auto zmp = [&](double tau) { return s[3 * k + 2] + u[k] * tau; };
        auto acc = [&](double x, double tau) { return eta * eta * (x - zmp(tau)); };
        const double k1x = vc, k1v = acc(xc, t0);
        const double k2x = vc + 0.5 * h * k1v, k2v = acc(xc + 0.5 * h * k1x, t0 + 0.5 * h);
        const double k3x = vc + 0.5 * h * k2v, k3v = acc(xc + 0.5 * h * k2x, t0 + 0.5 * h);
        const double k4x = vc + h * k3v, k4v = acc(xc + h * k3x, t0 + h);
        xc += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
        vc += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      }
      max_error = std::max({max_error, std::abs(xc - s[3 * (k + 1)]),
                            std::abs(vc - s[3 * (k + 1) + 1])});
    }
    std::printf("\nmax |discrete − RK4| over the horizon: %.2e (m, m/s)\n", max_error);
    std::printf("residuals: primal %.1e  dual %.1e  gap %.1e\n", solution.primal_residual,
                solution.dual_residual, solution.duality_gap);
    return model::IsSuccess(solution.status) ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "example_lip_trajectory: %s\n", e.what());
    return 2;
  }
}
