// The planner's objective and constraints evaluated on a footstep plan, the
// same way for the greedy search and both timing optimizers: for each planned
// step j (from `first` on) with predecessor j−1,
//   Δt_j = t_j − t_{j−1},  Δx_j = p_j − p_{j−1} (foot to foot, seed §2.1.1),
//   Δθ_j = θ_j − θ_{j−1} (wrapped to (−π, π]),
//   φ = Σ_j K_t/Δt_j² + K_x‖Δx_j‖²,
//   t_min ≤ Δt_j ≤ t_max,  ‖Δx_j‖ ≤ d_max,  |Δθ_j| ≤ θ_max.
#ifndef STEPLAB_FOOTSTEPS_PLAN_METRICS_H_
#define STEPLAB_FOOTSTEPS_PLAN_METRICS_H_

#include <algorithm>

#include "footsteps/planner_settings.h"
#include "walk/footstep_plan.h"

namespace steplab::footsteps {

// Largest violation of each kind (0 when it holds), in its own unit.
struct ConstraintViolation {
  double duration_s = 0;  // max(t_min − Δt, Δt − t_max, 0)
  double distance_m = 0;  // max(‖Δx‖ − d_max, 0)
  double angle_rad = 0;   // max(|Δθ| − θ_max, 0)
  double arrival_s = 0;   // closed walks: how early the feet close before the
                          // unicycle arrives (timing optimizers only)
  double Largest() const { return std::max({duration_s, distance_m, angle_rad, arrival_s}); }
};

double StepCost(const walk::Footstep& previous, const walk::Footstep& step,
                const PlannerSettings& settings);
// φ over steps first..N−1 (first ≥ 1; 2 = every step after the initial feet).
double PlanCost(const walk::FootstepPlan& plan, const PlannerSettings& settings, int first = 2);
ConstraintViolation PlanViolation(const walk::FootstepPlan& plan, const PlannerSettings& settings,
                                  int first = 2);
double WrapAngle(double angle_rad);

}  // namespace steplab::footsteps

#endif  // STEPLAB_FOOTSTEPS_PLAN_METRICS_H_
