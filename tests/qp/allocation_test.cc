// Real-time habit: after the first solve of a structure, a solve allocates no
// heap memory (counted by tests/common/counting_malloc.h).
#include <gtest/gtest.h>

#include <vector>

#include "model/problem.h"
#include "qp/dense_active_set_solver.h"
#include "qp/primal_dual_active_set_solver.h"
#include "qp/qp_problem.h"
#include "qp/qp_solvers.h"
#include "solvers/registry.h"
#include "qp/sparse_ipm_solver.h"
#include "counting_malloc.h"
#include "test_problems.h"


namespace steplab::qp {
namespace {

using test_support::CountAllocations;

TEST(Allocation, CounterSeesAllocations) {
  [[maybe_unused]] static volatile double sink = 0;
  EXPECT_GT(CountAllocations([] {
              Eigen::VectorXd v = Eigen::VectorXd::Random(100);
              sink = v.sum();
            }),
            0);
}

TEST(Allocation, SparseSolveAllocatesNothingAfterSetup) {
  model::QpData qp = testing::RandomQp(40, 30, 40, 5);
  SparseIpmSolver solver;
  solver.Setup(qp);
  QpResult r;
  solver.Solve(qp, &r);
  ASSERT_EQ(r.status, model::SolveStatus::kSolved);
  qp.q *= 0.5;  // new values, same pattern
  qp.u.array() += 0.1;
  EXPECT_EQ(CountAllocations([&] { solver.Solve(qp, &r); }), 0);
  EXPECT_EQ(r.status, model::SolveStatus::kSolved);
}

TEST(Allocation, SparseSolveWithPolishAllocatesNothingAfterSetup) {
  model::QpData qp = testing::RandomQp(40, 30, 40, 6);
  SparseIpmSettings s;
  s.polish = true;
  SparseIpmSolver solver(s);
  solver.Setup(qp);
  QpResult r;
  solver.Solve(qp, &r);
  ASSERT_EQ(r.status, model::SolveStatus::kSolved);
  qp.q *= 0.5;
  EXPECT_EQ(CountAllocations([&] { solver.Solve(qp, &r); }), 0);
  EXPECT_EQ(r.status, model::SolveStatus::kSolved);
  EXPECT_STREQ(r.detail, "converged (polished)");
}

TEST(Allocation, DenseSolveAllocatesNothingAfterSetup) {
  model::QpData qp = testing::RandomQp(12, 8, 12, 12);
  DenseActiveSetSolver solver;
  solver.Setup(qp);
  QpResult r;
  solver.Solve(qp, &r);
  ASSERT_EQ(r.status, model::SolveStatus::kSolved);
  qp.q *= -0.7;
  EXPECT_EQ(CountAllocations([&] { solver.Solve(qp, &r); }), 0);
  EXPECT_EQ(r.status, model::SolveStatus::kSolved);
}

// The MPC warm start: duals shifted by a sample and the kept factorisation
// following the shift (SetWarmStartShift), tick after tick.
TEST(Allocation, DenseShiftedWarmStartAllocatesNothing) {
  testing::ShiftedMpc mpc(30);
  DenseActiveSetSolver solver;
  solver.Setup(mpc.qp);
  QpResult r;
  mpc.Tick(0);
  ASSERT_EQ(solver.Solve(mpc.qp, &r), model::SolveStatus::kSolved);
  std::vector<int> row_from, column_from;
  mpc.ShiftMaps(&row_from, &column_from);
  Eigen::VectorXd shifted(r.y.size());
  long during = 0;
  int continued = 0;
  for (int t = 1; t <= 20; ++t) {
    mpc.Advance(r.x);
    mpc.Tick(t);
    during += CountAllocations([&] {
      mpc.ShiftDuals(r.y, &shifted);
      solver.SetWarmStartFromDuals(shifted);
      solver.SetWarmStartShift(row_from, column_from);
      solver.Solve(mpc.qp, &r);
    });
    ASSERT_EQ(r.status, model::SolveStatus::kSolved) << "tick " << t;
    continued += solver.shift_continued();
  }
  EXPECT_EQ(during, 0);
  EXPECT_GT(continued, 0);  // the shift path ran
}

TEST(Allocation, PdasSolveAllocatesNothingAfterSetup) {
  model::QpData qp = testing::RandomQp(40, 30, 40, 5);
  PrimalDualActiveSetSolver solver;
  solver.Setup(qp);
  QpResult r;
  solver.Solve(qp, &r);
  ASSERT_EQ(r.status, model::SolveStatus::kSolved);
  qp.q *= 0.5;
  qp.u.array() += 0.1;
  PdasSettings cold;
  cold.warm_start = false;  // several iterations, new sides
  solver.set_settings(cold);
  EXPECT_EQ(CountAllocations([&] { solver.Solve(qp, &r); }), 0);
  EXPECT_EQ(r.status, model::SolveStatus::kSolved);
  EXPECT_FALSE(solver.fell_back());
  EXPECT_GT(r.iterations, 1);
}

// The fallback's Setup allocates on its first use; later fallbacks do not.
TEST(Allocation, PdasFallbackAllocatesNothingAfterItsFirstUse) {
  model::QpData qp = testing::PrimalInfeasibleQp();
  PrimalDualActiveSetSolver solver;
  solver.Setup(qp);
  QpResult r;
  solver.Solve(qp, &r);
  ASSERT_TRUE(solver.fell_back());
  qp.u[0] = -2;
  EXPECT_EQ(CountAllocations([&] { solver.Solve(qp, &r); }), 0);
  EXPECT_TRUE(solver.fell_back());
  EXPECT_EQ(r.status, model::SolveStatus::kPrimalInfeasible);
}

TEST(Allocation, PdasShiftedWarmStartAllocatesNothing) {
  testing::ShiftedMpc mpc(30);
  PrimalDualActiveSetSolver solver;
  solver.Setup(mpc.qp);
  QpResult r;
  mpc.Tick(0);
  ASSERT_EQ(solver.Solve(mpc.qp, &r), model::SolveStatus::kSolved);
  std::vector<int> row_from, column_from;
  mpc.ShiftMaps(&row_from, &column_from);
  Eigen::VectorXd shifted(r.y.size());
  long during = 0;
  for (int t = 1; t <= 20; ++t) {
    mpc.Advance(r.x);
    mpc.Tick(t);
    during += CountAllocations([&] {
      solver.SetWarmStartShift(row_from, column_from);
      solver.Solve(mpc.qp, &r);
      mpc.ShiftDuals(r.y, &shifted);
      solver.SetWarmStartFromDuals(shifted);
    });
    ASSERT_EQ(r.status, model::SolveStatus::kSolved) << "tick " << t;
  }
  EXPECT_EQ(during, 0);
}

// Through the layer: Problem::LowerToQp plus the adapter, bounds updated in
// place between ticks as a controller does.
class AdapterAllocation : public ::testing::TestWithParam<const char*> {};

TEST_P(AdapterAllocation, SecondTickAllocatesNothing) {
  model::Problem p;
  BuildProblemFromQp(testing::RandomQp(10, 6, 10, 1), &p);
  const std::string name = GetParam();
  // "auto": its choice, reasons and the back-end's message are written into
  // the solution's fixed buffers every solve.
  auto solver = name == "auto"     ? solvers::MakeSolver("auto")
                : name == "sparse" ? MakeSparseSolver()
                                   : (name == "dense" ? MakeDenseSolver() : MakePdasSolver());
  model::Solution sol;
  ASSERT_EQ(solver->Solve(p, &sol), model::SolveStatus::kSolved);
  auto upper = p.linear_constraint("rows").mutable_upper();
  upper.array() += 0.05;
  EXPECT_EQ(CountAllocations([&] { solver->Solve(p, &sol); }), 0);
  EXPECT_EQ(sol.status, model::SolveStatus::kSolved);
}

INSTANTIATE_TEST_SUITE_P(Qp, AdapterAllocation,
                         ::testing::Values("sparse", "dense", "pdas", "auto"));

}  // namespace
}  // namespace steplab::qp
