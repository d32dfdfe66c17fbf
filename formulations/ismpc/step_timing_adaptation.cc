#include "ismpc/step_timing_adaptation.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace steplab::ismpc {

TimingDecision DecideStepTiming(const StepTimingSettings& s, const walk::FootstepPlan& plan,
                                double t_k_s, const Eigen::Vector2d& x_u,
                                const FeasibilityRegion& region, double earliest_impact_s) {
  TimingDecision d;
  const walk::SupportPhase phase = walk::PhaseAt(plan, t_k_s);
  if (phase.double_support) return d;  // timing is adapted in single support
  const int j = phase.stance, next = j + 1;
  if (next >= plan.size()) return d;
  d.triggered = !region.Contains(x_u, s.margin_m);
  if (!d.triggered) return d;

  const double t_j = plan.steps[j].t_impact_s, t_next = plan.steps[next].t_impact_s;
  const double t_rem = t_next - t_k_s;
  if (!(t_rem > 0)) return d;
  const double lambda0 = std::exp(-s.eta * t_rem);
  const Eigen::Vector2d centre = plan.steps[j].position;
  const Eigen::Vector2d h = BoxHalfExtent(plan.steps[j].yaw_rad, s.d_zx_m, s.d_zy_m);

  double lambda_needed = 0.0;  // the largest over the axes: the shorter step
  for (int axis = 0; axis < 2; ++axis) {
    const double M0 = centre[axis] + h[axis], m0 = centre[axis] - h[axis];
    const double XM = M0 + (region.max[axis] - M0) / lambda0;
    const double Xm = m0 + (region.min[axis] - m0) / lambda0;
    const double xu = x_u[axis];
    if (xu > region.max[axis] - s.margin_m && XM > M0) {
      lambda_needed = std::max(lambda_needed, (xu + s.margin_m - M0) / (XM - M0));
    }
    if (xu < region.min[axis] + s.margin_m && Xm < m0) {
      lambda_needed = std::max(lambda_needed, (xu - s.margin_m - m0) / (Xm - m0));
    }
  }
  if (!(lambda_needed > lambda0)) return d;  // shortening does not help / not needed
  const double t_rem_new =
      lambda_needed >= 1.0 ? 0.0 : -std::log(lambda_needed) / s.eta;
  double duration = (t_k_s - t_j) + t_rem_new;
  // The double support before the impact must not start before the next sample:
  // t_next' − f (t_next' − t_j) ≥ t_k + δ.
  const double f = plan.double_support_fraction;
  const double earliest = ((t_k_s + s.delta_s) - f * t_j) / (1.0 - f);
  const double lo = std::max(s.t_min_s, earliest - t_j);
  if (duration < lo) {
    duration = lo;
    d.clipped = true;
  }
  if (duration > s.t_max_s) {
    duration = s.t_max_s;
    d.clipped = true;
  }
  if (t_j + duration < earliest_impact_s) {  // the swing foot would not be there yet
    duration = earliest_impact_s - t_j;
    d.reach_limited = true;
  }
  const double new_impact = t_j + duration;
  if (!(new_impact < t_next - s.min_change_s)) return d;
  d.change = true;
  d.step = next;
  d.new_impact_s = new_impact;
  d.shift_s = new_impact - t_next;
  return d;
}

void ApplyStepTiming(const TimingDecision& decision, walk::FootstepPlan* plan) {
  if (!decision.change) return;
  for (int k = decision.step; k < plan->size(); ++k) plan->steps[k].t_impact_s += decision.shift_s;
}

}  // namespace steplab::ismpc
