// Nonlinear constraints and costs written by a formulation author.
//
// A term names the blocks it touches; it sees x_local, the concatenation of
// those blocks' values. It declares its Jacobian (and, optionally, Hessian)
// sparsity ONCE, structurally, as (row, local column) pairs; the Fill*
// methods then write values in exactly that order. Nothing is ever inferred
// from numeric values at a point. Use CheckDerivatives (derivative_checker.h)
// in every term's test.
#ifndef STEPLAB_MODEL_NONLINEAR_TERM_H_
#define STEPLAB_MODEL_NONLINEAR_TERM_H_

#include <Eigen/Dense>
#include <string>
#include <utility>
#include <vector>

#include "model/variable_block.h"

namespace steplab::model {

// (row, column) of one structural nonzero.
using SparsityEntry = std::pair<int, int>;

// lower ≤ g(x_local) ≤ upper.
class NonlinearConstraint {
 public:
  NonlinearConstraint(std::string name, std::vector<BlockId> blocks, int rows);
  virtual ~NonlinearConstraint() = default;

  const std::string& name() const { return name_; }
  const std::vector<BlockId>& blocks() const { return blocks_; }
  int rows() const { return rows_; }
  Eigen::VectorXd lower, upper;  // sized rows(); ±kInfinity for none

  virtual void Evaluate(const Eigen::VectorXd& x_local,
                        Eigen::Ref<Eigen::VectorXd> g) const = 0;
  // Structural nonzeros of ∂g/∂x_local (row < rows(), col < local size).
  virtual std::vector<SparsityEntry> JacobianPattern() const = 0;
  // Values in JacobianPattern() order.
  virtual void FillJacobian(const Eigen::VectorXd& x_local,
                            double* values) const = 0;

  // Optional exact Hessian of Σ_i λ_i g_i: upper-triangle pattern (row ≤ col).
  virtual bool HasHessian() const { return false; }
  virtual std::vector<SparsityEntry> HessianPattern() const { return {}; }
  virtual void FillHessian(const Eigen::VectorXd& /*x_local*/,
                           const Eigen::VectorXd& /*lambda*/,
                           double* /*values*/) const {}

 private:
  std::string name_;
  std::vector<BlockId> blocks_;
  int rows_;
};

// f(x_local), added to the objective.
class NonlinearCost {
 public:
  NonlinearCost(std::string name, std::vector<BlockId> blocks);
  virtual ~NonlinearCost() = default;

  const std::string& name() const { return name_; }
  const std::vector<BlockId>& blocks() const { return blocks_; }

  virtual double Evaluate(const Eigen::VectorXd& x_local) const = 0;
  // Dense gradient over x_local.
  virtual void FillGradient(const Eigen::VectorXd& x_local,
                            Eigen::Ref<Eigen::VectorXd> gradient) const = 0;

  // Optional exact Hessian: upper-triangle pattern (row ≤ col) and values.
  virtual bool HasHessian() const { return false; }
  virtual std::vector<SparsityEntry> HessianPattern() const { return {}; }
  virtual void FillHessian(const Eigen::VectorXd& /*x_local*/,
                           double* /*values*/) const {}

 private:
  std::string name_;
  std::vector<BlockId> blocks_;
};

}  // namespace steplab::model

#endif  // STEPLAB_MODEL_NONLINEAR_TERM_H_
