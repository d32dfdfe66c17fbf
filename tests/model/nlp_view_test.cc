// The NLP view (Nlp* methods) against the QP view and against a dense
// evaluation of nonlinear terms: objective, gradient, constraints, Jacobian
// and Lagrangian Hessian with their fixed structures.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "lowering_fixture.h"
#include "model/problem.h"

namespace steplab::model {
namespace {

using testing::LoweringFixture;

// Dense matrix from (row, col, value) triplets, duplicates summed.
Eigen::MatrixXd Dense(int rows, int cols, const std::vector<int>& r, const std::vector<int>& c,
                      const std::vector<double>& v) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(rows, cols);
  for (size_t k = 0; k < v.size(); ++k) M(r[k], c[k]) += v[k];
  return M;
}

TEST(NlpView, QpProblemAgreesWithTheLoweredQp) {
  LoweringFixture f;
  Problem& p = f.p;
  const QpData qp = p.LowerToQp();  // a copy
  const Eigen::MatrixXd P = Eigen::MatrixXd(qp.P).selfadjointView<Eigen::Upper>();
  Eigen::VectorXd x(5);
  x << 0.3, -0.7, 1.1, 2.0, -0.4;
  EXPECT_NEAR(p.NlpObjective(x.data()), QpObjective(qp, x), 1e-12);
  Eigen::VectorXd grad(5);
  p.NlpGradient(x.data(), grad.data());
  EXPECT_LE((grad - (P * x + qp.q)).norm(), 1e-12);
  Eigen::VectorXd g(3);
  p.NlpConstraints(x.data(), g.data());
  const Eigen::MatrixXd A = Eigen::MatrixXd(qp.A).topRows(3);
  EXPECT_LE((g - A * x).norm(), 1e-12);

  const int nnz = p.NlpJacobianNonZeros();
  EXPECT_EQ(nnz, 5);
  std::vector<int> r(nnz), c(nnz);
  std::vector<double> v(nnz);
  p.NlpJacobianStructure(r.data(), c.data());
  p.NlpJacobianValues(x.data(), v.data());
  EXPECT_EQ(Dense(3, 5, r, c, v), A);

  const int hnz = p.NlpHessianNonZeros();
  EXPECT_EQ(hnz, 8);
  std::vector<int> hr(hnz), hc(hnz);
  std::vector<double> hv(hnz);
  p.NlpHessianStructure(hr.data(), hc.data());
  for (int k = 0; k < hnz; ++k) EXPECT_GE(hr[k], hc[k]) << "lower triangle";
  p.NlpHessianValues(x.data(), 2.0, nullptr, hv.data());
  const Eigen::MatrixXd H = Dense(5, 5, hr, hc, hv);
  EXPECT_EQ(Eigen::MatrixXd(H.triangularView<Eigen::Lower>()),
            Eigen::MatrixXd((2.0 * P).triangularView<Eigen::Lower>()));

  std::vector<double> lo(3), up(3), xl(5), xu(5), x0(5);
  p.NlpRowBounds(lo.data(), up.data());
  EXPECT_EQ(lo[0], -1);
  EXPECT_EQ(up[1], 5);
  EXPECT_EQ(lo[2], 2);
  p.NlpVariableBounds(xl.data(), xu.data());
  EXPECT_EQ(xl[0], -1);
  EXPECT_EQ(xu[4], 10);
  p.NlpInitialPoint(x0.data());
  EXPECT_EQ(x0, (std::vector<double>{0.5, -0.5, 0, 1, 2}));
  EXPECT_TRUE(p.NlpHasExactHessian());
}

// g(u, v) = (u0 v0, u1² + v0) over blocks listed as {v, u}: local (v0, u0, u1).
class Product : public NonlinearConstraint {
 public:
  Product(BlockId u, BlockId v) : NonlinearConstraint("product", {v, u}, 2) {
    lower << 1, -kInfinity;
    upper << 1, 3;
  }
  void Evaluate(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g) const override {
    g << x[1] * x[0], x[2] * x[2] + x[0];
  }
  std::vector<SparsityEntry> JacobianPattern() const override {
    return {{0, 0}, {0, 1}, {1, 2}, {1, 0}};
  }
  void FillJacobian(const Eigen::VectorXd& x, double* v) const override {
    v[0] = x[1];
    v[1] = x[0];
    v[2] = 2 * x[2];
    v[3] = 1;
  }
  bool HasHessian() const override { return true; }
  std::vector<SparsityEntry> HessianPattern() const override { return {{0, 1}, {2, 2}}; }
  void FillHessian(const Eigen::VectorXd&, const Eigen::VectorXd& lambda,
                   double* v) const override {
    v[0] = lambda[0];
    v[1] = 2 * lambda[1];
  }
};

// f(u) = u0⁴ over {u}.
class Quartic : public NonlinearCost {
 public:
  explicit Quartic(BlockId u) : NonlinearCost("quartic", {u}) {}
  double Evaluate(const Eigen::VectorXd& x) const override { return std::pow(x[0], 4); }
  void FillGradient(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g) const override {
    g << 4 * std::pow(x[0], 3), 0;
  }
  bool HasHessian() const override { return true; }
  std::vector<SparsityEntry> HessianPattern() const override { return {{0, 0}}; }
  void FillHessian(const Eigen::VectorXd& x, double* v) const override {
    v[0] = 12 * x[0] * x[0];
  }
};

TEST(NlpView, NonlinearTermsAreScatteredToTheirBlocks) {
  Problem p;
  const auto w = p.AddVariables("w", 1);  // untouched by the nonlinear terms
  const auto u = p.AddVariables("u", 2);
  const auto v = p.AddVariables("v", 1);
  p.AddLinearConstraint("link", {w, v}, testing::Sparse(Eigen::RowVector2d(1, -1)),
                        Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
  p.AddNonlinearConstraint(std::make_shared<Product>(u, v));
  p.AddNonlinearCost(std::make_shared<Quartic>(u));
  // ½ (u0 + v0)²: Hessian entries from a quadratic and a nonlinear term meet.
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();  // local (u0, u1, v0), upper
  P(0, 0) = P(0, 2) = P(2, 2) = 1;
  p.AddQuadraticCost("sum", {u, v}, testing::Sparse(P), Eigen::Vector3d::Zero());
  EXPECT_EQ(p.type(), ProblemType::kNLP);
  EXPECT_EQ(p.nlp_num_rows(), 3);
  EXPECT_EQ(p.num_nonlinear_rows(), 2);
  EXPECT_TRUE(p.NlpHasExactHessian());

  // Global x = (w, u0, u1, v0).
  const Eigen::Vector4d x(0.5, 2.0, -1.0, 3.0);
  EXPECT_NEAR(p.NlpObjective(x.data()), 16.0 + 12.5, 1e-12);
  Eigen::Vector4d grad;
  p.NlpGradient(x.data(), grad.data());
  EXPECT_LE((grad - Eigen::Vector4d(0, 32 + 5, 0, 5)).norm(), 1e-12);
  Eigen::Vector3d g;
  p.NlpConstraints(x.data(), g.data());
  EXPECT_LE((g - Eigen::Vector3d(0.5 - 3, 2 * 3, 1 + 3)).norm(), 1e-12);

  const int nnz = p.NlpJacobianNonZeros();
  std::vector<int> r(nnz), c(nnz);
  std::vector<double> jv(nnz);
  p.NlpJacobianStructure(r.data(), c.data());
  p.NlpJacobianValues(x.data(), jv.data());
  Eigen::MatrixXd J(3, 4);
  J << 1, 0, 0, -1,  //
      0, 3, 0, 2,    // ∂(u0 v0) = (v0, 0, u0)
      0, 0, -2, 1;   // ∂(u1² + v0)
  EXPECT_EQ(Dense(3, 4, r, c, jv), J);

  const int hnz = p.NlpHessianNonZeros();
  std::vector<int> hr(hnz), hc(hnz);
  std::vector<double> hv(hnz);
  p.NlpHessianStructure(hr.data(), hc.data());
  const double lambda[3] = {7, 0.5, 2};  // linear row, product, square
  p.NlpHessianValues(x.data(), 0.5, lambda, hv.data());
  Eigen::Matrix4d H = Eigen::Matrix4d::Zero();  // lower triangle
  H(1, 1) = 0.5 * 12 * 4 + 0.5;  // σ f''(u0) + σ P(u0, u0)
  H(3, 1) = 0.5 + 0.5;           // λ_product ∂²(u0 v0)/∂u0∂v0 + σ P(u0, v0), at (v0, u0)
  H(3, 3) = 0.5;                 // σ P(v0, v0)
  H(2, 2) = 2 * 2;               // λ_square · 2
  EXPECT_EQ(Dense(4, 4, hr, hc, hv), H);
  EXPECT_EQ(hnz, 4);  // the shared (v0, u0) slot is merged
}

TEST(NlpView, BadNonlinearPatternsAreRejected) {
  class BadHessian : public Product {
   public:
    using Product::Product;
    std::vector<SparsityEntry> HessianPattern() const override { return {{1, 0}}; }
  };
  Problem p;
  const auto u = p.AddVariables("u", 2), v = p.AddVariables("v", 1);
  EXPECT_THROW(p.AddNonlinearConstraint(std::make_shared<BadHessian>(u, v)),
               std::invalid_argument);  // below the diagonal
  EXPECT_THROW(p.AddNonlinearConstraint(nullptr), std::invalid_argument);
  auto ok = std::make_shared<Product>(u, v);
  p.AddNonlinearConstraint(ok);
  // Bounds are public; resizing them is caught when they are read.
  ok->lower.resize(1);
  std::vector<double> lo(2), up(2);
  EXPECT_THROW(p.NlpRowBounds(lo.data(), up.data()), std::invalid_argument);
}

}  // namespace
}  // namespace steplab::model
