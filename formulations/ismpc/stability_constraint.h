// The IS-MPC stability constraint [IS-MPC §IV-C, Eq. (14)] (formulations.md
// §2), one equality per horizontal axis. With x_u^k = x_c^k + ẋ_c^k/η (the
// DCM / capture point) and the tail sum T_k of tail.h,
//
//   Σ_{i=0}^{C−1} e^{−iηδ} ẋ_z^{k+i} = η/(1 − e^{−ηδ}) (x_u^k − x_z^k) − T_k,
//
// i.e. the bounded-CoM condition x_u^k = η∫_{t_k}^∞ e^{−η(τ−t_k)} x_z(τ) dτ
// written for a piecewise-linear ZMP. Since the tail is T_k = g·u + b, the
// row the QP gets is
//
//   Σ_{i<C} c_i ẋ_z^{k+i} = η/(1 − e^{−ηδ}) (x_u^k − x_z^k) − b,   c_i = e^{−iηδ} + g_i.
//
// Equivalent terminal form (used by the tests): along the exact LIP,
//   x_u^{k+C} − x_z^{k+C} = (1 − e^{−ηδ})/η · e^{Cηδ} · T_k.
#ifndef STEPLAB_ISMPC_STABILITY_CONSTRAINT_H_
#define STEPLAB_ISMPC_STABILITY_CONSTRAINT_H_

#include <Eigen/Dense>
#include <memory>

#include "ismpc/tail.h"

namespace steplab::ismpc {

class StabilityConstraint {
 public:
  // Throws std::invalid_argument for a null tail or bad sizes.
  StabilityConstraint(std::unique_ptr<Tail> tail, int control_samples, double eta,
                      double delta_s);

  // Recomputes the tail, the row and the right-hand sides for this tick.
  // x_u = measured DCM, context.zmp = x_z^k. No allocation.
  void Update(const TailContext& context, const Eigen::Vector2d& x_u);

  const Tail& tail() const { return *tail_; }
  int control_samples() const { return C_; }
  double eta() const { return eta_; }
  double delta_s() const { return delta_; }
  // η/(1 − e^{−ηδ}) [1/s]
  double gain() const { return gain_; }

  const Eigen::VectorXd& coefficients() const { return c_; }  // c_i, both axes
  const Eigen::Vector2d& rhs() const { return rhs_; }          // per axis [m/s]
  const TailSum& tail_sum() const { return sum_; }

  // T_k for decision velocities u (one axis) [m/s].
  double TailValue(const Eigen::VectorXd& u, int axis) const;
  // x_u^{k+C} − x_z^{k+C} the tail implies for decision velocities u [m].
  double TerminalOffset(const Eigen::VectorXd& u, int axis) const;

 private:
  std::unique_ptr<Tail> tail_;
  int C_;
  double eta_, delta_, gain_;
  Eigen::VectorXd base_;  // e^{−iηδ}
  Eigen::VectorXd c_;
  Eigen::Vector2d rhs_ = Eigen::Vector2d::Zero();
  TailSum sum_;
};

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_STABILITY_CONSTRAINT_H_
