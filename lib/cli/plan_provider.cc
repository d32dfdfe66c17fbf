// The footstep planner (formulations/footsteps) as the nominal plan of
// `steplab simulate`: the scenario's walk planned with its `planner:`
// settings (greedy search unless the section sets `timing: ceres|ipopt`).
#include "footsteps/scenario_planning.h"
#include "sim/plan_provider.h"

namespace {

steplab::walk::FootstepPlan PlanFromScenario(const steplab::scenario::Scenario& scenario) {
  return steplab::footsteps::PlanScenario(scenario).plan;
}

}  // namespace

STEPLAB_REGISTER_PLAN_PROVIDER(footsteps_planner, PlanFromScenario);
