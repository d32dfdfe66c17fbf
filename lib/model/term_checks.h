// Internal checks shared by the terms of the modelling layer.
#ifndef STEPLAB_MODEL_TERM_CHECKS_H_
#define STEPLAB_MODEL_TERM_CHECKS_H_

#include <string>

#include "model/qp_data.h"

namespace steplab::model::internal {

// Throws std::invalid_argument naming `what` unless `b` has a's pattern.
void CheckSamePattern(const SparseMatrix& a, const SparseMatrix& b, const std::string& what,
                      const char* matrix);
void CheckFiniteValues(const SparseMatrix& a, const std::string& what, const char* matrix);
void CheckFiniteVector(const Eigen::VectorXd& v, const std::string& what, const char* name);
// Sizes equal `rows`, no NaN, lower ≤ upper (±inf allowed).
void CheckBounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, int rows,
                 const std::string& what);

}  // namespace steplab::model::internal

#endif  // STEPLAB_MODEL_TERM_CHECKS_H_
