// The seed's greedy footstep search (seed §2.1.1, formulations.md §3).
//
// From the last accepted step (the anchor, at the trajectory's first sample)
// the next foot (the other one) may land on any later sample k of the unicycle
// trajectory; its placement is the foot of seed Eq. 1 at that sample. Samples
// with t_min ≤ Δt ≤ t_max, ‖Δx‖ ≤ d_max and |Δθ| ≤ θ_max are feasible; the one
// of least K_t/Δt² + K_x‖Δx‖² is accepted and becomes the new anchor.
//  * Ties: the earliest sample wins (a later sample must be strictly cheaper).
//  * First step: the anchor is the stance foot of the initial double support
//    (steps[1]); Δx is measured to it.
//  * Last step: a step on a sample at or after the unicycle's arrival stands at
//    the goal pose. When two consecutive steps stand there, the feet are side
//    by side at the goal and the walk is closed (the closing step takes the
//    Δt the cost prefers, t_max, since its Δx no longer changes).
//  * No feasible sample: scenario::InputError naming the constraint that no
//    sample in the time window meets (or the pair that none meets together),
//    the step searched from and its time.
#ifndef STEPLAB_FOOTSTEPS_GREEDY_SEARCH_H_
#define STEPLAB_FOOTSTEPS_GREEDY_SEARCH_H_

#include <vector>

#include "footsteps/planner_settings.h"
#include "footsteps/unicycle_trajectory.h"
#include "walk/footstep_plan.h"

namespace steplab::footsteps {

struct GreedyOutcome {
  std::vector<int> samples;   // trajectory sample of each appended step
  bool reached_goal = false;  // closed at the goal
};

// Appends up to `max_new_steps` steps (< 0: until closed) to `plan`, whose
// last step is the anchor; trajectory.time(0) must be the anchor's impact time.
GreedyOutcome GreedySearch(const UnicycleTrajectory& trajectory, const PlannerSettings& settings,
                           int max_new_steps, walk::FootstepPlan* plan);

// Foot `foot` placed at sample k.
walk::Footstep FootAtSample(const UnicycleTrajectory& trajectory, int k, walk::Foot foot,
                            double ell_m);

}  // namespace steplab::footsteps

#endif  // STEPLAB_FOOTSTEPS_GREEDY_SEARCH_H_
