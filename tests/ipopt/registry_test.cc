#include "solvers/registry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/problem.h"

namespace steplab::solvers {
namespace {

model::SparseMatrix Identity(int n) {
  model::SparseMatrix I(n, n);
  I.setIdentity();
  I.makeCompressed();
  return I;
}

TEST(Registry, KnowsIpoptAndAuto) {
  const auto names = SolverNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "ipopt"), names.end());
  EXPECT_EQ(names.back(), "auto");
  auto s = MakeSolver("ipopt");
  EXPECT_STREQ(s->name(), "ipopt");
  EXPECT_TRUE(s->Supports(model::ProblemType::kNLP));
}

TEST(Registry, UnknownNameListsTheKnownOnes) {
  try {
    MakeSolver("gurobi");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("unknown solver 'gurobi'"), std::string::npos) << msg;
    for (const auto& n : SolverNames()) EXPECT_NE(msg.find(n), std::string::npos) << msg;
  }
}

TEST(Registry, OptionsReachTheBackEnd) {
  EXPECT_THROW(MakeSolver("ipopt", {{"no_such_option", 1}}), std::invalid_argument);
}

TEST(Registry, EveryNameSolvesAQp) {
  // min ½‖x − (1, 2)‖² s.t. x0 + x1 = 1 -> x = (0, 1).
  model::Problem p;
  const auto x = p.AddVariables("x", 2);
  p.AddQuadraticCost("distance", {x}, Identity(2), -Eigen::Vector2d(1, 2));
  model::SparseMatrix a = Eigen::RowVector2d(1, 1).sparseView();
  p.AddLinearConstraint("sum", {x}, a, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Ones(1));
  for (const auto& name : SolverNames()) {
    auto solver = MakeSolver(name);
    model::Solution s;
    EXPECT_EQ(solver->Solve(p, &s), model::SolveStatus::kSolved) << name;
    EXPECT_LE((s.x - Eigen::Vector2d(0, 1)).norm(), 1e-6) << name;
  }
}

// The native QP solvers by name, "pdas" among them (and never picked by auto).
TEST(Registry, KnowsTheNativeQpSolversByName) {
  const auto names = SolverNames();
  if (names.size() <= 2) GTEST_SKIP() << "built without steplab::qp";
  for (const char* name : {"sparse", "dense", "pdas"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
    auto s = MakeSolver(name);
    EXPECT_STREQ(s->name(), name);
    EXPECT_TRUE(s->Supports(model::ProblemType::kQP));
    EXPECT_FALSE(s->Supports(model::ProblemType::kNLP));
  }
  EXPECT_THROW(MakeSolver("pdas", {{"no_such_option", 1}}), std::invalid_argument);
  EXPECT_NO_THROW(MakeSolver("pdas", {{"warm_start", 0}, {"max_iterations", 20}}));
}

TEST(Registry, AutoPicksByProblemTypeAndSize) {
  const bool have_qp = SolverNames().size() > 2;
  model::Problem small, large;
  const auto xs = small.AddVariables("x", kAutoDenseMaxVariables);
  small.AddQuadraticCost("c", {xs}, Identity(kAutoDenseMaxVariables),
                         Eigen::VectorXd::Ones(kAutoDenseMaxVariables));
  const auto xl = large.AddVariables("x", kAutoDenseMaxVariables + 1);
  large.AddQuadraticCost("c", {xl}, Identity(kAutoDenseMaxVariables + 1),
                         Eigen::VectorXd::Ones(kAutoDenseMaxVariables + 1));
  EXPECT_STREQ(AutoSolverName(small), have_qp ? "dense" : "ipopt");
  // Only bounds (here none) besides the cost: pdas.
  EXPECT_STREQ(AutoSolverName(large), have_qp ? "pdas" : "ipopt");
  // Dense rows (a condensed MPC): dense up to kAutoDenseRowsMaxVariables.
  const int nd = 200;
  for (double density : {0.1, 0.3}) {
    model::Problem p;
    const auto x = p.AddVariables("x", nd);
    p.AddQuadraticCost("c", {x}, Identity(nd), Eigen::VectorXd::Ones(nd));
    const int rows = 30, per_row = static_cast<int>(density * nd);  // > 10 % of n: not pdas
    std::vector<Eigen::Triplet<double>> t;
    for (int r = 0; r < rows; ++r)
      for (int j = 0; j < per_row; ++j) t.emplace_back(r, (r + j) % nd, 1.0);
    model::SparseMatrix A(rows, nd);
    A.setFromTriplets(t.begin(), t.end());
    p.AddLinearConstraint("rows", {x}, A, Eigen::VectorXd::Constant(rows, -1),
                          Eigen::VectorXd::Constant(rows, 1));
    EXPECT_STREQ(AutoSolverName(p), !have_qp ? "ipopt" : density > 0.2 ? "dense" : "sparse")
        << density;
  }
  // Mostly bounds: pdas up to 10 % of n linear rows, an LP never.
  for (int rows : {20, 21}) {
    for (bool lp : {false, true}) {
      model::Problem p;
      const auto x = p.AddVariables("x", nd);
      p.AddQuadraticCost("c", {x}, lp ? model::SparseMatrix(nd, nd) : Identity(nd),
                         Eigen::VectorXd::Ones(nd));
      p.SetVariableBounds(x, Eigen::VectorXd::Constant(nd, -1), Eigen::VectorXd::Constant(nd, 1));
      std::vector<Eigen::Triplet<double>> t;
      for (int r = 0; r < rows; ++r) t.emplace_back(r, r, 1.0), t.emplace_back(r, r + 1, 1.0);
      model::SparseMatrix A(rows, nd);
      A.setFromTriplets(t.begin(), t.end());
      p.AddLinearConstraint("rows", {x}, A, Eigen::VectorXd::Constant(rows, -1),
                            Eigen::VectorXd::Constant(rows, 1));
      EXPECT_STREQ(AutoSolverName(p), !have_qp ? "ipopt" : (!lp && rows <= 20) ? "pdas" : "sparse")
          << rows << (lp ? " LP" : " QP");
    }
  }

  class Quartic : public model::NonlinearCost {
   public:
    explicit Quartic(model::BlockId b) : NonlinearCost("quartic", {b}) {}
    double Evaluate(const Eigen::VectorXd& x) const override { return std::pow(x[0] - 1, 4); }
    void FillGradient(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g) const override {
      g[0] = 4 * std::pow(x[0] - 1, 3);
    }
  };
  model::Problem nlp;
  const auto z = nlp.AddVariables("z", 1);
  nlp.AddNonlinearCost(std::make_shared<Quartic>(z));
  EXPECT_STREQ(AutoSolverName(nlp), "ipopt");
  auto solver = MakeSolver("auto");
  model::Solution s;
  EXPECT_TRUE(model::IsSuccess(solver->Solve(nlp, &s)));
  EXPECT_NEAR(s.x[0], 1.0, 1e-2);
  EXPECT_TRUE(model::IsSuccess(solver->Solve(large, &s)));
  EXPECT_NEAR(s.x[0], -1.0, 1e-6);
  if (have_qp) {
    EXPECT_STREQ(s.backend, "pdas");
  }
}

// "auto" keeps the back-end's own name of what answered: pdas names its
// interior-point fallback (here: certifying an infeasible QP).
TEST(Registry, AutoReportsThePdasFallback) {
  if (SolverNames().size() <= 2) GTEST_SKIP() << "built without the qp solvers";
  const int n = kAutoDenseMaxVariables + 1;
  model::Problem p;
  const auto x = p.AddVariables("x", n);
  p.AddQuadraticCost("c", {x}, Identity(n), Eigen::VectorXd::Zero(n));
  p.SetVariableBounds(x, Eigen::VectorXd::Zero(n), Eigen::VectorXd::Ones(n));
  model::SparseMatrix sum(1, n);
  for (int j = 0; j < n; ++j) sum.insert(0, j) = 1.0;
  p.AddLinearConstraint("sum", {x}, sum, Eigen::VectorXd::Constant(1, 2.0 * n),
                        Eigen::VectorXd::Constant(1, 1e20));
  ASSERT_STREQ(AutoSolverName(p), "pdas");
  auto solver = MakeSolver("auto");
  model::Solution s;
  EXPECT_EQ(solver->Solve(p, &s), model::SolveStatus::kPrimalInfeasible);
  EXPECT_STREQ(s.backend, "pdas(sparse)");
}


// Every back-end takes the common options under one name and type.
TEST(Registry, EveryBackEndTakesTheCommonOptions) {
  model::Problem p;
  const auto x = p.AddVariables("x", 2);
  p.AddQuadraticCost("distance", {x}, Identity(2), -Eigen::Vector2d(1, 2));
  model::SparseMatrix a = Eigen::RowVector2d(1, 1).sparseView();
  p.AddLinearConstraint("sum", {x}, a, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Ones(1));
  for (const auto& name : SolverNames()) {
    SCOPED_TRACE(name);
    auto solver = MakeSolver(name, {{"tolerance", 1e-7},
                                    {"max_iterations", 100},
                                    {"time_limit_s", 10.0},
                                    {"warm_start", 1}});
    model::Solution s;
    EXPECT_EQ(solver->Solve(p, &s), model::SolveStatus::kSolved);
    EXPECT_LE((s.x - Eigen::Vector2d(0, 1)).norm(), 1e-6);
    EXPECT_NE(std::string(s.message), "");
    // Same type everywhere: warm_start is an int 0/1, never "yes".
    EXPECT_THROW(MakeSolver(name, {{"warm_start", std::string("yes")}}), std::invalid_argument);
    EXPECT_THROW(MakeSolver(name, {{"max_iterations", 2.5}}), std::invalid_argument);
    EXPECT_THROW(MakeSolver(name, {{"tolerance", std::string("tight")}}), std::invalid_argument);
    EXPECT_THROW(MakeSolver(name, {{"time_limit_s", -1.0}}), std::invalid_argument);
  }
}

std::string ErrorOf(const std::string& name, const model::SolverOptions& options) {
  try {
    MakeSolver(name, options);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// auto checks every option when it is made, not at its first Solve.
TEST(Registry, AutoChecksEveryOptionWhenMade) {
  EXPECT_NE(ErrorOf("auto", {{"tolerence", 1e-6}}).find("tolerence"), std::string::npos);
  EXPECT_NE(ErrorOf("auto", {{"warm_start", std::string("yes")}}).find("warm_start"),
            std::string::npos);
  EXPECT_NE(ErrorOf("auto", {{"ipopt.no_such_option", 1}}).find("no_such_option"),
            std::string::npos);
  EXPECT_NE(ErrorOf("auto", {{"nope.tolerance", 1e-6}}).find("<back-end>.<option>"),
            std::string::npos);
  EXPECT_NE(ErrorOf("auto", {{"ipopt.", 1}}).find("ipopt."), std::string::npos);
  if (SolverNames().size() <= 2) return;
  // A back-end's own option, unscoped, reaches back-ends that do not know it.
  const std::string unscoped = ErrorOf("auto", {{"eps_rel", 0.0}});
  EXPECT_NE(unscoped.find("eps_rel"), std::string::npos) << unscoped;
  EXPECT_NE(unscoped.find("<back-end>.<option>"), std::string::npos) << unscoped;
  EXPECT_EQ(ErrorOf("auto", {{"sparse.eps_rel", 0.0},
                             {"pdas.max_iterations", 50},
                             {"dense.tolerance", 1e-8},
                             {"ipopt.acceptable_tol", 1e-6},
                             {"tolerance", 1e-7}}),
            "");
  EXPECT_NE(ErrorOf("auto", {{"pdas.max_iterations", 0}}).find("pdas"), std::string::npos);
  // Ipopt's own name and the common one for the same setting: refused.
  EXPECT_NE(ErrorOf("auto", {{"tolerance", 1e-7}, {"ipopt.tol", 1e-9}}).find("'tol'"),
            std::string::npos);
}

// A QP auto gives to pdas (bounds only besides one row, n > 60).
void BuildBoxQp(model::Problem* p, int n) {
  const auto x = p->AddVariables("x", n);
  p->AddQuadraticCost("c", {x}, Identity(n), -Eigen::VectorXd::LinSpaced(n, -3, 3));
  p->SetVariableBounds(x, -Eigen::VectorXd::Ones(n), Eigen::VectorXd::Ones(n));
  model::SparseMatrix sum(1, n);
  for (int j = 0; j < n; ++j) sum.insert(0, j) = 1.0;
  p->AddLinearConstraint("sum", {x}, sum, Eigen::VectorXd::Constant(1, -1.0),
                         Eigen::VectorXd::Constant(1, 1.0));
}

// Scoped options reach only their back-end; the solution says why auto chose it.
TEST(Registry, AutoScopesOptionsAndSaysWhy) {
  if (SolverNames().size() <= 2) GTEST_SKIP() << "built without the qp solvers";
  const int n = kAutoDenseMaxVariables + 20;
  model::Problem p;
  BuildBoxQp(&p, n);
  ASSERT_STREQ(AutoSolverName(p), "pdas");
  model::Solution s;
  auto plain = MakeSolver("auto");
  ASSERT_EQ(plain->Solve(p, &s), model::SolveStatus::kSolved);
  EXPECT_STREQ(s.backend, "pdas");
  const int pdas_iterations = s.iterations;
  ASSERT_GT(pdas_iterations, 1);
  const std::string why = s.selection;
  EXPECT_NE(why.find("dense: no (n = 80 > 60)"), std::string::npos) << why;
  EXPECT_NE(why.find("pdas: chosen"), std::string::npos) << why;
  EXPECT_NE(why.find("-> pdas: solved"), std::string::npos) << why;

  // pdas limited to one iteration: its fallback answers, and says so; the
  // same limit scoped to dense changes nothing here.
  auto limited = MakeSolver("auto", {{"pdas.max_iterations", 1}});
  model::Solution f;
  ASSERT_EQ(limited->Solve(p, &f), model::SolveStatus::kSolved);
  EXPECT_STREQ(f.backend, "pdas(sparse)");
  EXPECT_NE(std::string(f.message).find("fell back to sparse"), std::string::npos) << f.message;
  EXPECT_NE(std::string(f.selection).find("-> pdas(sparse): solved"), std::string::npos)
      << f.selection;
  auto other = MakeSolver("auto", {{"dense.max_iterations", 1}});
  model::Solution d;
  ASSERT_EQ(other->Solve(p, &d), model::SolveStatus::kSolved);
  EXPECT_STREQ(d.backend, "pdas");
  EXPECT_EQ(d.iterations, pdas_iterations);

  // A scoped value wins over the unscoped one for its back-end.
  auto both = MakeSolver("auto", {{"max_iterations", 1}, {"pdas.max_iterations", 50}});
  ASSERT_EQ(both->Solve(p, &d), model::SolveStatus::kSolved);
  EXPECT_STREQ(d.backend, "pdas");
}

// The message names the limit that stopped a back-end.
TEST(Registry, MessageSaysWhyTheSolveStopped) {
  if (SolverNames().size() <= 2) GTEST_SKIP() << "built without the qp solvers";
  model::Problem p;
  BuildBoxQp(&p, 30);
  for (const char* name : {"sparse", "ipopt"}) {
    SCOPED_TRACE(name);
    auto solver = MakeSolver(name, {{"max_iterations", 1}});
    model::Solution s;
    EXPECT_EQ(solver->Solve(p, &s), model::SolveStatus::kIterationLimit);
    EXPECT_NE(std::string(s.message).find(std::string(name) == "ipopt" ? "max_iter = 1"
                                                                      : "max_iterations = 1"),
              std::string::npos)
        << s.message;
  }
}

}  // namespace
}  // namespace steplab::solvers
