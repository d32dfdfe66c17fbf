// Internal checks shared by the terms of the modelling layer.
#ifndef STEPLAB_MODEL_TERM_CHECKS_H_
#define STEPLAB_MODEL_TERM_CHECKS_H_

#include <string>

#include "model/qp_data.h"

namespace steplab::model::internal {

// What a message is about, e.g. {"linear constraint", "stability"}. The text
// is composed only when a check fails, so that passing checks never allocate
// (value updates run every control tick).
struct What {
  const char* kind;
  const std::string& name;
  std::string str() const { return std::string(kind) + " '" + name + "'"; }
};

// Throws std::invalid_argument naming `what` unless `b` has a's pattern.
void CheckSamePattern(const SparseMatrix& a, const SparseMatrix& b, const What& what,
                      const char* matrix);
void CheckFiniteValues(const SparseMatrix& a, const What& what, const char* matrix);
void CheckFiniteVector(const Eigen::Ref<const Eigen::VectorXd>& v, const What& what, const char* name);
// Sizes equal `rows`, no NaN, lower ≤ upper (±inf allowed).
void CheckBounds(const Eigen::Ref<const Eigen::VectorXd>& lower, const Eigen::Ref<const Eigen::VectorXd>& upper, int rows,
                 const What& what);

}  // namespace steplab::model::internal

#endif  // STEPLAB_MODEL_TERM_CHECKS_H_
