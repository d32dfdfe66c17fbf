#include "ismpc/step_reach.h"

#include <cmath>
#include <limits>

namespace steplab::ismpc {
namespace {

// Rᵀ(θ) p.
Eigen::Vector2d InFrame(double yaw_rad, const Eigen::Vector2d& p) {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  return {c * p.x() + s * p.y(), -s * p.x() + c * p.y()};
}

bool Measured(const sim::SwingFootState& swing, int j) {
  return swing.active && swing.target_step == j;
}

double SingleSupportDuration(const walk::FootstepPlan& plan, int j) {
  return (1.0 - 2.0 * plan.double_support_fraction) *
         (plan.steps[j].t_impact_s - plan.steps[j - 1].t_impact_s);
}

}  // namespace

double TouchDownTime(const walk::FootstepPlan& plan, int j) {
  const double t_j = plan.steps[j].t_impact_s, t_prev = plan.steps[j - 1].t_impact_s;
  return t_j - plan.double_support_fraction * (t_j - t_prev);
}

StepReach FirstStepReach(const HorizonLayout& layout, const walk::FootstepPlan& plan,
                         const sim::SwingFootState& swing, double t_k_s,
                         const walk::SwingLimits& limits) {
  StepReach r;
  const int j = layout.first_adaptable();
  if (layout.num_adaptable() < 1 || j < 2 || j >= plan.size()) return r;
  const double yaw = plan.steps[j - 1].yaw_rad;
  r.active = true;
  r.step = j;
  r.measured = Measured(swing, j);
  Eigen::Vector2d from, v0 = Eigen::Vector2d::Zero();
  if (r.measured) {
    from = InFrame(yaw, swing.position);
    v0 = InFrame(yaw, swing.velocity);
    r.tau_s = TouchDownTime(plan, j) - t_k_s;
  } else {
    from = InFrame(yaw, plan.steps[j - 2].position);
    r.tau_s = SingleSupportDuration(plan, j);
  }
  const walk::ReachBox box = walk::ReachAtRest(v0, r.tau_s, limits);
  r.lo_m = from + box.lo_m;
  r.hi_m = from + box.hi_m;
  return r;
}

double EarliestReachableImpact(const walk::FootstepPlan& plan, int j,
                               const sim::SwingFootState& swing, double t_k_s,
                               const walk::SwingLimits& limits) {
  if (j < 2 || j >= plan.size()) return -std::numeric_limits<double>::infinity();
  const double yaw = plan.steps[j - 1].yaw_rad;
  const double t_prev = plan.steps[j - 1].t_impact_s, f = plan.double_support_fraction;
  const Eigen::Vector2d target = plan.steps[j].position;
  if (Measured(swing, j)) {  // t_j − f (t_j − t_{j−1}) ≥ t_k + τ_reach
    const double tau = walk::TimeToRest(InFrame(yaw, target - swing.position),
                                        InFrame(yaw, swing.velocity), limits);
    return (t_k_s + tau - f * t_prev) / (1.0 - f);
  }
  // (1 − 2f)(t_j − t_{j−1}) ≥ τ_reach from rest at lift-off.
  const double tau = walk::TimeToRest(InFrame(yaw, target - plan.steps[j - 2].position),
                                      Eigen::Vector2d::Zero(), limits);
  return t_prev + tau / (1.0 - 2.0 * f);
}

}  // namespace steplab::ismpc
