// IpoptSolver on problems with known solutions: HS071 (exact Hessian and
// L-BFGS), QPs with closed-form solutions, multiplier signs, infeasible and
// unbounded problems, warm start, structure changes between solves.
#include "ipopt/ipopt_solver.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "hs071.h"
#include "model/problem.h"
#include "model/qp_data.h"

namespace steplab::ipopt {
namespace {

using model::SolveStatus;
using model::SparseMatrix;

SparseMatrix Sparse(const Eigen::MatrixXd& dense) {
  SparseMatrix s = dense.sparseView();
  s.makeCompressed();
  return s;
}

// HS071 solved with tol 1e-14 and bound_relax_factor 0 (Ipopt 3.11.9, mumps).
// (tests/ipopt: computed once with IpoptSolver({{"tol", 1e-14}, {"bound_relax_factor", 0.0}});
// residuals 0 / 1.1e-15 / 2.0e-15.)
const Eigen::Vector4d kHs071X(1.0, 4.7429996372644165, 3.8211499841848751, 1.379408293172671);
const double kHs071F = 17.014017289156303;

TEST(IpoptSolver, Hs071ExactHessianTo1e8) {
  model::Problem p;
  examples::hs071::AddHs071(&p);
  ASSERT_TRUE(p.NlpHasExactHessian());
  // Ipopt relaxes inequality bounds by bound_relax_factor (1e-8, relative);
  // switch it off to compare with the reference to 1e-8.
  IpoptSolver solver({{"tol", 1e-10}, {"bound_relax_factor", 0.0}});
  model::Solution s;
  ASSERT_EQ(solver.Solve(p, &s), SolveStatus::kSolved) << s.solver_status;
  EXPECT_STREQ(s.solver_status, "Solve_Succeeded");
  EXPECT_LE((s.x - kHs071X).lpNorm<Eigen::Infinity>(), 1e-8);
  EXPECT_NEAR(s.objective, kHs071F, 1e-8);
  EXPECT_LE(s.primal_residual, 1e-8);
  EXPECT_LE(s.dual_residual, 1e-8);
  EXPECT_LE(s.duality_gap, 1e-8);
  EXPECT_GT(s.iterations, 0);
  EXPECT_LT(s.iterations, 30);
  // Product ≥ 25 is active at its lower side (y < 0); ‖x‖² = 40 too.
  EXPECT_LT(s.y_rows[0], -0.1);
  EXPECT_NE(s.y_rows[1], 0.0);
  // x0 = 1 is at its lower bound: y_bounds < 0 there, 0 elsewhere.
  EXPECT_LT(s.y_bounds[0], -0.1);
  EXPECT_NEAR(s.y_bounds[1], 0.0, 1e-6);
  EXPECT_GE(s.timing.total_s, s.timing.solver_s);
  EXPECT_GT(s.timing.evaluation_s, 0.0);
}

TEST(IpoptSolver, Hs071DefaultOptionsWithinIpoptsBoundRelaxation) {
  model::Problem p;
  examples::hs071::AddHs071(&p);
  IpoptSolver solver;
  model::Solution s;
  ASSERT_EQ(solver.Solve(p, &s), SolveStatus::kSolved);
  // Default bound_relax_factor 1e-8 lets x0 x1 x2 x3 ≥ 25 slip by ≤ 25e-8.
  EXPECT_LE(s.primal_residual, 25 * 1e-8 * 1.01);
  EXPECT_LE((s.x - kHs071X).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_NEAR(s.objective, kHs071F, 1e-6);
}

// HS071's objective without a Hessian: the problem then has no exact
// Hessian and Ipopt runs with limited memory (L-BFGS).
class ObjectiveWithoutHessian : public examples::hs071::Objective {
 public:
  using Objective::Objective;
  bool HasHessian() const override { return false; }
};

TEST(IpoptSolver, Hs071LimitedMemoryWhenATermHasNoHessian) {
  model::Problem p;
  const auto x = p.AddVariables("x", 4, Eigen::Vector4d::Constant(1.0),
                                Eigen::Vector4d::Constant(5.0), Eigen::Vector4d(1, 5, 5, 1));
  p.AddNonlinearCost(std::make_shared<ObjectiveWithoutHessian>(x));
  p.AddNonlinearConstraint(std::make_shared<examples::hs071::Constraints>(x));
  ASSERT_FALSE(p.NlpHasExactHessian());
  IpoptSolver solver({{"bound_relax_factor", 0.0}});
  model::Solution s;
  ASSERT_EQ(solver.Solve(p, &s), SolveStatus::kSolved) << s.solver_status;
  EXPECT_LE((s.x - kHs071X).lpNorm<Eigen::Infinity>(), 1e-6);

  // Forcing the exact Hessian on such a problem is refused, not ignored.
  IpoptSolver exact({{"hessian_approximation", std::string("exact")}});
  EXPECT_EQ(exact.Solve(p, &s), SolveStatus::kInvalidProblem);
  EXPECT_STREQ(s.solver_status, "Exact_Hessian_Unavailable");
}

// min ½‖x − c‖² s.t. Σx = 1: x = c + (1 − Σc)/n, y = (Σc − 1)/n... with the
// layer's sign: ∇f + aᵀy = 0 -> x − c + y·1 = 0 -> y = (Σc − 1)/n.
TEST(IpoptSolver, EqualityQpClosedFormTo1e8) {
  const int n = 5;
  Eigen::VectorXd c(n);
  c << 0.3, -1.2, 2.0, 0.7, 0.1;
  model::Problem p;
  const auto x = p.AddVariables("x", n);
  p.AddQuadraticCost("distance", {x}, Sparse(Eigen::MatrixXd::Identity(n, n)), -c,
                     0.5 * c.squaredNorm());
  p.AddLinearConstraint("sum", {x}, Sparse(Eigen::RowVectorXd::Ones(n)), Eigen::VectorXd::Ones(1),
                        Eigen::VectorXd::Ones(1));
  ASSERT_EQ(p.type(), model::ProblemType::kQP);
  IpoptSolver solver;
  model::Solution s;
  ASSERT_EQ(solver.Solve(p, &s), SolveStatus::kSolved);
  const double shift = (1 - c.sum()) / n;
  EXPECT_LE((s.x - (c.array() + shift).matrix()).lpNorm<Eigen::Infinity>(), 1e-8);
  EXPECT_NEAR(s.y_rows[0], -shift, 1e-8);
  EXPECT_NEAR(s.objective, 0.5 * n * shift * shift, 1e-8);
  EXPECT_LE(s.dual_residual, 1e-8);
  EXPECT_LE(s.primal_residual, 1e-8);
  EXPECT_LE(s.duality_gap, 1e-7);
  // A QP converges in a handful of Newton steps.
  EXPECT_LE(s.iterations, 5);
}

// min ½‖x − c‖² with x ≤ u and x0 + x1 ≤ 1: the signs of the multipliers.
TEST(IpoptSolver, MultiplierSignsFollowTheLayerConvention) {
  model::Problem p;
  // Block "a" (2): row a0 + a1 ≤ 1 binds (c = (1, 1) -> a = (0.5, 0.5), y = 0.5).
  // Block "b" (2): b ≤ (0.25, 10) with c = (1, 1) -> b0 = 0.25 (y_bounds = 0.75),
  //                b ≥ (-10, 3)              -> b1 = 3 (y_bounds = -2).
  const auto a = p.AddVariables("a", 2);
  const auto b = p.AddVariables("b", 2, Eigen::Vector2d(-10, 3), Eigen::Vector2d(0.25, 10),
                                Eigen::Vector2d(0, 5));
  const Eigen::Vector4d c(1, 1, 1, 1);
  p.AddQuadraticCost("distance", {a, b}, Sparse(Eigen::Matrix4d::Identity()), -c);
  p.AddLinearConstraint("sum", {a}, Sparse(Eigen::RowVector2d(1, 1)),
                        Eigen::VectorXd::Constant(1, -model::kInfinity), Eigen::VectorXd::Ones(1));
  IpoptSolver solver({{"bound_relax_factor", 0.0}});
  model::Solution s;
  ASSERT_EQ(solver.Solve(p, &s), SolveStatus::kSolved);
  EXPECT_LE((s.x - Eigen::Vector4d(0.5, 0.5, 0.25, 3)).lpNorm<Eigen::Infinity>(), 1e-8);
  EXPECT_NEAR(s.y_rows[0], 0.5, 1e-7);  // upper side active: y > 0
  EXPECT_NEAR(s.y_bounds[0], 0.0, 1e-7);
  EXPECT_NEAR(s.y_bounds[2], 0.75, 1e-7);  // upper bound active: y > 0
  EXPECT_NEAR(s.y_bounds[3], -2.0, 1e-7);  // lower bound active: y < 0
  // The residuals agree with the QP view's (qpbenchmark) definition.
  const model::QpData& qp = p.LowerToQp();
  Eigen::VectorXd y(qp.m());
  y << s.y_rows, s.y_bounds;
  const model::QpResiduals r = model::ComputeQpResiduals(qp, s.x, y);
  EXPECT_NEAR(s.primal_residual, r.primal, 1e-12);
  EXPECT_NEAR(s.dual_residual, r.dual, 1e-12);
  EXPECT_NEAR(s.duality_gap, r.gap, 1e-10);
}

TEST(IpoptSolver, FixedVariableGetsItsMultiplierFromStationarity) {
  model::Problem p;
  // x fixed at 2 by its bounds; cost ½(x − 5)²: y_bounds = −(x − 5) = 3.
  const auto x = p.AddVariables("x", 1, Eigen::VectorXd::Constant(1, 2.0),
                                Eigen::VectorXd::Constant(1, 2.0), Eigen::VectorXd::Zero(1));
  const auto z = p.AddVariables("z", 1);
  p.AddQuadraticCost("pull", {x, z}, Sparse(Eigen::Matrix2d::Identity()), Eigen::Vector2d(-5, -1));
  IpoptSolver solver;
  model::Solution s;
  ASSERT_EQ(solver.Solve(p, &s), SolveStatus::kSolved);
  EXPECT_NEAR(s.x[0], 2.0, 1e-12);
  EXPECT_NEAR(s.x[1], 1.0, 1e-8);
  EXPECT_NEAR(s.y_bounds[0], 3.0, 1e-8);
  EXPECT_LE(s.dual_residual, 1e-8);
}

TEST(IpoptSolver, InfeasibleProblemIsPrimalInfeasible) {
  model::Problem p;
  const auto x = p.AddVariables("x", 2);
  p.AddQuadraticCost("effort", {x}, Sparse(Eigen::Matrix2d::Identity()), Eigen::Vector2d::Zero());
  // x0 + x1 ≥ 2 and x0 + x1 ≤ 1.
  p.AddLinearConstraint("at_least", {x}, Sparse(Eigen::RowVector2d(1, 1)),
                        Eigen::VectorXd::Constant(1, 2.0),
                        Eigen::VectorXd::Constant(1, model::kInfinity));
  p.AddLinearConstraint("at_most", {x}, Sparse(Eigen::RowVector2d(1, 1)),
                        Eigen::VectorXd::Constant(1, -model::kInfinity),
                        Eigen::VectorXd::Constant(1, 1.0));
  IpoptSolver solver;
  model::Solution s;
  EXPECT_EQ(solver.Solve(p, &s), SolveStatus::kPrimalInfeasible);
  EXPECT_STREQ(s.solver_status, "Infeasible_Problem_Detected");
  EXPECT_FALSE(model::IsSuccess(s.status));
  EXPECT_EQ(s.x.size(), 2);
}

TEST(IpoptSolver, LinearProgram) {
  // min −x0 − 2 x1 s.t. x0 + x1 ≤ 1, x ≥ 0: x = (0, 1), y_row = 2.
  model::Problem p;
  const auto x = p.AddVariables("x", 2, Eigen::Vector2d::Zero(),
                                Eigen::Vector2d::Constant(model::kInfinity), Eigen::Vector2d::Zero());
  p.AddQuadraticCost("linear", {x}, SparseMatrix(2, 2), Eigen::Vector2d(-1, -2));
  p.AddLinearConstraint("budget", {x}, Sparse(Eigen::RowVector2d(1, 1)),
                        Eigen::VectorXd::Constant(1, -model::kInfinity), Eigen::VectorXd::Ones(1));
  ASSERT_EQ(p.type(), model::ProblemType::kLP);
  IpoptSolver solver({{"bound_relax_factor", 0.0}});
  model::Solution s;
  ASSERT_EQ(solver.Solve(p, &s), SolveStatus::kSolved) << s.solver_status;
  EXPECT_LE((s.x - Eigen::Vector2d(0, 1)).lpNorm<Eigen::Infinity>(), 1e-7);
  EXPECT_NEAR(s.y_rows[0], 2.0, 1e-6);
  EXPECT_NEAR(s.y_bounds[0], -1.0, 1e-6);  // x0 ≥ 0 active: lower side, y < 0
  EXPECT_NEAR(s.objective, -2.0, 1e-7);
}

TEST(IpoptSolver, UnboundedProblemIsDualInfeasible) {
  // min −x0 s.t. x0 ≥ 0: the objective is unbounded below.
  model::Problem p;
  const auto x = p.AddVariables("x", 1, Eigen::VectorXd::Zero(1),
                                Eigen::VectorXd::Constant(1, model::kInfinity),
                                Eigen::VectorXd::Zero(1));
  p.AddQuadraticCost("linear", {x}, SparseMatrix(1, 1), Eigen::VectorXd::Constant(1, -1.0));
  IpoptSolver solver;
  model::Solution s;
  EXPECT_EQ(solver.Solve(p, &s), SolveStatus::kDualInfeasible) << s.solver_status;
  EXPECT_STREQ(s.solver_status, "Diverging_Iterates");
}

TEST(IpoptSolver, IterationLimit) {
  model::Problem p;
  examples::hs071::AddHs071(&p);
  IpoptSolver solver({{"max_iter", 2}});
  model::Solution s;
  EXPECT_EQ(solver.Solve(p, &s), SolveStatus::kIterationLimit);
  EXPECT_STREQ(s.solver_status, "Maximum_Iterations_Exceeded");
  EXPECT_EQ(s.iterations, 2);
}

TEST(IpoptSolver, ValueUpdatesBetweenSolvesAreSeen) {
  // min ½‖x − c‖² s.t. a·x = b, re-solved with new c, a and b on one pattern.
  model::Problem p;
  const auto x = p.AddVariables("x", 2);
  auto& cost = p.AddQuadraticCost("distance", {x}, Sparse(Eigen::Matrix2d::Identity()),
                                  Eigen::Vector2d::Zero());
  auto& row = p.AddLinearConstraint("plane", {x}, Sparse(Eigen::RowVector2d(1, 1)),
                                    Eigen::VectorXd::Ones(1), Eigen::VectorXd::Ones(1));
  IpoptSolver solver;
  model::Solution s;
  ASSERT_EQ(solver.Solve(p, &s), SolveStatus::kSolved);
  EXPECT_LE((s.x - Eigen::Vector2d(0.5, 0.5)).norm(), 1e-8);
  const auto version = p.structure_version();
  for (int tick = 1; tick <= 3; ++tick) {
    const Eigen::Vector2d a(1.0, 2.0 * tick), c(tick, -tick);
    const double b = 3.0 * tick;
    cost.SetLinear(-c);
    row.mutable_values()[0] = a[0];
    row.mutable_values()[1] = a[1];
    row.SetBounds(Eigen::VectorXd::Constant(1, b), Eigen::VectorXd::Constant(1, b));
    ASSERT_EQ(solver.Solve(p, &s), SolveStatus::kSolved);
    // Projection of c onto the plane a·x = b.
    const Eigen::Vector2d expected = c + a * (b - a.dot(c)) / a.squaredNorm();
    EXPECT_LE((s.x - expected).norm(), 1e-8) << "tick " << tick;
  }
  EXPECT_EQ(p.structure_version(), version);
}

TEST(IpoptSolver, StructureChangeBetweenSolvesIsSetUpAgain) {
  model::Problem p;
  const auto x = p.AddVariables("x", 2);
  p.AddQuadraticCost("distance", {x}, Sparse(Eigen::Matrix2d::Identity()),
                     -Eigen::Vector2d(1, 2));
  IpoptSolver solver;
  model::Solution s;
  ASSERT_EQ(solver.Solve(p, &s), SolveStatus::kSolved);
  EXPECT_LE((s.x - Eigen::Vector2d(1, 2)).norm(), 1e-8);
  const auto z = p.AddVariables("z", 1);
  p.AddLinearConstraint("link", {x, z}, Sparse(Eigen::RowVector3d(1, 1, -1)),
                        Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
  p.SetVariableBounds(z, Eigen::VectorXd::Constant(1, -model::kInfinity),
                      Eigen::VectorXd::Constant(1, 1.0));
  ASSERT_EQ(solver.Solve(p, &s), SolveStatus::kSolved);
  ASSERT_EQ(s.x.size(), 3);
  // x0 + x1 ≤ 1 binds: x = (1, 2) − 1·(1, 1) = (0, 1).
  EXPECT_LE((s.x - Eigen::Vector3d(0, 1, 1)).norm(), 1e-7);
  // A second, different problem object with the same solver.
  model::Problem q;
  examples::hs071::AddHs071(&q);
  ASSERT_EQ(solver.Solve(q, &s), SolveStatus::kSolved);
  EXPECT_EQ(s.x.size(), 4);
}

TEST(IpoptSolver, WarmStartTakesPrimalAndDualValuesFromTheSolution) {
  // No variable bounds and only equality rows, so Ipopt does not move the
  // warm start point: with max_iter = 0 it returns it unchanged.
  model::Problem p;
  const auto x = p.AddVariables("x", 3);
  p.AddQuadraticCost("distance", {x}, Sparse(Eigen::Matrix3d::Identity()),
                     -Eigen::Vector3d(1, 2, 3));
  p.AddLinearConstraint("sum", {x}, Sparse(Eigen::RowVector3d(1, 1, 1)),
                        Eigen::VectorXd::Ones(1), Eigen::VectorXd::Ones(1));
  model::Solution s;
  s.x = Eigen::Vector3d(0.25, 0.5, 0.25);
  s.y_rows = Eigen::VectorXd::Constant(1, 0.7);
  s.y_bounds = Eigen::Vector3d::Zero();
  IpoptSolver warm({{"warm_start", 1}, {"max_iter", 0}});
  warm.Solve(p, &s);
  EXPECT_EQ(s.status, SolveStatus::kIterationLimit);
  EXPECT_LE((s.x - Eigen::Vector3d(0.25, 0.5, 0.25)).norm(), 1e-12);
  EXPECT_NEAR(s.y_rows[0], 0.7, 1e-12);

  // warm_start = 0 (the default) starts from the blocks' initial values.
  IpoptSolver cold({{"max_iter", 0}});
  s.x = Eigen::Vector3d(0.25, 0.5, 0.25);
  cold.Solve(p, &s);
  EXPECT_LE(s.x.norm(), 1e-12);

  // A solution not sized for the problem is not used.
  model::Solution wrong;
  wrong.x = Eigen::Vector2d(4, 4);
  warm.Solve(p, &wrong);
  EXPECT_LE(wrong.x.norm(), 1e-12);
}

TEST(IpoptSolver, WarmStartFromTheSolutionConvergesToIt) {
  model::Problem p;
  examples::hs071::AddHs071(&p);
  IpoptSolver cold;
  model::Solution s;
  ASSERT_EQ(cold.Solve(p, &s), SolveStatus::kSolved);
  const Eigen::VectorXd x_cold = s.x;
  IpoptSolver warm({{"warm_start", 1},
                    {"warm_start_bound_push", 1e-9},
                    {"warm_start_mult_bound_push", 1e-9},
                    {"mu_init", 1e-8}});
  ASSERT_EQ(warm.Solve(p, &s), SolveStatus::kSolved) << s.solver_status;
  EXPECT_LE((s.x - x_cold).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_LT(s.iterations, 8);  // the cold start takes 8
}

// A term whose code throws: the exception leaves Solve unchanged.
class ThrowingCost : public model::NonlinearCost {
 public:
  explicit ThrowingCost(model::BlockId b) : NonlinearCost("throws", {b}) {}
  double Evaluate(const Eigen::VectorXd&) const override {
    throw std::runtime_error("term failed");
  }
  void FillGradient(const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> g) const override {
    g.setZero();
  }
};

TEST(IpoptSolver, ExceptionFromATermPropagates) {
  model::Problem p;
  const auto x = p.AddVariables("x", 1);
  p.AddNonlinearCost(std::make_shared<ThrowingCost>(x));
  IpoptSolver solver;
  model::Solution s;
  EXPECT_THROW(solver.Solve(p, &s), std::runtime_error);
  // The solver stays usable.
  model::Problem q;
  examples::hs071::AddHs071(&q);
  EXPECT_EQ(solver.Solve(q, &s), SolveStatus::kSolved);
}

TEST(IpoptSolver, RejectsEmptyProblemAndNullSolution) {
  model::Problem p;
  IpoptSolver solver;
  model::Solution s;
  EXPECT_EQ(solver.Solve(p, &s), SolveStatus::kInvalidProblem);
  EXPECT_THROW(solver.Solve(p, nullptr), std::invalid_argument);
}

TEST(IpoptSolver, PrintsNothingByDefault) {
  model::Problem p;
  examples::hs071::AddHs071(&p);
  testing::internal::CaptureStdout();
  IpoptSolver solver;
  model::Solution s;
  solver.Solve(p, &s);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_EQ(s.status, SolveStatus::kSolved);
  EXPECT_EQ(out, "");  // neither the banner nor the iteration log
}

TEST(IpoptSolver, StatusMapping) {
  EXPECT_EQ(StatusFromIpopt(0), SolveStatus::kSolved);
  EXPECT_EQ(StatusFromIpopt(1), SolveStatus::kSolvedInaccurate);
  EXPECT_EQ(StatusFromIpopt(2), SolveStatus::kPrimalInfeasible);
  EXPECT_EQ(StatusFromIpopt(4), SolveStatus::kDualInfeasible);
  EXPECT_EQ(StatusFromIpopt(-1), SolveStatus::kIterationLimit);
  EXPECT_EQ(StatusFromIpopt(-4), SolveStatus::kTimeLimit);
  EXPECT_EQ(StatusFromIpopt(-11), SolveStatus::kInvalidProblem);
  EXPECT_EQ(StatusFromIpopt(-2), SolveStatus::kNumericalFailure);
  EXPECT_STREQ(IpoptStatusName(-13), "Invalid_Number_Detected");
}

}  // namespace
}  // namespace steplab::ipopt
