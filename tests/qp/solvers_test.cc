// The core QP solvers on QpData: known solutions, random QPs against each
// other and the KKT conditions, infeasibility, non-convexity, bad input.
#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>

#include "model/qp_data.h"
#include "qp/dense_active_set_solver.h"
#include "qp/primal_dual_active_set_solver.h"
#include "qp/sparse_ipm_solver.h"
#include "test_problems.h"

namespace steplab::qp {
namespace {

using model::SolveStatus;
using testing::kInf;

QpResult SolveSparse(const model::QpData& qp, SparseIpmSettings s = {}) {
  SparseIpmSolver solver(s);
  solver.Setup(qp);
  QpResult r;
  solver.Solve(qp, &r);
  return r;
}

QpResult SolveDense(const model::QpData& qp, DenseActiveSetSettings s = {}) {
  DenseActiveSetSolver solver(s);
  solver.Setup(qp);
  QpResult r;
  solver.Solve(qp, &r);
  return r;
}

QpResult SolvePdas(const model::QpData& qp, PdasSettings s = {}) {
  PrimalDualActiveSetSolver solver(s);
  solver.Setup(qp);
  QpResult r;
  solver.Solve(qp, &r);
  return r;
}

void ExpectKkt(const model::QpData& qp, const QpResult& r, double tol) {
  const model::QpResiduals res = model::ComputeQpResiduals(qp, r.x, r.y);
  EXPECT_LE(res.primal, tol);
  EXPECT_LE(res.dual, tol);
  EXPECT_LE(res.gap, tol);
  // Complementarity sign: y > 0 only at an active upper side, y < 0 only at
  // an active lower side.
  const Eigen::VectorXd ax = qp.A * r.x;
  for (int i = 0; i < qp.m(); ++i) {
    if (r.y[i] > 1e-5) {
      EXPECT_NEAR(ax[i], qp.u[i], 1e-4) << "row " << i;
    }
    if (r.y[i] < -1e-5) {
      EXPECT_NEAR(ax[i], qp.l[i], 1e-4) << "row " << i;
    }
  }
}

class BothSolvers : public ::testing::TestWithParam<const char*> {
 protected:
  QpResult Solve(const model::QpData& qp) {
    const std::string name = GetParam();
    return name == "sparse" ? SolveSparse(qp) : (name == "dense" ? SolveDense(qp) : SolvePdas(qp));
  }
};

TEST_P(BothSolvers, InequalityQp) {
  const model::QpData qp = testing::InequalityQp();
  const QpResult r = Solve(qp);
  ASSERT_EQ(r.status, SolveStatus::kSolved);
  EXPECT_NEAR(r.x[0], 0.5, 1e-6);
  EXPECT_NEAR(r.x[1], 0.5, 1e-6);
  EXPECT_NEAR(r.y[0], 0.5, 1e-6);
  EXPECT_NEAR(r.objective, -0.75, 1e-6);
  ExpectKkt(qp, r, 1e-6);
}

TEST_P(BothSolvers, EqualityAndFreeRow) {
  const model::QpData qp = testing::EqualityQp();
  const QpResult r = Solve(qp);
  ASSERT_EQ(r.status, SolveStatus::kSolved);
  EXPECT_NEAR(r.x[0], 0.5, 1e-6);
  EXPECT_NEAR(r.x[1], 0.5, 1e-6);
  EXPECT_NEAR(r.y[0], -1.0, 1e-6);
  EXPECT_EQ(r.y[1], 0.0);
  ExpectKkt(qp, r, 1e-6);
}

TEST_P(BothSolvers, LinearProgram) {
  const model::QpData qp = testing::SmallLp();
  const QpResult r = Solve(qp);
  ASSERT_EQ(r.status, SolveStatus::kSolved);
  EXPECT_NEAR(r.x[0], 1.6, 1e-5);
  EXPECT_NEAR(r.x[1], 1.2, 1e-5);
  EXPECT_NEAR(r.objective, -2.8, 1e-6);
  EXPECT_NEAR(r.y[0], 0.4, 1e-5);
  EXPECT_NEAR(r.y[1], 0.2, 1e-5);
  ExpectKkt(qp, r, 1e-6);
}

TEST_P(BothSolvers, TwoSidedBoundsAndConstant) {
  const model::QpData qp = testing::BoxQp();
  const QpResult r = Solve(qp);
  ASSERT_EQ(r.status, SolveStatus::kSolved);
  EXPECT_NEAR(r.x[0], 1.0, 1e-6);
  EXPECT_NEAR(r.x[1], -1.0, 1e-6);
  EXPECT_NEAR(r.x[2], 0.5, 1e-6);
  EXPECT_NEAR(r.y[0], 1.0, 1e-6);
  EXPECT_NEAR(r.y[1], -1.0, 1e-6);
  EXPECT_NEAR(r.y[2], 0.0, 1e-6);
  EXPECT_NEAR(r.objective, 4.0, 1e-6);
}

TEST_P(BothSolvers, DetectsPrimalInfeasibility) {
  EXPECT_EQ(Solve(testing::PrimalInfeasibleQp()).status, SolveStatus::kPrimalInfeasible);
}

TEST_P(BothSolvers, DetectsDualInfeasibility) {
  EXPECT_EQ(Solve(testing::DualInfeasibleQp()).status, SolveStatus::kDualInfeasible);
}

TEST_P(BothSolvers, RejectsNonConvexP) {
  const QpResult r = Solve(testing::NonConvexQp());
  EXPECT_EQ(r.status, SolveStatus::kInvalidProblem);
  EXPECT_NE(r.message.find("not positive semidefinite"), std::string::npos) << r.message;
}

TEST_P(BothSolvers, RejectsInconsistentDimensions) {
  model::QpData qp = testing::InequalityQp();
  qp.q = Eigen::Vector3d(1, 2, 3);
  if (std::string(GetParam()) == "sparse") {
    SparseIpmSolver s;
    EXPECT_THROW(s.Setup(qp), std::invalid_argument);
  } else if (std::string(GetParam()) == "pdas") {
    PrimalDualActiveSetSolver s;
    EXPECT_THROW(s.Setup(qp), std::invalid_argument);
  } else {
    DenseActiveSetSolver s;
    EXPECT_THROW(s.Setup(qp), std::invalid_argument);
  }
  model::QpData lower = testing::InequalityQp();
  lower.P = testing::Sparse(2, 2, {{0, 0, 1}, {1, 0, 0.5}, {1, 1, 1}});  // below the diagonal
  SparseIpmSolver s;
  EXPECT_THROW(s.Setup(lower), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Qp, BothSolvers, ::testing::Values("sparse", "dense", "pdas"));

TEST(SparseIpm, RejectsAChangedPattern) {
  SparseIpmSolver solver;
  solver.Setup(testing::InequalityQp());
  QpResult r;
  EXPECT_THROW(solver.Solve(testing::EqualityQp(), &r), std::invalid_argument);
}

TEST(SparseIpm, NaNInValuesIsAnInvalidProblem) {
  model::QpData qp = testing::InequalityQp();
  SparseIpmSolver solver;
  solver.Setup(qp);
  qp.q[0] = std::nan("");
  QpResult r;
  EXPECT_EQ(solver.Solve(qp, &r), SolveStatus::kInvalidProblem);
}

TEST(SparseIpm, ResolvesWithNewValuesOnTheSamePattern) {
  model::QpData qp = testing::InequalityQp();
  SparseIpmSolver solver;
  solver.Setup(qp);
  QpResult r;
  ASSERT_EQ(solver.Solve(qp, &r), SolveStatus::kSolved);
  qp.u[0] = 3.0;  // now inactive: x = (1, 1)
  ASSERT_EQ(solver.Solve(qp, &r), SolveStatus::kSolved);
  EXPECT_NEAR(r.x[0], 1.0, 1e-6);
  EXPECT_NEAR(r.y[0], 0.0, 1e-6);
}

// The reduced KKT system (rows eliminated into the (1,1) block) and
// polishing change how the solution is computed, not what it is.
TEST(SparseIpm, EliminationAndPolishGiveTheSameSolution) {
  const model::QpData qp = testing::RandomQp(30, 25, 20, 11);
  SparseIpmSettings reference;
  reference.eliminate_max_row_entries = 0;
  SparseIpmSolver ref(reference);
  ref.Setup(qp);
  QpResult r0;
  ASSERT_EQ(ref.Solve(qp, &r0), SolveStatus::kSolved);
  for (int entries : {1, 4, 30}) {
    for (bool polish : {false, true}) {
      SparseIpmSettings s;
      s.eliminate_max_row_entries = entries;
      s.polish = polish;
      SparseIpmSolver solver(s);
      solver.Setup(qp);
      QpResult r;
      ASSERT_EQ(solver.Solve(qp, &r), SolveStatus::kSolved) << entries << " " << polish;
      EXPECT_NEAR(r.objective, r0.objective, 1e-6 * std::max(1.0, std::abs(r0.objective)));
      EXPECT_NEAR((r.x - r0.x).lpNorm<Eigen::Infinity>(), 0.0, 1e-3) << entries << " " << polish;
      if (polish) {
        EXPECT_LE(r.iterations, r0.iterations);
      }
    }
  }
}

// Exact zeros of A are skipped per Solve (SparseLdl::AnalyzeNonzeros): a
// pattern solved first with zeros, then with those entries nonzero, gives
// what a fresh solver gives.
TEST(SparseIpm, ExactZerosThatBecomeNonzero) {
  const model::QpData full = testing::RandomQp(20, 15, 12, 5);
  model::QpData zeros = full;
  double* av = zeros.A.valuePtr();
  for (long k = 0; k < zeros.A.nonZeros(); k += 3) av[k] = 0.0;
  SparseIpmSolver solver;
  solver.Setup(zeros);
  QpResult r;
  solver.Solve(zeros, &r);
  ASSERT_EQ(solver.Solve(full, &r), SolveStatus::kSolved);
  SparseIpmSolver fresh;
  fresh.Setup(full);
  QpResult rf;
  ASSERT_EQ(fresh.Solve(full, &rf), SolveStatus::kSolved);
  EXPECT_NEAR((r.x - rf.x).lpNorm<Eigen::Infinity>(), 0.0, 1e-9);
  EXPECT_EQ(r.iterations, rf.iterations);
}

TEST(DenseActiveSet, WarmStartGivesTheSameSolutionWithFewerIterations) {
  const model::QpData qp = testing::RandomQp(12, 10, 12, 7);
  DenseActiveSetSolver solver;
  solver.Setup(qp);
  QpResult cold, warm;
  ASSERT_EQ(solver.Solve(qp, &cold), SolveStatus::kSolved);
  ASSERT_GT(solver.active_set_size(), 0);
  ASSERT_EQ(solver.Solve(qp, &warm), SolveStatus::kSolved);
  EXPECT_NEAR((warm.x - cold.x).lpNorm<Eigen::Infinity>(), 0.0, 1e-8);
  EXPECT_LE(warm.iterations, cold.iterations);
  DenseActiveSetSettings off;
  off.warm_start = false;
  solver.set_settings(off);
  QpResult again;
  ASSERT_EQ(solver.Solve(qp, &again), SolveStatus::kSolved);
  EXPECT_NEAR((again.x - cold.x).lpNorm<Eigen::Infinity>(), 0.0, 1e-8);
}

TEST(DenseActiveSet, RejectsTooLargeProblems) {
  DenseActiveSetSettings s;
  s.max_variables = 10;
  DenseActiveSetSolver solver(s);
  EXPECT_THROW(solver.Setup(testing::RandomQp(11, 3, 11, 1)), std::invalid_argument);
}

// Random convex QPs (definite, semidefinite, LP): sparse and dense agree on
// the objective to 1e-6 (relative) and both satisfy the KKT conditions.
struct RandomCase {
  int n, m, rank;
  unsigned seed;
};

class RandomQps : public ::testing::TestWithParam<RandomCase> {};

TEST_P(RandomQps, SparseDenseAndPdasAgree) {
  const RandomCase c = GetParam();
  const model::QpData qp = testing::RandomQp(c.n, c.m, c.rank, c.seed);
  const QpResult s = SolveSparse(qp), d = SolveDense(qp), p = SolvePdas(qp);
  ASSERT_EQ(s.status, SolveStatus::kSolved) << s.detail;
  ASSERT_EQ(d.status, SolveStatus::kSolved) << d.detail;
  ASSERT_EQ(p.status, SolveStatus::kSolved) << p.detail;
  EXPECT_NEAR(s.objective, d.objective, 1e-6 * std::max(1.0, std::abs(d.objective)));
  EXPECT_NEAR(p.objective, d.objective, 1e-6 * std::max(1.0, std::abs(d.objective)))
      << p.detail;
  ExpectKkt(qp, s, 1e-6);
  ExpectKkt(qp, d, 1e-6);
  ExpectKkt(qp, p, 1e-6);
  std::printf("n %d m %d rank %d: pdas %d iterations, %s\n", c.n, c.m, c.rank, p.iterations,
              p.detail);
}

INSTANTIATE_TEST_SUITE_P(Qp, RandomQps,
                         ::testing::Values(RandomCase{5, 3, 5, 1}, RandomCase{10, 8, 10, 2},
                                           RandomCase{20, 15, 20, 3}, RandomCase{30, 20, 10, 4},
                                           RandomCase{40, 30, 40, 5}, RandomCase{25, 10, 0, 6},
                                           RandomCase{60, 50, 30, 8}, RandomCase{8, 12, 8, 9}));

}  // namespace
}  // namespace steplab::qp
