// The primal-dual active-set solver (primal_dual_active_set_solver.h):
// convergence without the fallback where PDAS applies, the fallback (and its
// count) where it does not, warm starts from duals and from a horizon shift,
// merged bound rows.
#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <vector>

#include "model/problem.h"
#include "qp/dense_active_set_solver.h"
#include "qp/primal_dual_active_set_solver.h"
#include "qp/qp_problem.h"
#include "qp/qp_solvers.h"
#include "test_problems.h"

namespace steplab::qp {
namespace {

using model::SolveStatus;
using testing::kInf;

bool FellBack(const QpResult& r) { return std::strstr(r.detail, "fallback") != nullptr; }

TEST(Pdas, BoundsAndRowsConvergeWithoutFallback) {
  for (const model::QpData& qp : {testing::BoxQp(), testing::InequalityQp(),
                                  testing::EqualityQp()}) {
    PrimalDualActiveSetSolver solver;
    solver.Setup(qp);
    QpResult r;
    ASSERT_EQ(solver.Solve(qp, &r), SolveStatus::kSolved) << r.detail;
    EXPECT_FALSE(FellBack(r)) << r.detail;
    EXPECT_FALSE(solver.fell_back());
    EXPECT_EQ(solver.fallbacks(), 0);
    EXPECT_LE(r.residuals.dual, 1e-9);
  }
}

// Infeasible and unbounded problems end in the fallback, whose certificates
// give the status; the fallback is counted and named.
TEST(Pdas, InfeasibleProblemsGoToTheFallback) {
  const model::QpData qp = testing::PrimalInfeasibleQp();
  PrimalDualActiveSetSolver solver;
  solver.Setup(qp);
  QpResult r;
  EXPECT_EQ(solver.Solve(qp, &r), SolveStatus::kPrimalInfeasible);
  EXPECT_TRUE(FellBack(r)) << r.detail;
  EXPECT_TRUE(solver.fell_back());
  EXPECT_EQ(solver.fallbacks(), 1);
  EXPECT_EQ(solver.Solve(qp, &r), SolveStatus::kPrimalInfeasible);
  EXPECT_EQ(solver.fallbacks(), 2);
  // Bounds that contradict each other (x0 ≥ 1 and x0 ≤ 0 as two rows).
  model::QpData bounds = testing::BoxQp();
  bounds.A = testing::Sparse(4, 3, {{0, 0, 1}, {1, 1, 1}, {2, 2, 1}, {3, 0, -2}});
  bounds.l = Eigen::Vector4d(1, -1, -1, 0);
  bounds.u = Eigen::Vector4d(2, 1, 1, kInf);  // −2 x0 ≥ 0: x0 ≤ 0
  PrimalDualActiveSetSolver s2;
  s2.Setup(bounds);
  EXPECT_EQ(s2.Solve(bounds, &r), SolveStatus::kPrimalInfeasible);
  EXPECT_NE(std::string(r.detail).find("inconsistent variable bounds"), std::string::npos);
}

// Several bound rows on one variable, with negative and non-unit
// coefficients: merged into the tightest bound, duals on the right row.
TEST(Pdas, MergesBoundRows) {
  model::QpData qp = testing::BoxQp();  // x = (1, −1, 0.5) with −1 ≤ x ≤ 1
  qp.A = testing::Sparse(5, 3, {{0, 0, 1}, {1, 1, 1}, {2, 2, 1}, {3, 0, -4}, {4, 1, 2}});
  qp.l = (Eigen::VectorXd(5) << -1, -1, -1, -3.2, -1.5).finished();  // x0 ≤ 0.8, x1 ≥ −0.75
  qp.u = (Eigen::VectorXd(5) << 1, 1, 1, kInf, kInf).finished();
  PrimalDualActiveSetSolver solver;
  solver.Setup(qp);
  EXPECT_EQ(solver.num_general_rows(), 0);
  QpResult r;
  ASSERT_EQ(solver.Solve(qp, &r), SolveStatus::kSolved) << r.detail;
  EXPECT_FALSE(FellBack(r));
  EXPECT_NEAR(r.x[0], 0.8, 1e-12);
  EXPECT_NEAR(r.x[1], -0.75, 1e-12);
  EXPECT_NEAR(r.x[2], 0.5, 1e-12);
  EXPECT_EQ(r.y[0], 0.0);
  EXPECT_LT(r.y[3], 0.0);  // −4 x0 ≥ −3.2: lower side of row 3
  EXPECT_LT(r.y[4], 0.0);
  const model::QpResiduals res = model::ComputeQpResiduals(qp, r.x, r.y);
  EXPECT_LE(res.dual, 1e-12);
  EXPECT_LE(res.gap, 1e-12);
}

TEST(Pdas, WarmStartFromItsOwnDualsTakesOneIteration) {
  const model::QpData qp = testing::RandomQp(40, 30, 40, 5);
  PrimalDualActiveSetSolver solver;
  solver.Setup(qp);
  QpResult cold, warm;
  ASSERT_EQ(solver.Solve(qp, &cold), SolveStatus::kSolved) << cold.detail;
  ASSERT_FALSE(FellBack(cold)) << cold.detail;
  ASSERT_GT(cold.iterations, 1);
  solver.SetWarmStartFromDuals(cold.y);
  ASSERT_EQ(solver.Solve(qp, &warm), SolveStatus::kSolved);
  EXPECT_EQ(warm.iterations, 1);
  EXPECT_NEAR((warm.x - cold.x).lpNorm<Eigen::Infinity>(), 0.0, 1e-9);
  // The last final set is the default start, too.
  ASSERT_EQ(solver.Solve(qp, &warm), SolveStatus::kSolved);
  EXPECT_EQ(warm.iterations, 1);
  PdasSettings off;
  off.warm_start = false;
  solver.set_settings(off);
  ASSERT_EQ(solver.Solve(qp, &warm), SolveStatus::kSolved);
  EXPECT_EQ(warm.iterations, cold.iterations);
  EXPECT_THROW(solver.SetWarmStartFromDuals(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

// The moving-box MPC of test_problems.h along 60 ticks: the shift warm start
// (SetWarmStartShift, as IsmpcController calls it) needs fewer iterations
// than cold starts, and every tick matches the dense solver.
TEST(Pdas, ShiftedMpcWithTheShiftWarmStart) {
  testing::ShiftedMpc warm_mpc(40), cold_mpc(40);
  PrimalDualActiveSetSolver warm, cold;
  DenseActiveSetSolver dense;
  warm_mpc.Tick(0);
  warm.Setup(warm_mpc.qp);
  cold.Setup(warm_mpc.qp);
  dense.Setup(warm_mpc.qp);
  PdasSettings off;
  off.warm_start = false;
  cold.set_settings(off);
  std::vector<int> row_from, column_from;
  warm_mpc.ShiftMaps(&row_from, &column_from);
  QpResult rw, rc, rd;
  int warm_iterations = 0, cold_iterations = 0;
  for (int t = 0; t < 60; ++t) {
    warm_mpc.Tick(t);
    cold_mpc.z0 = warm_mpc.z0;
    cold_mpc.Tick(t);
    if (t > 0) warm.SetWarmStartShift(row_from, column_from);
    ASSERT_EQ(warm.Solve(warm_mpc.qp, &rw), SolveStatus::kSolved) << t;
    ASSERT_EQ(cold.Solve(cold_mpc.qp, &rc), SolveStatus::kSolved) << t;
    ASSERT_EQ(dense.Solve(warm_mpc.qp, &rd), SolveStatus::kSolved) << t;
    EXPECT_FALSE(FellBack(rw)) << t << " " << rw.detail;
    EXPECT_NEAR(rw.objective, rd.objective, 1e-6 * std::max(1.0, std::abs(rd.objective))) << t;
    EXPECT_NEAR(rc.objective, rd.objective, 1e-6 * std::max(1.0, std::abs(rd.objective))) << t;
    if (t > 0) {
      warm_iterations += rw.iterations;
      cold_iterations += rc.iterations;
    }
    warm_mpc.Advance(rw.x);
  }
  std::printf("shifted MPC, 59 ticks: pdas warm %d, cold %d iterations\n", warm_iterations,
              cold_iterations);
  EXPECT_LT(warm_iterations, cold_iterations);
  EXPECT_EQ(warm.fallbacks(), 0);
  EXPECT_THROW(warm.SetWarmStartShift({0}, column_from), std::invalid_argument);
}

TEST(Pdas, RejectsAChangedPatternAndNaN) {
  PrimalDualActiveSetSolver solver;
  model::QpData qp = testing::InequalityQp();
  solver.Setup(qp);
  QpResult r;
  EXPECT_THROW(solver.Solve(testing::EqualityQp(), &r), std::invalid_argument);
  qp.q[0] = std::nan("");
  EXPECT_EQ(solver.Solve(qp, &r), SolveStatus::kInvalidProblem);
}

// check_convexity: 1 (default) checks the first Solve of a structure and,
// later, P whenever a KKT factorisation has a variable pivot of the wrong
// sign; 2 every Solve whose P changed. NonConvexQp's negative direction
// (x1) is free at the start of the second Solve: both reject it.
TEST(Pdas, ConvexityCheckedOnTheFirstSolveOrOnEveryChange) {
  const model::QpData bad = testing::NonConvexQp();
  model::QpData good = bad;
  good.P.coeffRef(1, 1) = 1.0;
  for (int check : {0, 1, 2}) {
    PdasSettings s;
    s.check_convexity = check;
    PrimalDualActiveSetSolver solver(s);
    solver.Setup(bad);
    QpResult r;
    const SolveStatus first = solver.Solve(bad, &r);
    if (check == 0) {
      EXPECT_NE(first, SolveStatus::kInvalidProblem);  // never checked: documented
      continue;
    }
    EXPECT_EQ(first, SolveStatus::kInvalidProblem) << check;
    EXPECT_NE(r.message.find("not positive semidefinite"), std::string::npos);
    PrimalDualActiveSetSolver later(s);
    later.Setup(good);
    ASSERT_EQ(later.Solve(good, &r), SolveStatus::kSolved) << check;
    EXPECT_EQ(later.Solve(bad, &r), SolveStatus::kInvalidProblem) << check;
    EXPECT_STREQ(r.detail, "non-convex P");
    ASSERT_EQ(later.Solve(good, &r), SolveStatus::kSolved) << check;  // convex again
  }
}

// A QP sequence whose P turns indefinite on a later Solve only on the null
// space of an active general row: P = [1 c; c 1] with the equality
// x0 + x1 = 0 (null space (1, −1): curvature 1 − c; x = (t, −t) with
// t = −0.2 / (1 − c) inside the bounds for c ≤ 0.98). Warm-started with both
// variables free, the KKT factorisation of the first iteration has a
// negative variable pivot; the full check then rejects the QP
// (check_convexity = 1, the default). Had the last solution been at the
// bounds (c = 0.99: both variables fixed), the negative direction would lie
// inside the fixed variables and go unseen (next test).
TEST(Pdas, IndefiniteOnTheNullSpaceOfTheActiveRowsIsRejectedLater) {
  auto qp_with = [](double c) {
    model::QpData qp;
    qp.P = testing::Sparse(2, 2, {{0, 0, 1}, {0, 1, c}, {1, 1, 1}});
    qp.q = Eigen::Vector2d(0.3, -0.1);
    qp.A = testing::Sparse(3, 2, {{0, 0, 1}, {0, 1, 1}, {1, 0, 1}, {2, 1, 1}});
    qp.l = Eigen::Vector3d(0, -10, -10);
    qp.u = Eigen::Vector3d(0, 10, 10);
    return qp;
  };
  PrimalDualActiveSetSolver solver;
  solver.Setup(qp_with(0.5));
  QpResult r;
  for (double c : {0.5, 0.9, 0.95}) ASSERT_EQ(solver.Solve(qp_with(c), &r), SolveStatus::kSolved) << c;
  EXPECT_EQ(solver.Solve(qp_with(2.0), &r), SolveStatus::kInvalidProblem);
  EXPECT_STREQ(r.detail, "non-convex P");
  EXPECT_EQ(solver.fallbacks(), 0);
  EXPECT_EQ(solver.Solve(qp_with(0.5), &r), SolveStatus::kSolved);
}

// What check_convexity = 1 does not see: a negative direction entirely
// inside variables that are fixed at every guess (here x1 with lb = ub) is
// masked out of every KKT factorisation, so only the first Solve's check
// or check_convexity = 2 (every change of P) finds it.
TEST(Pdas, NegativeCurvatureOnFixedVariablesNeedsCheckTwo) {
  auto qp_with = [](double p11) {
    model::QpData qp;
    qp.P = testing::Sparse(2, 2, {{0, 0, 1}, {1, 1, p11}});
    qp.q = Eigen::Vector2d(0.3, -0.1);
    qp.A = testing::Sparse(2, 2, {{0, 0, 1}, {1, 1, 1}});
    qp.l = Eigen::Vector2d(-1, 0.5);
    qp.u = Eigen::Vector2d(1, 0.5);  // x1 fixed
    return qp;
  };
  for (int check : {1, 2}) {
    PdasSettings s;
    s.check_convexity = check;
    PrimalDualActiveSetSolver solver(s);
    solver.Setup(qp_with(1.0));
    QpResult r;
    ASSERT_EQ(solver.Solve(qp_with(1.0), &r), SolveStatus::kSolved);
    const SolveStatus later = solver.Solve(qp_with(-1.0), &r);
    if (check == 2) {
      EXPECT_EQ(later, SolveStatus::kInvalidProblem);
    } else {
      EXPECT_EQ(later, SolveStatus::kSolved);  // not detected: documented
    }
  }
}

// Through the layer: Solution::backend says when the fallback answered,
// PdasFallbacks counts it.
TEST(PdasAdapter, BackendNamesTheFallback) {
  auto solver = MakePdasSolver();
  model::Problem ok;
  BuildProblemFromQp(testing::BoxQp(), &ok);
  model::Solution sol;
  ASSERT_EQ(solver->Solve(ok, &sol), SolveStatus::kSolved);
  EXPECT_STREQ(sol.backend, "pdas");
  EXPECT_EQ(PdasFallbacks(*solver), 0);
  model::Problem bad;
  BuildProblemFromQp(testing::PrimalInfeasibleQp(), &bad);
  model::Solution sol2;
  EXPECT_EQ(solver->Solve(bad, &sol2), SolveStatus::kPrimalInfeasible);
  EXPECT_STREQ(sol2.backend, "pdas(sparse)");
  EXPECT_EQ(PdasFallbacks(*solver), 1);
  EXPECT_EQ(PdasFallbacks(*MakeSparseSolver()), 0);
  EXPECT_THROW(MakePdasSolver({{"pivot_delta", 0.0}}), std::invalid_argument);
  EXPECT_THROW(MakePdasSolver({{"max_iterations", 0}}), std::invalid_argument);
  EXPECT_NE(PdasSolverOptions().Describe().find("refinement_iterations"), std::string::npos);
}

}  // namespace
}  // namespace steplab::qp
