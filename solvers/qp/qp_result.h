// What steplab's QP solvers return for a model::QpData: status, primal x
// (n), duals y (m, one per row of A, the layer's sign convention: y > 0 when
// the upper side is active, y < 0 when the lower side is, so that
// Px + q + Aᵀy = 0 at a solution), objective (with r), iterations and the
// qpbenchmark residuals of the returned point. Reused across solves.
#ifndef STEPLAB_QP_QP_RESULT_H_
#define STEPLAB_QP_QP_RESULT_H_

#include <Eigen/Dense>
#include <string>

#include "model/qp_data.h"
#include "model/solution.h"

namespace steplab::qp {

struct QpResult {
  model::SolveStatus status = model::SolveStatus::kNotSolved;
  // Why the solve ended, one line (static storage; never allocates).
  const char* detail = "";
  // What is wrong when the problem is rejected (kInvalidProblem), or why an
  // uncertified infeasibility became kNumericalFailure (dense solver); else empty.
  std::string message;
  Eigen::VectorXd x, y;
  double objective = 0;
  int iterations = 0;
  model::QpResiduals residuals;  // absolute, infinity norm, original data
  double solve_s = 0;            // wall time of Solve
};

}  // namespace steplab::qp

#endif  // STEPLAB_QP_QP_RESULT_H_
