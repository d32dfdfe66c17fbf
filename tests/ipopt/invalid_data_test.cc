// NaN / Inf data given to every back-end (solvers::SolverNames(), Ipopt
// included): each solve with such data returns kInvalidProblem with a message
// naming the term and entry, on the first solve of a structure as after a good
// solve, never throws and never reports "solved"; once the data are fixed
// the same solver solves again.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "model/problem.h"
#include "solvers/registry.h"

namespace steplab::solvers {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// min ½‖x‖² + x0 − x1 s.t. −1 ≤ x0 + x1 ≤ 1, −10 ≤ x ≤ 10 (a QP every
// back-end solves; with "auto" it goes to dense).
struct Qp {
  model::Problem p;
  model::QuadraticCost* cost = nullptr;
  model::LinearConstraint* row = nullptr;
  model::BlockId x = 0;
  Qp() {
    x = p.AddVariables("x", 2, Eigen::Vector2d(-10, -10), Eigen::Vector2d(10, 10),
                       Eigen::Vector2d::Zero());
    model::SparseMatrix I(2, 2);
    I.setIdentity();
    I.makeCompressed();
    cost = &p.AddQuadraticCost("effort", {x}, I, Eigen::Vector2d(1, -1));
    model::SparseMatrix a = Eigen::RowVector2d(1, 1).sparseView();
    a.makeCompressed();
    row = &p.AddLinearConstraint("sum", {x}, a, Eigen::VectorXd::Constant(1, -1),
                                 Eigen::VectorXd::Constant(1, 1));
  }
};

struct Corruption {
  const char* what;
  std::vector<std::string> fragments;  // the message names these
  std::function<void(Qp&)> apply;
};

std::vector<Corruption> Corruptions() {
  return {
      {"hessian_nan", {"quadratic cost 'effort'", "P(1,1)", "nan"},
       [](Qp& q) { q.cost->mutable_hessian_values()[1] = kNaN; }},
      {"hessian_inf", {"quadratic cost 'effort'", "P(0,0)", "inf"},
       [](Qp& q) { q.cost->mutable_hessian_values()[0] = kInf; }},
      {"linear_cost_nan", {"quadratic cost 'effort'", "q(0)", "nan"},
       [](Qp& q) { q.cost->mutable_linear()[0] = kNaN; }},
      {"coefficient_nan", {"linear constraint 'sum'", "A(0,1)", "nan"},
       [](Qp& q) { q.row->mutable_values()[1] = kNaN; }},
      {"coefficient_inf", {"linear constraint 'sum'", "A(0,0)", "inf"},
       [](Qp& q) { q.row->mutable_values()[0] = -kInf; }},
      {"row_bound_nan", {"linear constraint 'sum'", "upper bound 0", "nan"},
       [](Qp& q) { q.row->mutable_upper()[0] = kNaN; }},
      {"row_lower_bound_plus_inf", {"linear constraint 'sum'", "lower bound 0", "inf"},
       [](Qp& q) {
         q.row->mutable_lower()[0] = kInf;
         q.row->mutable_upper()[0] = kInf;
       }},
      // The layer refuses a NaN variable bound itself (SetVariableBounds
      // throws); +inf as a lower bound passes it and reaches the solver.
      {"variable_bound_plus_inf", {"variable block 'x'", "lower bound 1", "inf"},
       [](Qp& q) {
         q.p.SetVariableBounds(q.x, Eigen::Vector2d(-10, kInf), Eigen::Vector2d(10, kInf));
       }},
  };
}

void ExpectInvalid(model::Solver& solver, Qp& q, const Corruption& c) {
  model::Solution s;
  model::SolveStatus status = model::SolveStatus::kNotSolved;
  ASSERT_NO_THROW(status = solver.Solve(q.p, &s));
  EXPECT_EQ(status, model::SolveStatus::kInvalidProblem);
  EXPECT_EQ(s.status, model::SolveStatus::kInvalidProblem);
  for (const std::string& f : c.fragments)
    EXPECT_NE(std::string(s.message).find(f), std::string::npos)
        << "'" << f << "' not in: " << s.message;
}

class InvalidData : public testing::TestWithParam<std::string> {};

TEST_P(InvalidData, FirstSolveIsInvalidProblemNamingTheEntry) {
  for (const Corruption& c : Corruptions()) {
    SCOPED_TRACE(c.what);
    Qp q;
    c.apply(q);
    auto solver = MakeSolver(GetParam());
    ExpectInvalid(*solver, q, c);
    ExpectInvalid(*solver, q, c);  // and again
  }
}

TEST_P(InvalidData, AfterAGoodSolveIsInvalidProblemThenRecovers) {
  for (const Corruption& c : Corruptions()) {
    SCOPED_TRACE(c.what);
    Qp q;
    auto solver = MakeSolver(GetParam());
    model::Solution good;
    ASSERT_EQ(solver->Solve(q.p, &good), model::SolveStatus::kSolved);
    const Eigen::VectorXd x_ok = good.x;
    c.apply(q);
    ExpectInvalid(*solver, q, c);
    // Repaired in place: the same solver solves it again.
    Qp fresh;
    q.cost->UpdateHessian(fresh.cost->P());
    q.cost->SetLinear(fresh.cost->q());
    q.row->mutable_values()[0] = 1;
    q.row->mutable_values()[1] = 1;
    q.row->SetBounds(Eigen::VectorXd::Constant(1, -1), Eigen::VectorXd::Constant(1, 1));
    q.p.SetVariableBounds(q.x, Eigen::Vector2d(-10, -10), Eigen::Vector2d(10, 10));
    model::Solution again;
    ASSERT_EQ(solver->Solve(q.p, &again), model::SolveStatus::kSolved) << again.message;
    EXPECT_LT((again.x - x_ok).lpNorm<Eigen::Infinity>(), 1e-6);
  }
}

TEST(InvalidDataLayer, NanVariableBoundIsRefusedWhenSet) {
  Qp q;
  EXPECT_THROW(q.p.SetVariableBounds(q.x, Eigen::Vector2d(kNaN, 0), Eigen::Vector2d(1, 1)),
               std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(EveryBackEnd, InvalidData, testing::ValuesIn(SolverNames()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace steplab::solvers
