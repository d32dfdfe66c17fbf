// l ≤ A x_local ≤ u over the blocks a term names (equality rows: l = u).
//
// x_local is the concatenation, in the order given, of the blocks the term
// touches; `block_column(k)` is where block k starts in it. The sparsity
// pattern of A is structural: every stored entry counts, explicit zeros
// included. It is fixed when the term is created; later value updates must
// keep it (UpdateCoefficients checks, and throws std::invalid_argument if
// not). Writing into mutable_values() changes values in place, in CSC order.
//
// Change tracking: every value setter and mutable accessor marks what it can
// change (coefficients, or bounds), and Problem::LowerToQp copies only the
// marked parts of a term into the lowered QP. So write through a pointer or
// reference from a mutable accessor only until the next LowerToQp (or
// solve): one kept across solves writes unnoticed; call MarkValuesChanged /
// MarkBoundsChanged after writing through it, or ask the accessor again.
#ifndef STEPLAB_MODEL_LINEAR_CONSTRAINT_H_
#define STEPLAB_MODEL_LINEAR_CONSTRAINT_H_

#include <cstdint>
#include <string>
#include <vector>

#include "model/fixed_size_ref.h"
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
  // Who owns the term's values: empty for a user's term, else the owner
  // given to Problem::SealTerms (a formulation).
  const std::string& owner() const { return owner_; }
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
  // Marks all of them changed (see change tracking above).
  double* mutable_values() {
    MarkValuesChanged();
    return A_.valuePtr();
  }
  // The same array, marking only entries [first, last) changed: for an update
  // that rewrites a few entries of a large term (call once per written range;
  // writing outside the marked ranges is a bug the lowered QP would not see).
  // Throws std::invalid_argument unless 0 ≤ first ≤ last ≤ A().nonZeros().
  double* mutable_values(int first, int last) {
    MarkValuesChanged(first, last);
    return A_.valuePtr();
  }
  void MarkValuesChanged() { values_changed_all_ = true; }
  void MarkValuesChanged(int first, int last);
  // New bounds (sizes must match rows(); l ≤ u; ±inf allowed; NaN rejected).
  // Takes any contiguous vector (VectorXd, Vector2d, a segment, a Map)
  // without a temporary copy, so that a tick's update does not allocate.
  void SetBounds(const Eigen::Ref<const Eigen::VectorXd>& lower, const Eigen::Ref<const Eigen::VectorXd>& upper);
  // The bounds in place, marked changed (see change tracking above). A
  // fixed-size view (fixed_size_ref.h): assigning a vector of another size
  // than rows() throws std::invalid_argument; l ≤ u and NaN are not checked
  // here (the back-ends reject NaN when they solve).
  FixedSizeRef mutable_lower() {
    bounds_changed_ = true;
    return FixedSizeRef(&lower_, "linear constraint", &name_, "lower bounds");
  }
  FixedSizeRef mutable_upper() {
    bounds_changed_ = true;
    return FixedSizeRef(&upper_, "linear constraint", &name_, "upper bounds");
  }
  void MarkBoundsChanged() { bounds_changed_ = true; }

  // Entries per bit of the changed-range mask (MarkValuesChanged(first, last)).
  static constexpr int kChunk = 16;

 private:
  friend class Problem;  // reads and clears the change marks in LowerToQp
  std::string name_;
  std::string owner_;  // Problem::SealTerms
  std::vector<BlockId> blocks_;
  std::vector<int> block_columns_;
  SparseMatrix A_;
  Eigen::VectorXd lower_, upper_;
  // Changed since the last LowerToQp: all values, chunks of kChunk values
  // (bit c of word c / 64: entries [c·kChunk, (c+1)·kChunk)), the bounds.
  bool values_changed_all_ = true;
  bool values_changed_some_ = false;
  std::vector<std::uint64_t> changed_chunks_;
  bool bounds_changed_ = true;
};

}  // namespace steplab::model

#endif  // STEPLAB_MODEL_LINEAR_CONSTRAINT_H_
