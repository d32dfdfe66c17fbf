// l ≤ A x_local ≤ u over the blocks a term names (equality rows: l = u).
//
// x_local is the concatenation, in the order given, of the blocks the term
// touches; `block_column(k)` is where block k starts in it. The sparsity
// pattern of A is structural: every stored entry counts, explicit zeros
// included. It is fixed when the term is created; later value updates must
// keep it (UpdateCoefficients checks, and throws std::invalid_argument if
// not). Writing into mutable_values() changes values in place, in CSC order.
#ifndef STEPLAB_MODEL_LINEAR_CONSTRAINT_H_
#define STEPLAB_MODEL_LINEAR_CONSTRAINT_H_

#include <string>
#include <vector>

#include "model/qp_data.h"
#include "model/variable_block.h"

namespace steplab::model {

class LinearConstraint {
 public:
  // Created through Problem::AddLinearConstraint.
  LinearConstraint(std::string name, std::vector<BlockId> blocks,
                   std::vector<int> block_columns, SparseMatrix A,
                   Eigen::VectorXd lower, Eigen::VectorXd upper);

  const std::string& name() const { return name_; }
  int rows() const { return static_cast<int>(A_.rows()); }
  int local_cols() const { return static_cast<int>(A_.cols()); }
  const std::vector<BlockId>& blocks() const { return blocks_; }
  // Column of block k (k-th entry of blocks()) inside x_local.
  int block_column(int k) const { return block_columns_[k]; }

  const SparseMatrix& A() const { return A_; }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }

  // Same pattern, new values. Throws std::invalid_argument on a different
  // pattern or a non-finite value. Does not allocate.
  void UpdateCoefficients(const SparseMatrix& A);
  // Direct access to the nonzero values in CSC order (A().nonZeros() of them).
  double* mutable_values() { return A_.valuePtr(); }
  // New bounds (sizes must match rows(); l ≤ u; ±inf allowed; NaN rejected).
  // Takes any contiguous vector (VectorXd, Vector2d, a segment, a Map)
  // without a temporary copy, so that a tick's update does not allocate.
  void SetBounds(const Eigen::Ref<const Eigen::VectorXd>& lower, const Eigen::Ref<const Eigen::VectorXd>& upper);
  Eigen::VectorXd& mutable_lower() { return lower_; }
  Eigen::VectorXd& mutable_upper() { return upper_; }

 private:
  std::string name_;
  std::vector<BlockId> blocks_;
  std::vector<int> block_columns_;
  SparseMatrix A_;
  Eigen::VectorXd lower_, upper_;
};

}  // namespace steplab::model

#endif  // STEPLAB_MODEL_LINEAR_CONSTRAINT_H_
