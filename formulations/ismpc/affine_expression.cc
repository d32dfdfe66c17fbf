#include "ismpc/affine_expression.h"

#include <stdexcept>
#include <string>

namespace steplab::ismpc {

AffineExpression::AffineExpression(std::vector<int> columns)
    : columns_(std::move(columns)),
      coefficients_(Eigen::VectorXd::Zero(static_cast<int>(columns_.size()))) {
  for (size_t k = 0; k < columns_.size(); ++k) {
    if (columns_[k] < 0 || (k > 0 && columns_[k] <= columns_[k - 1])) {
      throw std::invalid_argument("AffineExpression: columns must be sorted, unique and >= 0");
    }
  }
}

double AffineExpression::Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  if (!columns_.empty() && columns_.back() >= x.size()) {
    throw std::invalid_argument("AffineExpression::Evaluate: x has " + std::to_string(x.size()) +
                                " entries, the expression reads column " +
                                std::to_string(columns_.back()));
  }
  double v = constant_;
  for (size_t k = 0; k < columns_.size(); ++k) v += coefficients_[k] * x[columns_[k]];
  return v;
}

}  // namespace steplab::ismpc
