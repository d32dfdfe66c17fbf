// The "sparse", "dense" and "pdas" back-ends through model::Solver on a Problem:
// dual split into y_rows / y_bounds, options checked, set-up reuse, errors.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <utility>

#include "model/problem.h"
#include "qp/qp_problem.h"
#include "qp/qp_solvers.h"
#include "test_problems.h"

namespace steplab::qp {
namespace {

using model::SolveStatus;

// min ½‖x‖² − 2 x0 − x1  s.t.  x0 + x1 ≤ 1 (row), 0 ≤ x ≤ 0.8 (bounds):
// x = (0.8, 0.2): y_row = 0.8 (upper), y_bounds = (0.4, 0).
void BuildSmall(model::Problem* p) {
  const auto x = p->AddVariables("x", 2, Eigen::Vector2d(0, 0), Eigen::Vector2d(0.8, 0.8),
                                 Eigen::Vector2d::Zero());
  p->AddQuadraticCost("cost", {x}, testing::Sparse(2, 2, {{0, 0, 1}, {1, 1, 1}}),
                      Eigen::Vector2d(-2, -1));
  p->AddLinearConstraint("sum", {x}, testing::Sparse(1, 2, {{0, 0, 1}, {0, 1, 1}}),
                         Eigen::VectorXd::Constant(1, -testing::kInf),
                         Eigen::VectorXd::Constant(1, 1.0));
}

class Adapter : public ::testing::TestWithParam<const char*> {
 protected:
  std::unique_ptr<model::Solver> Make(const model::SolverOptions& o = {}) {
    const std::string name = GetParam();
    return name == "sparse" ? MakeSparseSolver(o)
                            : (name == "dense" ? MakeDenseSolver(o) : MakePdasSolver(o));
  }
};

TEST_P(Adapter, SplitsDualsIntoRowsAndBounds) {
  model::Problem p;
  BuildSmall(&p);
  auto solver = Make();
  EXPECT_STREQ(solver->name(), GetParam());
  model::Solution sol;
  ASSERT_EQ(solver->Solve(p, &sol), SolveStatus::kSolved);
  ASSERT_EQ(sol.y_rows.size(), 1);
  ASSERT_EQ(sol.y_bounds.size(), 2);
  EXPECT_NEAR(sol.x[0], 0.8, 1e-6);
  EXPECT_NEAR(sol.x[1], 0.2, 1e-6);
  EXPECT_NEAR(sol.y_rows[0], 0.8, 1e-5);
  EXPECT_NEAR(sol.y_bounds[0], 0.4, 1e-5);
  EXPECT_NEAR(sol.y_bounds[1], 0.0, 1e-5);
  // Stationarity in the layer's convention: ∇f + Jᵀ y_rows + y_bounds = 0.
  EXPECT_NEAR(sol.x[0] - 2 + sol.y_rows[0] + sol.y_bounds[0], 0.0, 1e-6);
  EXPECT_NEAR(sol.x[1] - 1 + sol.y_rows[0] + sol.y_bounds[1], 0.0, 1e-6);
  EXPECT_LE(sol.dual_residual, 1e-6);
  EXPECT_GT(sol.timing.solver_s, 0.0);
}

TEST_P(Adapter, ResolvesAfterValueChangesAndStructureChanges) {
  model::Problem p;
  BuildSmall(&p);
  auto solver = Make();
  model::Solution sol;
  ASSERT_EQ(solver->Solve(p, &sol), SolveStatus::kSolved);
  p.linear_constraint("sum").SetBounds(Eigen::VectorXd::Constant(1, -testing::kInf),
                                       Eigen::VectorXd::Constant(1, 0.5));
  ASSERT_EQ(solver->Solve(p, &sol), SolveStatus::kSolved);
  EXPECT_NEAR(sol.x[0] + sol.x[1], 0.5, 1e-6);
  // New structure: one more block and constraint.
  const auto z = p.AddVariables("z", 1);
  p.AddLinearConstraint("z_fix", {z}, testing::Sparse(1, 1, {{0, 0, 1}}),
                        Eigen::VectorXd::Constant(1, 2.0), Eigen::VectorXd::Constant(1, 2.0));
  ASSERT_EQ(solver->Solve(p, &sol), SolveStatus::kSolved);
  EXPECT_NEAR(model::BlockValue(p, sol, "z")[0], 2.0, 1e-6);
  EXPECT_EQ(sol.y_rows.size(), 2);
}

TEST_P(Adapter, ChecksOptions) {
  EXPECT_THROW(Make({{"no_such_option", 1}}), std::invalid_argument);
  EXPECT_THROW(Make({{"tolerance", std::string("tight")}}), std::invalid_argument);
  EXPECT_THROW(Make({{"tolerance", -1.0}}), std::invalid_argument);
  EXPECT_THROW(Make({{"max_iterations", 2.5}}), std::invalid_argument);
  EXPECT_THROW(Make({{"warm_start", std::string("yes")}}), std::invalid_argument);
  EXPECT_NO_THROW(Make({{"tolerance", 1e-8}, {"max_iterations", 50}, {"time_limit_s", 1},
                        {"warm_start", 0}}));
  // The former names are errors that name the new ones.
  for (const auto& [old_name, new_name] :
       {std::pair<const char*, const char*>{"eps_abs", "tolerance"}, {"max_iter", "max_iterations"}}) {
    try {
      Make({{old_name, 1}});
      ADD_FAILURE() << old_name << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("use '") + new_name + "'"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST_P(Adapter, RejectsNonConvexWithAMessage) {
  model::Problem p;
  BuildProblemFromQp(testing::NonConvexQp(), &p);
  auto solver = Make();
  model::Solution sol;
  EXPECT_EQ(solver->Solve(p, &sol), SolveStatus::kInvalidProblem);
  EXPECT_NE(LastMessage(*solver).find("not positive semidefinite"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Qp, Adapter, ::testing::Values("sparse", "dense", "pdas"));

TEST(DenseAdapter, ChecksPdToleranceAndInfeasibilityTolerance) {
  EXPECT_NO_THROW(MakeDenseSolver({{"pd_tolerance", 1e-6}, {"eps_infeasible", 1e-8}}));
  EXPECT_THROW(MakeDenseSolver({{"pd_tolerance", -1e-9}}), std::invalid_argument);
  EXPECT_THROW(MakeDenseSolver({{"pd_tolerance", 2.0}}), std::invalid_argument);
  EXPECT_THROW(MakeDenseSolver({{"eps_infeasible", 0.0}}), std::invalid_argument);
  const std::string doc = DenseSolverOptions().Describe();
  EXPECT_NE(doc.find("pd_tolerance"), std::string::npos);
  EXPECT_NE(doc.find("eps_infeasible"), std::string::npos);
  // pd_tolerance = 1 makes every P fail the pivot test (L_jj² > P_jj): the
  // proximal loop then solves the problem, to the same point.
  model::Problem p;
  BuildSmall(&p);
  model::Solution a, b;
  ASSERT_EQ(MakeDenseSolver()->Solve(p, &a), SolveStatus::kSolved);
  ASSERT_EQ(MakeDenseSolver({{"pd_tolerance", 1.0}})->Solve(p, &b), SolveStatus::kSolved);
  EXPECT_LE((a.x - b.x).lpNorm<Eigen::Infinity>(), 1e-6);
}

TEST(QpProblem, RoundTripsThroughTheLayer) {
  const model::QpData qp = testing::RandomQp(6, 4, 6, 3);
  ASSERT_TRUE(HasTrailingIdentity(qp));
  model::Problem p;
  BuildProblemFromQp(qp, &p);
  const model::QpData& lowered = p.LowerToQp();
  EXPECT_EQ(lowered.n(), qp.n());
  EXPECT_EQ(lowered.m(), qp.m());
  EXPECT_NEAR((Eigen::MatrixXd(lowered.A) - Eigen::MatrixXd(qp.A)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((Eigen::MatrixXd(lowered.P) - Eigen::MatrixXd(qp.P)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((lowered.l - qp.l).norm(), 0.0, 0.0);
  EXPECT_NEAR((lowered.u - qp.u).norm(), 0.0, 0.0);
}

}  // namespace
}  // namespace steplab::qp
