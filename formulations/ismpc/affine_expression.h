// e(x) = constant + Σ_k coefficients[k] · x[columns[k]]: a scalar affine map
// of a model::Problem's decision vector x (global columns, problem.h).
//
// The columns (the sparsity pattern) are fixed when the expression is made
// and cover every variable that can ever enter it; the coefficients and the
// constant are values, rewritten in place by their owner (Quantities, every
// IsmpcProblem::Update) without allocating. A column whose coefficient is
// zero this tick stays in the pattern.
#ifndef STEPLAB_ISMPC_AFFINE_EXPRESSION_H_
#define STEPLAB_ISMPC_AFFINE_EXPRESSION_H_

#include <Eigen/Dense>
#include <vector>

namespace steplab::ismpc {

class AffineExpression {
 public:
  AffineExpression() = default;
  // Sorted, unique columns ≥ 0; coefficients zero, constant zero.
  explicit AffineExpression(std::vector<int> columns);

  const std::vector<int>& columns() const { return columns_; }
  const Eigen::VectorXd& coefficients() const { return coefficients_; }
  double constant() const { return constant_; }
  int size() const { return static_cast<int>(columns_.size()); }

  // The value at x (x must hold every column; throws std::invalid_argument
  // if it is too short). No allocation.
  double Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x) const;

  // For the owner: values in place (same size as columns()).
  Eigen::VectorXd& mutable_coefficients() { return coefficients_; }
  void set_constant(double c) { constant_ = c; }

 private:
  std::vector<int> columns_;
  Eigen::VectorXd coefficients_;
  double constant_ = 0.0;
};

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_AFFINE_EXPRESSION_H_
