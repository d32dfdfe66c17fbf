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
  const int chunks = (static_cast<int>(A_.nonZeros()) + kChunk - 1) / kChunk;
  changed_chunks_.assign((chunks + 63) / 64, 0);
  SetBounds(lower, upper);
}

void LinearConstraint::UpdateCoefficients(const SparseMatrix& A) {
  internal::CheckSamePattern(A_, A, {"linear constraint", name_}, "A");
  internal::CheckFiniteValues(A, {"linear constraint", name_}, "A");
  std::copy(A.valuePtr(), A.valuePtr() + A.nonZeros(), A_.valuePtr());
  MarkValuesChanged();
}

void LinearConstraint::MarkValuesChanged(int first, int last) {
  if (first < 0 || first > last || last > A_.nonZeros())
    throw std::invalid_argument(internal::What{"linear constraint", name_}.str() +
                                ": changed values [" + std::to_string(first) + ", " +
                                std::to_string(last) + ") outside [0, " +
                                std::to_string(A_.nonZeros()) + ")");
  if (first == last || values_changed_all_) return;
  for (int c = first / kChunk; c <= (last - 1) / kChunk; ++c)
    changed_chunks_[c / 64] |= std::uint64_t{1} << (c % 64);
  values_changed_some_ = true;
}

void LinearConstraint::SetBounds(const Eigen::Ref<const Eigen::VectorXd>& lower,
                                 const Eigen::Ref<const Eigen::VectorXd>& upper) {
  internal::CheckBounds(lower, upper, rows(), {"linear constraint", name_});
  lower_ = lower;  // same size: Eigen reuses the storage, no allocation
  upper_ = upper;
  bounds_changed_ = true;
}

}  // namespace steplab::model
