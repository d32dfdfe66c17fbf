// A model::Problem holding a standalone QP (e.g. a Maros–Meszaros file), so
// that any back-end of the layer (Ipopt included) can solve it:
// one variable block "x", one quadratic cost "objective" and one linear
// constraint "rows". When the last n rows of A are the identity (the
// Maros–Meszaros layout) they become the variable bounds, otherwise every row
// stays in "rows" and the variables are free. Problem::LowerToQp() then gives
// back the same QP (rows in the same order).
#ifndef STEPLAB_QP_QP_PROBLEM_H_
#define STEPLAB_QP_QP_PROBLEM_H_

#include "model/problem.h"
#include "model/qp_data.h"

namespace steplab::qp {

// `problem` must be empty. Throws std::invalid_argument on inconsistent data.
void BuildProblemFromQp(const model::QpData& qp, model::Problem* problem);

// Whether rows m − n … m − 1 of A are exactly the identity.
bool HasTrailingIdentity(const model::QpData& qp);

}  // namespace steplab::qp

#endif  // STEPLAB_QP_QP_PROBLEM_H_
