// The files `steplab plan` writes: plan.csv (index, foot, x, y, theta,
// t_impact; metres, radians, seconds) and plan.json (method, cost, largest
// constraint violation, solve time, ...). docs/footstep-planning.md.
#ifndef STEPLAB_FOOTSTEPS_PLAN_OUTPUT_H_
#define STEPLAB_FOOTSTEPS_PLAN_OUTPUT_H_

#include <nlohmann/json.hpp>
#include <string>

#include "footsteps/planner.h"

namespace steplab::footsteps {

std::string PlanCsv(const walk::FootstepPlan& plan);
nlohmann::ordered_json PlanJson(const PlanResult& result);

}  // namespace steplab::footsteps

#endif  // STEPLAB_FOOTSTEPS_PLAN_OUTPUT_H_
