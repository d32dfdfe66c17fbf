// ½ x_localᵀ P x_local + qᵀ x_local + c over the blocks a term names.
//
// P is given as its UPPER triangle (entries with row > col are rejected), in
// the local column space described in linear_constraint.h. Like constraints,
// the pattern is structural and fixed at creation; values may change.
// P must be positive semidefinite for the problem to be a convex QP; the QP
// back-ends check that and reject a non-convex P.
//
// Change tracking as in linear_constraint.h: the setters and mutable
// accessors mark P's values or q, c changed, and Problem::LowerToQp copies
// only marked parts. Write through a kept pointer only until the next
// LowerToQp, or call MarkHessianChanged / MarkLinearChanged after writing.
#ifndef STEPLAB_MODEL_QUADRATIC_COST_H_
#define STEPLAB_MODEL_QUADRATIC_COST_H_

#include <string>
#include <vector>

#include "model/fixed_size_ref.h"
#include "model/qp_data.h"
#include "model/variable_block.h"

namespace steplab::model {

class QuadraticCost {
 public:
  // Created through Problem::AddQuadraticCost.
  QuadraticCost(std::string name, std::vector<BlockId> blocks,
                std::vector<int> block_columns, SparseMatrix P_upper,
                Eigen::VectorXd q, double c);

  const std::string& name() const { return name_; }
  const std::string& owner() const { return owner_; }  // as LinearConstraint::owner
  int local_cols() const { return static_cast<int>(q_.size()); }
  const std::vector<BlockId>& blocks() const { return blocks_; }
  int block_column(int k) const { return block_columns_[k]; }

  const SparseMatrix& P() const { return P_; }  // upper triangle
  const Eigen::VectorXd& q() const { return q_; }
  double c() const { return c_; }

  // Same pattern, new values; throws std::invalid_argument otherwise.
  void UpdateHessian(const SparseMatrix& P_upper);
  double* mutable_hessian_values() {
    hessian_changed_ = true;
    return P_.valuePtr();
  }
  // q: any contiguous vector, no temporary copy (see LinearConstraint::SetBounds).
  void SetLinear(const Eigen::Ref<const Eigen::VectorXd>& q, double c = 0.0);
  // q in place, marked changed; a fixed-size view (fixed_size_ref.h).
  FixedSizeRef mutable_linear() {
    linear_changed_ = true;
    return FixedSizeRef(&q_, "quadratic cost", &name_, "linear term q");
  }
  void set_constant(double c) {
    c_ = c;
    linear_changed_ = true;
  }
  void MarkHessianChanged() { hessian_changed_ = true; }
  void MarkLinearChanged() { linear_changed_ = true; }

 private:
  friend class Problem;  // reads and clears the change marks in LowerToQp
  std::string name_;
  std::string owner_;  // Problem::SealTerms
  std::vector<BlockId> blocks_;
  std::vector<int> block_columns_;
  SparseMatrix P_;
  Eigen::VectorXd q_;
  double c_ = 0.0;
  // Changed since the last LowerToQp: P's values; q or c.
  bool hessian_changed_ = true;
  bool linear_changed_ = true;
};

}  // namespace steplab::model

#endif  // STEPLAB_MODEL_QUADRATIC_COST_H_
