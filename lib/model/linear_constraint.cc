#include "model/linear_constraint.h"

#include <cmath>
#include <stdexcept>

#include "model/term_checks.h"

namespace steplab::model {

LinearConstraint::LinearConstraint(std::string name, std::vector<BlockId> blocks,
                                   std::vector<int> block_columns, SparseMatrix A,
                                   Eigen::VectorXd lower, Eigen::VectorXd upper)
    : name_(std::move(name)),
      blocks_(std::move(blocks)),
      block_columns_(std::move(block_columns)),
      A_(std::move(A)) {
  A_.makeCompressed();
  internal::CheckFiniteValues(A_, {"linear constraint", name_}, "A");
  SetBounds(lower, upper);
}

void LinearConstraint::UpdateCoefficients(const SparseMatrix& A) {
  internal::CheckSamePattern(A_, A, {"linear constraint", name_}, "A");
  internal::CheckFiniteValues(A, {"linear constraint", name_}, "A");
  std::copy(A.valuePtr(), A.valuePtr() + A.nonZeros(), A_.valuePtr());
}

void LinearConstraint::SetBounds(const Eigen::Ref<const Eigen::VectorXd>& lower,
                                 const Eigen::Ref<const Eigen::VectorXd>& upper) {
  internal::CheckBounds(lower, upper, rows(), {"linear constraint", name_});
  lower_ = lower;  // same size: Eigen reuses the storage, no allocation
  upper_ = upper;
}

}  // namespace steplab::model
