// Planning a scenario file's walk: the `planner:` section and `walk:` of a
// scenario::Scenario (docs/plant-and-scenarios.md) to a footstep plan.
#ifndef STEPLAB_FOOTSTEPS_SCENARIO_PLANNING_H_
#define STEPLAB_FOOTSTEPS_SCENARIO_PLANNING_H_

#include "footsteps/planner.h"
#include "footsteps/planner_settings.h"
#include "footsteps/walk_request.h"
#include "scenario/scenario.h"

namespace steplab::footsteps {

// ParsePlannerSettings over scenario.planner, with the scenario's robot.
// Throws scenario::InputError ("<file>: planner.<key>: ...").
PlannerSettings PlannerSettingsFromScenario(const scenario::Scenario& scenario);
// start (x, y, yaw), goal (x, y; the goal yaw is not used: the unicycle ends
// heading along its approach), steps; t_start = 0.
WalkRequest WalkFromScenario(const scenario::Scenario& scenario);
// The scenario's plan with `method` (the planner section's `timing` if none).
PlanResult PlanScenario(const scenario::Scenario& scenario);
PlanResult PlanScenario(const scenario::Scenario& scenario, TimingMethod method);

}  // namespace steplab::footsteps

#endif  // STEPLAB_FOOTSTEPS_SCENARIO_PLANNING_H_
