// Feasibility-driven step timing adaptation [TIMING] (Smaldone et al., RA-L
// 2021; formulations.md §2): when x_u^k leaves the feasibility region of
// feasibility_region.h, or comes within `margin` of it, shorten the current
// step so that the region moves to contain x_u^k again.
//
// Closed form. In single support on foot j, with T_rem the time left to the
// next impact and λ₀ = e^{−ηT_rem}, the region's bound on each axis splits
// into what the current foot contributes until the impact and what the
// footsteps after it contribute (a bound X on the DCM at the impact, which
// does not depend on T_rem when the later impacts shift with it):
//   x_u^M(λ₀) = M₀ + λ₀ (X^M − M₀),   x_u^m(λ₀) = m₀ + λ₀ (X^m − m₀),
// M₀, m₀ the current foot's bounds. X^{M,m} follow from the region computed
// with the current timing, the bound is linear in λ₀, and the smallest λ₀
// with x_u^m(λ₀) + margin ≤ x_u ≤ x_u^M(λ₀) − margin gives
// T_rem = −ln(λ₀)/η. The new step duration is clipped to [T_min, T_max] (and
// so that the double support does not start before the next sample); the two
// axes are combined by taking the shorter step. Only shortening is applied,
// the later impacts shift by the same amount, and the result is re-checked
// by the next tick's region (the model ignores the double-support ramp).
// Not shorter than the swing foot needs: the new impact is at least
// `earliest_impact_s` (step_reach.h, EarliestReachableImpact: the end of
// single support, t_{j+1} − f Δ_j, no earlier than t_k + τ_reach).
#ifndef STEPLAB_ISMPC_STEP_TIMING_ADAPTATION_H_
#define STEPLAB_ISMPC_STEP_TIMING_ADAPTATION_H_

#include <Eigen/Dense>
#include <limits>

#include "ismpc/feasibility_region.h"
#include "walk/footstep_plan.h"

namespace steplab::ismpc {

struct TimingDecision {
  bool change = false;
  int step = -1;               // plan index of the impact moved
  double new_impact_s = 0;     // its new time
  double shift_s = 0;          // new − old (< 0: shorter step)
  bool clipped = false;        // the closed-form duration was outside [T_min, T_max]
  bool reach_limited = false;  // raised to the earliest impact the swing foot allows
  bool triggered = false;      // x_u was outside the region (with the margin)
};

struct StepTimingSettings {
  double t_min_s = 0.2, t_max_s = 0.65;
  double margin_m = 0.0;
  double eta = 1.0;
  double delta_s = 0.01;
  double d_zx_m = 0.08, d_zy_m = 0.08;
  double min_change_s = 1e-4;  // smaller changes are not applied
};

// The decision at t_k (does not modify the plan). No allocation.
// earliest_impact_s: the earliest new impact time the swing foot allows
// (−inf: no such bound, the paper's).
TimingDecision DecideStepTiming(
    const StepTimingSettings& settings, const walk::FootstepPlan& plan, double t_k_s,
    const Eigen::Vector2d& x_u, const FeasibilityRegion& region,
    double earliest_impact_s = -std::numeric_limits<double>::infinity());

// Moves impact decision.step and all later ones by decision.shift_s.
void ApplyStepTiming(const TimingDecision& decision, walk::FootstepPlan* plan);

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_STEP_TIMING_ADAPTATION_H_
