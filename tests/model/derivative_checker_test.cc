// The finite-difference derivative checker: passes correct terms (HS071),
// catches a wrong Jacobian value, a Jacobian pattern missing an entry, a
// wrong gradient and a wrong Hessian.
#include "model/derivative_checker.h"

#include <gtest/gtest.h>

#include "hs071.h"

namespace steplab::model {
namespace {

const Eigen::Vector4d kPoint(1.3, 4.1, 3.7, 1.9);

TEST(DerivativeChecker, AcceptsCorrectHs071Terms) {
  examples::hs071::Constraints g(0);
  examples::hs071::Objective f(0);
  const DerivativeCheck j = CheckJacobian(g, kPoint);
  EXPECT_TRUE(j.ok) << j.message;
  EXPECT_LT(j.max_abs_error, 1e-6);
  EXPECT_TRUE(CheckGradient(f, kPoint).ok);
  EXPECT_TRUE(CheckHessian(f, kPoint).ok) << CheckHessian(f, kPoint).message;
  const DerivativeCheck h = CheckHessian(g, kPoint, Eigen::Vector2d(0.7, -1.3));
  EXPECT_TRUE(h.ok) << h.message;
  EXPECT_FALSE(h.pattern_missing_entry);
}

// ∂g1/∂x2 written as 2 x3 instead of 2 x2.
class WrongJacobian : public examples::hs071::Constraints {
 public:
  using Constraints::Constraints;
  void FillJacobian(const Eigen::VectorXd& x, double* v) const override {
    Constraints::FillJacobian(x, v);
    v[4 + 2] = 2 * x[3];
  }
};

TEST(DerivativeChecker, CatchesAWrongJacobianValue) {
  WrongJacobian g(0);
  const DerivativeCheck r = CheckJacobian(g, kPoint);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.pattern_missing_entry);
  EXPECT_EQ(r.row, 1);
  EXPECT_EQ(r.col, 2);
  EXPECT_NEAR(r.max_abs_error, 2 * std::abs(kPoint[3] - kPoint[2]), 1e-5);
  EXPECT_NE(r.message.find("(1,2)"), std::string::npos) << r.message;
}

// The pattern forgets (0, 3) = ∂(x0 x1 x2 x3)/∂x3.
class MissingEntry : public examples::hs071::Constraints {
 public:
  using Constraints::Constraints;
  std::vector<SparsityEntry> JacobianPattern() const override {
    auto p = Constraints::JacobianPattern();
    p.erase(p.begin() + 3);
    return p;
  }
  void FillJacobian(const Eigen::VectorXd& x, double* v) const override {
    double full[8];
    Constraints::FillJacobian(x, full);
    for (int k = 0, o = 0; k < 8; ++k)
      if (k != 3) v[o++] = full[k];
  }
};

TEST(DerivativeChecker, CatchesAPatternMissingAnEntry) {
  MissingEntry g(0);
  const DerivativeCheck r = CheckJacobian(g, kPoint);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.pattern_missing_entry);
  EXPECT_EQ(r.row, 0);
  EXPECT_EQ(r.col, 3);
  EXPECT_NE(r.message.find("missing from the declared pattern"), std::string::npos) << r.message;
}

class WrongGradient : public examples::hs071::Objective {
 public:
  using Objective::Objective;
  void FillGradient(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g) const override {
    Objective::FillGradient(x, g);
    g[2] -= 1;  // forgets the "+ x2" term
  }
};

TEST(DerivativeChecker, CatchesAWrongGradient) {
  WrongGradient f(0);
  const DerivativeCheck r = CheckGradient(f, kPoint);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.col, 2);
  EXPECT_NEAR(r.max_abs_error, 1.0, 1e-6);
}

class WrongHessian : public examples::hs071::Constraints {
 public:
  using Constraints::Constraints;
  void FillHessian(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda,
                   double* v) const override {
    Constraints::FillHessian(x, lambda, v);
    v[0] = 0;  // drops 2 λ1 on (0, 0)
  }
};

TEST(DerivativeChecker, CatchesAWrongHessian) {
  WrongHessian g(0);
  const DerivativeCheck r = CheckHessian(g, kPoint, Eigen::Vector2d(0.7, -1.3));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.row, 0);
  EXPECT_EQ(r.col, 0);
  EXPECT_NEAR(r.max_abs_error, 2 * 1.3, 1e-4);
}

class OutOfRangePattern : public examples::hs071::Constraints {
 public:
  using Constraints::Constraints;
  std::vector<SparsityEntry> JacobianPattern() const override { return {{2, 0}}; }
  void FillJacobian(const Eigen::VectorXd&, double* v) const override { v[0] = 0; }
};

TEST(DerivativeChecker, ReportsAPatternOutsideTheTerm) {
  OutOfRangePattern g(0);
  const DerivativeCheck r = CheckJacobian(g, kPoint);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("outside"), std::string::npos) << r.message;
  examples::hs071::Constraints ok(0);
  EXPECT_FALSE(CheckHessian(ok, kPoint, Eigen::Vector3d::Zero()).ok);  // λ of the wrong size
}

TEST(DerivativeChecker, ATermWithoutHessianCannotBeChecked) {
  class NoHessian : public examples::hs071::Objective {
   public:
    using Objective::Objective;
    bool HasHessian() const override { return false; }
  };
  NoHessian f(0);
  const DerivativeCheck r = CheckHessian(f, kPoint);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("declares no Hessian"), std::string::npos);
}

}  // namespace
}  // namespace steplab::model
