// How far a controller's executed plan moved from the nominal one.
#ifndef STEPLAB_SIM_PLAN_COMPARISON_H_
#define STEPLAB_SIM_PLAN_COMPARISON_H_

#include "walk/footstep_plan.h"

namespace steplab::sim {

struct PlanChange {
  // Footsteps whose position moved by more than tol_m or whose impact time
  // moved by more than tol_s; footsteps present in only one plan count too.
  // The defaults (1 mm, 1 ms) ignore the µm-level drift of IS-MPC's
  // footstep variables (β-weighted, never exactly on the plan).
  int steps_adapted = 0;
  double max_step_change_m = 0.0;    // largest ‖Δposition‖ over common indices
  double max_timing_change_s = 0.0;  // largest |Δt_impact| over common indices
};

PlanChange ComparePlans(const walk::FootstepPlan& nominal, const walk::FootstepPlan& executed,
                        double tol_m = 1e-3, double tol_s = 1e-3);

}  // namespace steplab::sim

#endif  // STEPLAB_SIM_PLAN_COMPARISON_H_
