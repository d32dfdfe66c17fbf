// Finite-difference checks of a nonlinear term's derivatives (central
// differences), as Crocoddyl tests every term. Every nonlinear term's test
// calls these.
#ifndef STEPLAB_MODEL_DERIVATIVE_CHECKER_H_
#define STEPLAB_MODEL_DERIVATIVE_CHECKER_H_

#include <string>

#include "model/nonlinear_term.h"

namespace steplab::model {

struct DerivativeCheck {
  bool ok = true;
  double max_abs_error = 0;  // largest |analytic − numeric|
  int row = -1, col = -1;    // where it occurs (col: local column)
  // A nonzero of the numeric derivative outside the declared pattern.
  bool pattern_missing_entry = false;
  std::string message;  // empty when ok
};

// Tolerance: |analytic − numeric| ≤ tolerance · max(1, |numeric|).
DerivativeCheck CheckJacobian(const NonlinearConstraint& term,
                              const Eigen::VectorXd& x_local,
                              double tolerance = 1e-6, double step = 1e-6);
DerivativeCheck CheckGradient(const NonlinearCost& term,
                              const Eigen::VectorXd& x_local,
                              double tolerance = 1e-6, double step = 1e-6);
// Hessian of Σ λ_i g_i (constraint) or of f (cost), if the term has one.
DerivativeCheck CheckHessian(const NonlinearConstraint& term,
                             const Eigen::VectorXd& x_local,
                             const Eigen::VectorXd& lambda,
                             double tolerance = 1e-5, double step = 1e-5);
DerivativeCheck CheckHessian(const NonlinearCost& term,
                             const Eigen::VectorXd& x_local,
                             double tolerance = 1e-5, double step = 1e-5);

}  // namespace steplab::model

#endif  // STEPLAB_MODEL_DERIVATIVE_CHECKER_H_
