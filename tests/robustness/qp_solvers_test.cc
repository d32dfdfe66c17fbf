// QP data handed to steplab's own solvers (solvers/qp): a non-convex P, NaN
// values written through the real-time mutable paths, inconsistent
// dimensions, infeasible and unbounded problems. None may crash or return
// "solved"; each ends in the documented status or exception.
#include <gtest/gtest.h>

#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/problem.h"
#include "model/qp_data.h"
#include "model/solution.h"
#include "qp/dense_active_set_solver.h"
#include "qp/primal_dual_active_set_solver.h"
#include "qp/qp_result.h"
#include "qp/qp_solvers.h"
#include "qp/sparse_ipm_solver.h"
#include "solvers/registry.h"

namespace steplab {
namespace {

using model::SolveStatus;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

model::SparseMatrix Diagonal(std::vector<double> d) {
  model::SparseMatrix M(static_cast<int>(d.size()), static_cast<int>(d.size()));
  for (int i = 0; i < static_cast<int>(d.size()); ++i) M.insert(i, i) = d[i];
  M.makeCompressed();
  return M;
}

model::SparseMatrix Row(std::vector<double> r) {
  model::SparseMatrix M(1, static_cast<int>(r.size()));
  for (int j = 0; j < static_cast<int>(r.size()); ++j) M.insert(0, j) = r[j];
  M.makeCompressed();
  return M;
}

Eigen::VectorXd Vec(std::vector<double> v) {
  return Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

class QpBoundary : public testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<model::Solver> solver_ = solvers::MakeSolver(GetParam());
};

// min ½(−x0² + x1²) s.t. −1 ≤ x0 + x1 ≤ 1, |x| ≤ 10: P is indefinite.
TEST_P(QpBoundary, NonConvexPIsAnInvalidProblemWithAReason) {
  model::Problem p;
  const auto x = p.AddVariables("x", 2, Vec({-10, -10}), Vec({10, 10}), Vec({0, 0}));
  p.AddQuadraticCost("indefinite", {x}, Diagonal({-1, 1}), Vec({0, 0}));
  p.AddLinearConstraint("sum", {x}, Row({1, 1}), Vec({-1}), Vec({1}));
  model::Solution sol;
  EXPECT_EQ(solver_->Solve(p, &sol), SolveStatus::kInvalidProblem);
  EXPECT_EQ(sol.status, SolveStatus::kInvalidProblem);
  EXPECT_NE(qp::LastMessage(*solver_).find("convex"), std::string::npos)
      << qp::LastMessage(*solver_);
}

// NaN written through the mutable (allocation-free) update paths reaches the
// solver unchecked by the layer: the solver must refuse it, then recover
// when the values are fixed.
TEST_P(QpBoundary, NanWrittenInPlaceIsAnInvalidProblemAndTheSolverRecovers) {
  model::Problem p;
  const auto x = p.AddVariables("x", 2, Vec({-10, -10}), Vec({10, 10}), Vec({0, 0}));
  auto& cost = p.AddQuadraticCost("effort", {x}, Diagonal({1, 1}), Vec({1, -1}));
  auto& row = p.AddLinearConstraint("sum", {x}, Row({1, 1}), Vec({-1}), Vec({1}));
  model::Solution sol;
  ASSERT_TRUE(model::IsSuccess(solver_->Solve(p, &sol)));
  const Eigen::VectorXd x_ok = sol.x;

  for (int which = 0; which < 3; ++which) {
    SCOPED_TRACE(which);
    if (which == 0) cost.mutable_linear()[0] = kNaN;
    if (which == 1) row.mutable_values()[1] = kNaN;
    if (which == 2) row.mutable_upper()[0] = kNaN;
    EXPECT_EQ(solver_->Solve(p, &sol), SolveStatus::kInvalidProblem);
    EXPECT_FALSE(qp::LastMessage(*solver_).empty());
    cost.mutable_linear()[0] = 1;
    row.mutable_values()[1] = 1;
    row.mutable_upper()[0] = 1;
    ASSERT_TRUE(model::IsSuccess(solver_->Solve(p, &sol)));
    EXPECT_LT((sol.x - x_ok).lpNorm<Eigen::Infinity>(), 1e-6);
  }
}

// x0 + x1 = 1 and x0 + x1 = 3.
TEST_P(QpBoundary, InfeasibleConstraintsArePrimalInfeasible) {
  model::Problem p;
  const auto x = p.AddVariables("x", 2);
  p.AddQuadraticCost("effort", {x}, Diagonal({1, 1}), Vec({0, 0}));
  p.AddLinearConstraint("a", {x}, Row({1, 1}), Vec({1}), Vec({1}));
  p.AddLinearConstraint("b", {x}, Row({1, 1}), Vec({3}), Vec({3}));
  model::Solution sol;
  EXPECT_EQ(solver_->Solve(p, &sol), SolveStatus::kPrimalInfeasible);
}

// min −x0 + x1² with x0 unbounded above.
TEST_P(QpBoundary, UnboundedObjectiveIsDualInfeasible) {
  model::Problem p;
  const auto x = p.AddVariables("x", 2);
  p.AddQuadraticCost("c", {x}, Diagonal({0, 1}), Vec({-1, 0}));
  p.AddLinearConstraint("floor", {x}, Row({1, 0}), Vec({0}), Vec({model::kInfinity}));
  model::Solution sol;
  EXPECT_EQ(solver_->Solve(p, &sol), SolveStatus::kDualInfeasible);
}

INSTANTIATE_TEST_SUITE_P(Solvers, QpBoundary, testing::Values("sparse", "dense"),
                         [](const auto& info) { return info.param; });

TEST(QpBoundary, UnknownSolverNameIsInvalidArgumentListingTheKnownOnes) {
  try {
    solvers::MakeSolver("nope");
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sparse"), std::string::npos) << e.what();
  }
}

// The raw solver classes on inconsistent standard-form data.
model::QpData SmallQp() {
  model::QpData qp;
  qp.P = Diagonal({1, 1});
  qp.q = Vec({1, -1});
  qp.A = Row({1, 1});
  qp.l = Vec({-1});
  qp.u = Vec({1});
  return qp;
}

template <typename Solver>
void ExpectSetupRejectsInconsistentData() {
  std::vector<std::pair<const char*, model::QpData>> bad;
  {
    model::QpData qp = SmallQp();
    qp.q = Vec({1, 2, 3});
    bad.emplace_back("q longer than P", qp);
  }
  {
    model::QpData qp = SmallQp();
    qp.A = Row({1, 1, 1});
    bad.emplace_back("A with 3 columns", qp);
  }
  {
    model::QpData qp = SmallQp();
    qp.u = Vec({1, 1});
    bad.emplace_back("u longer than l", qp);
  }
  {
    model::QpData qp = SmallQp();
    qp.l = Vec({2});
    bad.emplace_back("l > u", qp);
  }
  {
    model::QpData qp = SmallQp();
    qp.l = Vec({model::kInfinity});
    qp.u = Vec({model::kInfinity});
    bad.emplace_back("l = u = +inf", qp);
  }
  {
    model::QpData qp = SmallQp();
    qp.l = Vec({-std::numeric_limits<double>::infinity()});
    qp.u = Vec({-std::numeric_limits<double>::infinity()});
    bad.emplace_back("l = u = -inf", qp);
  }
  for (const auto& [name, qp] : bad) {
    SCOPED_TRACE(name);
    Solver solver;
    EXPECT_THROW(solver.Setup(qp), std::invalid_argument);
  }
  // A different problem than the one set up.
  Solver solver;
  solver.Setup(SmallQp());
  model::QpData other = SmallQp();
  other.q = Vec({1, 2, 3});
  other.P = Diagonal({1, 1, 1});
  other.A = Row({1, 1, 1});
  qp::QpResult result;
  EXPECT_THROW(solver.Solve(other, &result), std::invalid_argument);
}

TEST(SparseIpmSolver, RejectsInconsistentData) {
  ExpectSetupRejectsInconsistentData<qp::SparseIpmSolver>();
}
TEST(DenseActiveSetSolver, RejectsInconsistentData) {
  ExpectSetupRejectsInconsistentData<qp::DenseActiveSetSolver>();
}
TEST(PrimalDualActiveSetSolver, RejectsInconsistentData) {
  ExpectSetupRejectsInconsistentData<qp::PrimalDualActiveSetSolver>();
}

}  // namespace
}  // namespace steplab
