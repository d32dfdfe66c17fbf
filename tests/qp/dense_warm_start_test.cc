// The dense Goldfarb–Idnani solver across solves: P used as it is when
// positive definite, its factorisation kept while P is unchanged, the active
// set of the previous solve (or of given duals) installed at once, and the
// adapter keeping that set along a sequence of problems as a controller
// solves them. Each warm solve is checked against a fresh cold solver.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "model/problem.h"
#include "model/qp_data.h"
#include "qp/dense_active_set_solver.h"
#include "qp/mat_io.h"
#include "qp/qp_problem.h"
#include "qp/qp_solvers.h"
#include "test_problems.h"

namespace steplab::qp {
namespace {

using model::SolveStatus;

QpResult SolveCold(const model::QpData& qp) {
  DenseActiveSetSettings s;
  s.warm_start = false;
  DenseActiveSetSolver solver(s);
  solver.Setup(qp);
  QpResult r;
  solver.Solve(qp, &r);
  return r;
}

void ExpectSameSolution(const QpResult& warm, const QpResult& cold) {
  ASSERT_EQ(warm.status, SolveStatus::kSolved) << warm.detail;
  ASSERT_EQ(cold.status, SolveStatus::kSolved) << cold.detail;
  EXPECT_LE((warm.x - cold.x).lpNorm<Eigen::Infinity>(), 1e-7);
  EXPECT_NEAR(warm.objective, cold.objective, 1e-8 * std::max(1.0, std::abs(cold.objective)));
  EXPECT_LE(warm.residuals.primal, 1e-6);
  EXPECT_LE(warm.residuals.dual, 1e-6);
  EXPECT_LE(warm.residuals.gap, 1e-6);
}

// A sequence of QPs as an MPC solves them: the same P, bounds drifting, and
// a few entries of A changing from one "tick" to the next.
struct Drift {
  std::mt19937 gen;
  explicit Drift(unsigned seed) : gen(seed) {}
  void Step(model::QpData* qp, bool change_rows) {
    std::uniform_real_distribution<double> U(-1, 1);
    for (int i = 0; i < qp->m(); ++i) {
      const double d = 0.05 * U(gen);
      if (!model::IsInfiniteBound(qp->l[i])) qp->l[i] += d;
      if (!model::IsInfiniteBound(qp->u[i])) qp->u[i] += d;
    }
    qp->q *= 1.0 + 0.05 * U(gen);
    if (change_rows) {
      double* v = qp->A.valuePtr();
      for (int k = 0; k < qp->A.nonZeros(); k += 7) v[k] *= 1.0 + 0.1 * U(gen);
    }
  }
};

TEST(DenseWarmStart, SolvesADefiniteQpInOneRunWithoutRegularisation) {
  // P positive definite: the equality-constrained steps are exact, so the
  // active-set changes are those of a single run (no proximal rounds that
  // each re-add the active set).
  const model::QpData qp = testing::RandomQp(30, 20, 30, 11);
  const QpResult r = SolveCold(qp);
  ASSERT_EQ(r.status, SolveStatus::kSolved) << r.detail;
  int active = 0;
  for (int i = 0; i < qp.m(); ++i) active += r.y[i] != 0;
  EXPECT_LE(r.iterations, 3 * active);
  EXPECT_LE(r.residuals.dual, 1e-9);  // no ε‖x − x_k‖ left in the dual residual
}

TEST(DenseWarmStart, SameQpFromItsOwnActiveSetNeedsNoChange) {
  const model::QpData qp = testing::RandomQp(25, 18, 25, 3);
  DenseActiveSetSolver solver;
  solver.Setup(qp);
  QpResult cold, warm;
  ASSERT_EQ(solver.Solve(qp, &cold), SolveStatus::kSolved);
  ASSERT_GT(cold.iterations, 0);
  ASSERT_EQ(solver.Solve(qp, &warm), SolveStatus::kSolved);
  EXPECT_EQ(warm.iterations, 0);
  ExpectSameSolution(warm, cold);
}

TEST(DenseWarmStart, SameQpFromItsDualsNeedsNoChange) {
  const model::QpData qp = testing::RandomQp(25, 18, 25, 4);
  const QpResult cold = SolveCold(qp);
  ASSERT_EQ(cold.status, SolveStatus::kSolved);
  DenseActiveSetSolver solver;
  solver.Setup(qp);
  solver.SetWarmStartFromDuals(cold.y);
  QpResult warm;
  ASSERT_EQ(solver.Solve(qp, &warm), SolveStatus::kSolved);
  EXPECT_EQ(warm.iterations, 0);
  ExpectSameSolution(warm, cold);
}

TEST(DenseWarmStart, WrongDualsStillGiveTheSolution) {
  // Duals naming constraints that are not active at the solution (negative
  // multipliers once installed) are dropped again.
  const model::QpData qp = testing::RandomQp(20, 15, 20, 5);
  const QpResult cold = SolveCold(qp);
  ASSERT_EQ(cold.status, SolveStatus::kSolved);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(qp.m());
  for (int i = 0; i < qp.m(); ++i)
    if (cold.y[i] == 0) y[i] = (i % 2 == 0) ? 1.0 : -1.0;  // every inactive row, either side
  DenseActiveSetSolver solver;
  solver.Setup(qp);
  solver.SetWarmStartFromDuals(y);
  QpResult warm;
  solver.Solve(qp, &warm);
  ExpectSameSolution(warm, cold);
}

TEST(DenseWarmStart, SequenceWithDriftingBoundsAndRowsMatchesColdSolves) {
  model::QpData qp = testing::RandomQp(40, 30, 40, 6);
  DenseActiveSetSolver solver;
  solver.Setup(qp);
  QpResult warm;
  ASSERT_EQ(solver.Solve(qp, &warm), SolveStatus::kSolved);
  Drift drift(6);
  long warm_iterations = 0, cold_iterations = 0;
  for (int tick = 0; tick < 20; ++tick) {
    drift.Step(&qp, /*change_rows=*/tick % 3 == 0);
    ASSERT_EQ(solver.Solve(qp, &warm), SolveStatus::kSolved) << "tick " << tick;
    const QpResult cold = SolveCold(qp);
    ExpectSameSolution(warm, cold);
    warm_iterations += warm.iterations;
    cold_iterations += cold.iterations;
  }
  EXPECT_LT(warm_iterations, cold_iterations);
}

TEST(DenseWarmStart, ChangedPIsRefactorised) {
  model::QpData qp = testing::RandomQp(20, 12, 20, 7);
  DenseActiveSetSolver solver;
  solver.Setup(qp);
  QpResult r;
  ASSERT_EQ(solver.Solve(qp, &r), SolveStatus::kSolved);
  // New values on the same pattern: a kept factorisation would give the
  // solution of the old P.
  double* v = qp.P.valuePtr();
  for (int k = 0; k < qp.P.nonZeros(); ++k) v[k] *= 3.0;
  ASSERT_EQ(solver.Solve(qp, &r), SolveStatus::kSolved);
  ExpectSameSolution(r, SolveCold(qp));
}

TEST(DenseWarmStart, NonConvexValuesAfterACachedFactorisationAreRejected) {
  model::QpData qp = testing::InequalityQp();
  DenseActiveSetSolver solver;
  solver.Setup(qp);
  QpResult r;
  ASSERT_EQ(solver.Solve(qp, &r), SolveStatus::kSolved);
  qp.P.coeffRef(1, 1) = -1.0;  // same pattern, now indefinite
  EXPECT_EQ(solver.Solve(qp, &r), SolveStatus::kInvalidProblem);
  EXPECT_NE(r.message.find("not positive semidefinite"), std::string::npos) << r.message;
  qp.P.coeffRef(1, 1) = 1.0;  // and back
  ASSERT_EQ(solver.Solve(qp, &r), SolveStatus::kSolved);
  EXPECT_NEAR(r.x[0], 0.5, 1e-9);
  EXPECT_NEAR(r.x[1], 0.5, 1e-9);
}

TEST(DenseWarmStart, NonFiniteRowValuesAreRejectedEveryTimeTheyAreGiven) {
  // Unchanged values are not checked again: a cached non-finite one must be.
  model::QpData qp = testing::RandomQp(10, 8, 10, 8);
  DenseActiveSetSolver solver;
  solver.Setup(qp);
  QpResult r;
  ASSERT_EQ(solver.Solve(qp, &r), SolveStatus::kSolved);
  const double kept = qp.A.valuePtr()[3];
  qp.A.valuePtr()[3] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(solver.Solve(qp, &r), SolveStatus::kInvalidProblem);
  EXPECT_EQ(solver.Solve(qp, &r), SolveStatus::kInvalidProblem);  // same values again
  qp.A.valuePtr()[3] = kept;
  ASSERT_EQ(solver.Solve(qp, &r), SolveStatus::kSolved);
  ExpectSameSolution(r, SolveCold(qp));
}

TEST(DenseWarmStart, InfeasibilityAfterAWarmSolveIsReported) {
  model::QpData qp = testing::PrimalInfeasibleQp();
  qp.u[0] = 1.0;  // x1 + x2 ≤ 1 with x ≥ 0: feasible
  qp.q = Eigen::Vector2d(-2, -2);
  DenseActiveSetSolver solver;
  solver.Setup(qp);
  QpResult r;
  ASSERT_EQ(solver.Solve(qp, &r), SolveStatus::kSolved);
  qp.u[0] = -1.0;  // infeasible again, from the kept active set
  EXPECT_EQ(solver.Solve(qp, &r), SolveStatus::kPrimalInfeasible);
}

TEST(DenseWarmStart, SemidefiniteAndLinearProblemsStillUseTheProximalLoop) {
  // P = 0: the Cholesky of P fails, the proximal iterations solve the LP.
  const model::QpData lp = testing::SmallLp();
  DenseActiveSetSolver solver;
  solver.Setup(lp);
  QpResult r;
  ASSERT_EQ(solver.Solve(lp, &r), SolveStatus::kSolved) << r.detail;
  EXPECT_NEAR(r.x[0], 1.6, 1e-6);
  EXPECT_NEAR(r.x[1], 1.2, 1e-6);
  ASSERT_EQ(solver.Solve(lp, &r), SolveStatus::kSolved);  // warm, same answer
  EXPECT_NEAR(r.objective, -2.8, 1e-6);
  // Rank-deficient P (rank 10 of 30).
  const model::QpData semi = testing::RandomQp(30, 20, 10, 4);
  DenseActiveSetSolver s2;
  s2.Setup(semi);
  ASSERT_EQ(s2.Solve(semi, &r), SolveStatus::kSolved) << r.detail;
  EXPECT_LE(r.residuals.dual, 1e-6);
}

TEST(DenseWarmStart, AdapterKeepsItsActiveSetAlongASequence) {
  // Through the layer as a controller solves: the Solution of the previous
  // tick is handed back; the same QP again then needs no active-set change.
  model::Problem p;
  BuildProblemFromQp(testing::RandomQp(20, 12, 20, 9), &p);
  auto solver = MakeDenseSolver();
  model::Solution sol;
  ASSERT_EQ(solver->Solve(p, &sol), SolveStatus::kSolved);
  ASSERT_GT(sol.iterations, 0);
  ASSERT_EQ(solver->Solve(p, &sol), SolveStatus::kSolved);
  EXPECT_EQ(sol.iterations, 0);
  // Duals from elsewhere (here: the same ones with a row flipped off) are
  // used as the warm start instead, and still give the solution.
  const Eigen::VectorXd x = sol.x;
  int flipped = -1;
  for (int i = 0; i < sol.y_rows.size() && flipped < 0; ++i)
    if (sol.y_rows[i] != 0) flipped = i;
  ASSERT_GE(flipped, 0);
  sol.y_rows[flipped] = 0;
  ASSERT_EQ(solver->Solve(p, &sol), SolveStatus::kSolved);
  EXPECT_GT(sol.iterations, 0);
  EXPECT_LE((sol.x - x).lpNorm<Eigen::Infinity>(), 1e-7);
}

using testing::ShiftedMpc;

// Solves `ticks` ticks after a first one, each warm-started through
// SetWarmStartShift (and the shifted duals if `duals`), and checks each
// against a cold solve. `identity_columns`: maps that claim the variables do
// not shift (wrong for this data). Sums the active-set changes.
struct ShiftRun {
  long shifted_iterations = 0, cold_iterations = 0;
  int max_active = 0;
  int min_continued = 1 << 30, max_continued = 0;  // sides carried over per tick
};
ShiftRun RunShifted(ShiftedMpc* mpc, int ticks, bool duals, bool identity_columns) {
  ShiftRun run;
  DenseActiveSetSolver solver;
  solver.Setup(mpc->qp);
  QpResult warm;
  mpc->Tick(0);
  EXPECT_EQ(solver.Solve(mpc->qp, &warm), SolveStatus::kSolved);
  std::vector<int> row_from, column_from;
  mpc->ShiftMaps(&row_from, &column_from);
  if (identity_columns)
    for (int j = 0; j < mpc->N; ++j) column_from[j] = j;
  for (int t = 1; t <= ticks; ++t) {
    mpc->Advance(warm.x);
    mpc->Tick(t);
    if (duals) solver.SetWarmStartFromDuals(mpc->ShiftedDuals(warm.y));
    solver.SetWarmStartShift(row_from, column_from);
    EXPECT_EQ(solver.Solve(mpc->qp, &warm), SolveStatus::kSolved) << "tick " << t;
    const QpResult cold = SolveCold(mpc->qp);
    ExpectSameSolution(warm, cold);
    run.shifted_iterations += warm.iterations;
    run.cold_iterations += cold.iterations;
    run.max_active = std::max(run.max_active, solver.active_set_size());
    run.min_continued = std::min(run.min_continued, solver.shift_continued());
    run.max_continued = std::max(run.max_continued, solver.shift_continued());
  }
  return run;
}

TEST(DenseWarmStart, ShiftedHorizonKeepsTheFactorisationAndMatchesColdSolves) {
  ShiftedMpc mpc(40);
  const ShiftRun run = RunShifted(&mpc, 30, /*duals=*/true, /*identity_columns=*/false);
  EXPECT_GE(run.max_active, 5);  // the box is active somewhere: the shift has work to do
  EXPECT_GE(run.max_continued, 5);  // and it carried sides over with their factorisation
  // The shifted active set is (nearly) the next one: few changes per tick.
  EXPECT_LE(run.shifted_iterations, 30 * 2);
  EXPECT_LT(run.shifted_iterations, run.cold_iterations / 4);
}

TEST(DenseWarmStart, ShiftMapsThatDoNotFitTheDataStillGiveTheSolution) {
  // The rows are said to shift but the variables not: every continued
  // normal differs from the new one, is dropped, and the target re-added.
  ShiftedMpc mpc(25);
  const ShiftRun run = RunShifted(&mpc, 10, /*duals=*/true, /*identity_columns=*/true);
  EXPECT_LE(run.max_continued, 1);  // (only the equality may happen to keep its normal)
}

TEST(DenseWarmStart, ShiftWithoutDualsOrOnADenseHessianStillGivesTheSolution) {
  // No target duals: the continued set is the start. A non-diagonal P: the
  // shift is not applicable and the solve starts from scratch.
  for (bool dense_p : {false, true}) {
    ShiftedMpc mpc(20);
    if (dense_p) {
      mpc.qp.P.coeffRef(0, 1) = 0.5;
      mpc.qp.P.makeCompressed();
    }
    const ShiftRun run = RunShifted(&mpc, 8, /*duals=*/false, /*identity_columns=*/false);
    if (dense_p) {
      EXPECT_EQ(run.max_continued, 0);
    } else {
      EXPECT_GT(run.min_continued, 0);
    }
  }
}

TEST(DenseWarmStart, ShiftMapsAreChecked) {
  ShiftedMpc mpc(5);
  DenseActiveSetSolver solver;
  std::vector<int> row_from(mpc.qp.m(), -1), column_from(mpc.qp.n(), -1);
  EXPECT_THROW(solver.SetWarmStartShift(row_from, column_from), std::invalid_argument);  // no Setup
  solver.Setup(mpc.qp);
  EXPECT_NO_THROW(solver.SetWarmStartShift(row_from, column_from));
  std::vector<int> short_rows(mpc.qp.m() - 1, -1);
  EXPECT_THROW(solver.SetWarmStartShift(short_rows, column_from), std::invalid_argument);
  std::vector<int> twice = column_from;
  twice[0] = twice[1] = 2;  // two variables cannot continue the same one
  EXPECT_THROW(solver.SetWarmStartShift(row_from, twice), std::invalid_argument);
  row_from[0] = mpc.qp.m();
  EXPECT_THROW(solver.SetWarmStartShift(row_from, column_from), std::invalid_argument);
}

// Degenerate, positive semidefinite (LP-like) Maros–Meszaros problems that
// an earlier version wrongly reported primal infeasible: they are feasible,
// and the solver may claim infeasibility only with a Farkas certificate.
TEST(DenseWarmStart, FeasibleDegenerateLpsAreNotReportedInfeasible) {
  const std::string dir = std::string(STEPLAB_SOURCE_DIR) + "/tests/data/maros_meszaros/";
  for (const char* name :
       {"QADLITTL.mat", "degenerate_lp/QBRANDY.mat", "degenerate_lp/QE226.mat"}) {
    const model::QpData qp = ReadQpMat(dir + name);
    // Bounded by the iteration limit (the default), never by wall-clock time:
    // this test also runs under the sanitizers on a loaded machine.
    DenseActiveSetSolver solver;
    solver.Setup(qp);
    QpResult r;
    const SolveStatus status = solver.Solve(qp, &r);
    EXPECT_NE(status, SolveStatus::kPrimalInfeasible) << name << ": " << r.detail;
    EXPECT_TRUE(status == SolveStatus::kSolved || status == SolveStatus::kSolvedInaccurate)
        << name << ": " << model::ToString(status) << ", " << r.detail << " " << r.message;
    EXPECT_LE(r.residuals.primal, 1e-6) << name;
  }
}

// A degenerate infeasible LP (P = 0, so the proximal path; repeated and
// dependent rows): x1 + x2 ≥ 1 twice, 2x1 + 2x2 ≥ 2, x1 + x2 ≤ 0.5, x ≥ 0.
// Still reported infeasible, with y a Farkas certificate.
TEST(DenseWarmStart, DegenerateInfeasibleLpHasAVerifiedCertificate) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  model::QpData qp;
  qp.P = model::SparseMatrix(2, 2);
  qp.q = Eigen::Vector2d(1, 2);
  std::vector<Eigen::Triplet<double>> t;
  const double rows[4][2] = {{1, 1}, {1, 1}, {2, 2}, {1, 1}};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 2; ++j) t.emplace_back(i, j, rows[i][j]);
  t.emplace_back(4, 0, 1.0);
  t.emplace_back(5, 1, 1.0);
  qp.A.resize(6, 2);
  qp.A.setFromTriplets(t.begin(), t.end());
  qp.A.makeCompressed();
  qp.l.resize(6);
  qp.u.resize(6);
  qp.l << 1, 1, 2, -kInf, 0, 0;
  qp.u << kInf, kInf, kInf, 0.5, kInf, kInf;
  for (bool warm : {false, true}) {
    DenseActiveSetSettings s;
    s.warm_start = warm;
    DenseActiveSetSolver solver(s);
    solver.Setup(qp);
    QpResult r;
    ASSERT_EQ(solver.Solve(qp, &r), SolveStatus::kPrimalInfeasible) << r.detail << r.message;
    const Eigen::VectorXd& y = r.y;
    EXPECT_NEAR(y.lpNorm<Eigen::Infinity>(), 1.0, 1e-12);
    const Eigen::VectorXd aty = qp.A.transpose() * y;
    EXPECT_LE(aty.lpNorm<Eigen::Infinity>(), 1e-9);
    double support = 0;
    for (int i = 0; i < 6; ++i) {
      if (y[i] > 0) {
        ASSERT_TRUE(std::isfinite(qp.u[i])) << i;
        support += qp.u[i] * y[i];
      } else if (y[i] < 0) {
        ASSERT_TRUE(std::isfinite(qp.l[i])) << i;
        support += qp.l[i] * y[i];
      }
    }
    EXPECT_LT(support, -1e-6);
  }
}

}  // namespace
}  // namespace steplab::qp
