// HS071 (Hock & Schittkowski 1981, problem 71; the example problem of the
// Ipopt documentation) written as a steplab formulation author would:
//
//   minimise    x0 x3 (x0 + x1 + x2) + x2
//   subject to  x0 x1 x2 x3 ≥ 25,   x0² + x1² + x2² + x3² = 40,   1 ≤ x ≤ 5
//   start       x = (1, 5, 5, 1)
//
// Solution x* = (1, 4.74299963, 3.82114998, 1.37940829), f* = 17.0140173.
// One NonlinearCost and one 2-row NonlinearConstraint over one block "x",
// both with exact Hessians. Shared by examples/hs071 and tests/ipopt.
#ifndef STEPLAB_EXAMPLES_HS071_HS071_H_
#define STEPLAB_EXAMPLES_HS071_HS071_H_

#include <memory>
#include <vector>

#include "model/nonlinear_term.h"
#include "model/problem.h"

namespace steplab::examples::hs071 {

class Objective : public model::NonlinearCost {
 public:
  explicit Objective(model::BlockId x) : NonlinearCost("hs071_objective", {x}) {}
  double Evaluate(const Eigen::VectorXd& x) const override {
    return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
  }
  void FillGradient(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g) const override {
    g[0] = x[3] * (2 * x[0] + x[1] + x[2]);
    g[1] = x[0] * x[3];
    g[2] = x[0] * x[3] + 1;
    g[3] = x[0] * (x[0] + x[1] + x[2]);
  }
  bool HasHessian() const override { return true; }
  std::vector<model::SparsityEntry> HessianPattern() const override {
    return {{0, 0}, {0, 1}, {0, 2}, {0, 3}, {1, 3}, {2, 3}};
  }
  void FillHessian(const Eigen::VectorXd& x, double* v) const override {
    v[0] = 2 * x[3];
    v[1] = x[3];
    v[2] = x[3];
    v[3] = 2 * x[0] + x[1] + x[2];
    v[4] = x[0];
    v[5] = x[0];
  }
};

// Row 0: x0 x1 x2 x3 ∈ [25, ∞); row 1: ‖x‖² = 40.
class Constraints : public model::NonlinearConstraint {
 public:
  explicit Constraints(model::BlockId x) : NonlinearConstraint("hs071_constraints", {x}, 2) {
    lower << 25, 40;
    upper << model::kInfinity, 40;
  }
  void Evaluate(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g) const override {
    g[0] = x.prod();
    g[1] = x.squaredNorm();
  }
  std::vector<model::SparsityEntry> JacobianPattern() const override {
    std::vector<model::SparsityEntry> p;
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 4; ++c) p.push_back({r, c});
    return p;
  }
  void FillJacobian(const Eigen::VectorXd& x, double* v) const override {
    v[0] = x[1] * x[2] * x[3];
    v[1] = x[0] * x[2] * x[3];
    v[2] = x[0] * x[1] * x[3];
    v[3] = x[0] * x[1] * x[2];
    for (int c = 0; c < 4; ++c) v[4 + c] = 2 * x[c];
  }
  bool HasHessian() const override { return true; }
  // Upper triangle, row-major: (0,0) (0,1) (0,2) (0,3) (1,1) (1,2) ... (3,3).
  std::vector<model::SparsityEntry> HessianPattern() const override {
    std::vector<model::SparsityEntry> p;
    for (int r = 0; r < 4; ++r)
      for (int c = r; c < 4; ++c) p.push_back({r, c});
    return p;
  }
  void FillHessian(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda,
                   double* v) const override {
    int k = 0;
    for (int r = 0; r < 4; ++r)
      for (int c = r; c < 4; ++c) {
        if (r == c) {
          v[k++] = 2 * lambda[1];
        } else {
          // ∂²(x0 x1 x2 x3)/∂x_r∂x_c = product of the two other entries.
          double other = 1;
          for (int i = 0; i < 4; ++i)
            if (i != r && i != c) other *= x[i];
          v[k++] = lambda[0] * other;
        }
      }
  }
};

// Adds block "x" (bounds [1, 5], start (1, 5, 5, 1)) and both terms.
inline model::BlockId AddHs071(model::Problem* problem) {
  const model::BlockId x =
      problem->AddVariables("x", 4, Eigen::Vector4d::Constant(1.0), Eigen::Vector4d::Constant(5.0),
                            Eigen::Vector4d(1, 5, 5, 1));
  problem->AddNonlinearCost(std::make_shared<Objective>(x));
  problem->AddNonlinearConstraint(std::make_shared<Constraints>(x));
  return x;
}

}  // namespace steplab::examples::hs071

#endif  // STEPLAB_EXAMPLES_HS071_HS071_H_
