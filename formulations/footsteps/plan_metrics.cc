#include "footsteps/plan_metrics.h"

#include <cmath>
#include <stdexcept>

namespace steplab::footsteps {

double WrapAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0) a += 2.0 * M_PI;
  return a - M_PI;
}

double StepCost(const walk::Footstep& previous, const walk::Footstep& step,
                const PlannerSettings& s) {
  const double dt = step.t_impact_s - previous.t_impact_s;
  return s.k_t / (dt * dt) + s.k_x * (step.position - previous.position).squaredNorm();
}

namespace {
void CheckFirst(const walk::FootstepPlan& plan, int first) {
  if (first < 1 || first > plan.size()) {
    throw std::invalid_argument("plan metrics: first step index " + std::to_string(first) +
                                " outside [1, " + std::to_string(plan.size()) + "]");
  }
}
}  // namespace

double PlanCost(const walk::FootstepPlan& plan, const PlannerSettings& s, int first) {
  CheckFirst(plan, first);
  double cost = 0;
  for (int j = first; j < plan.size(); ++j) cost += StepCost(plan.steps[j - 1], plan.steps[j], s);
  return cost;
}

ConstraintViolation PlanViolation(const walk::FootstepPlan& plan, const PlannerSettings& s,
                                  int first) {
  CheckFirst(plan, first);
  ConstraintViolation v;
  for (int j = first; j < plan.size(); ++j) {
    const walk::Footstep& a = plan.steps[j - 1];
    const walk::Footstep& b = plan.steps[j];
    const double dt = b.t_impact_s - a.t_impact_s;
    v.duration_s = std::max({v.duration_s, s.t_min_s - dt, dt - s.t_max_s});
    v.distance_m = std::max(v.distance_m, (b.position - a.position).norm() - s.d_max_m);
    v.angle_rad =
        std::max(v.angle_rad, std::abs(WrapAngle(b.yaw_rad - a.yaw_rad)) - s.theta_max_rad);
  }
  return v;
}

}  // namespace steplab::footsteps
