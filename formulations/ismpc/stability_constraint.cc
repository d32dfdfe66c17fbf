#include "ismpc/stability_constraint.h"

#include <cmath>
#include <stdexcept>

namespace steplab::ismpc {

StabilityConstraint::StabilityConstraint(std::unique_ptr<Tail> tail, int control_samples,
                                         double eta, double delta_s)
    : tail_(std::move(tail)), C_(control_samples), eta_(eta), delta_(delta_s) {
  if (!tail_) throw std::invalid_argument("StabilityConstraint: null tail");
  if (C_ < 1 || !(eta > 0) || !(delta_s > 0)) {
    throw std::invalid_argument("StabilityConstraint: need C >= 1, eta > 0, delta > 0");
  }
  const double a = std::exp(-eta_ * delta_);
  gain_ = eta_ / (1.0 - a);
  base_.resize(C_);
  double e = 1.0;
  for (int i = 0; i < C_; ++i, e *= a) base_[i] = e;
  c_ = base_;
  sum_.g = Eigen::VectorXd::Zero(C_);
}

void StabilityConstraint::Update(const TailContext& context, const Eigen::Vector2d& x_u) {
  if (context.layout->control_samples() != C_) {
    throw std::invalid_argument("StabilityConstraint: layout has a different C");
  }
  tail_->Evaluate(context, &sum_);
  c_ = base_ + sum_.g;
  rhs_ = gain_ * (x_u - context.zmp) - sum_.b;
}

double StabilityConstraint::TailValue(const Eigen::VectorXd& u, int axis) const {
  return sum_.g.dot(u) + sum_.b[axis];
}

double StabilityConstraint::TerminalOffset(const Eigen::VectorXd& u, int axis) const {
  const double a = std::exp(-eta_ * delta_);
  return (1.0 - a) / eta_ * std::exp(eta_ * delta_ * C_) * TailValue(u, axis);
}

}  // namespace steplab::ismpc
