#include "footsteps/plan_output.h"

#include <cstdio>

namespace steplab::footsteps {

std::string PlanCsv(const walk::FootstepPlan& plan) {
  std::string out = "index,foot,x,y,theta,t_impact\n";
  char line[160];
  for (int j = 0; j < plan.size(); ++j) {
    const walk::Footstep& s = plan.steps[j];
    std::snprintf(line, sizeof line, "%d,%c,%.9g,%.9g,%.9g,%.9g\n", j, walk::FootLetter(s.foot),
                  s.position.x(), s.position.y(), s.yaw_rad, s.t_impact_s);
    out += line;
  }
  return out;
}

nlohmann::ordered_json PlanJson(const PlanResult& r) {
  nlohmann::ordered_json j;
  j["method"] = ToString(r.method);
  j["cost"] = r.cost;
  j["greedy_cost"] = r.greedy_cost;
  j["largest_constraint_violation"] = r.violation.Largest();
  j["violation"] = {{"duration_s", r.violation.duration_s},
                    {"distance_m", r.violation.distance_m},
                    {"angle_rad", r.violation.angle_rad},
                    {"arrival_s", r.violation.arrival_s}};
  j["solve_time_s"] = r.solve_time_s;
  j["iterations"] = r.iterations;
  j["status"] = r.status;
  j["reached_goal"] = r.reached_goal;
  j["footsteps"] = r.plan.size();
  j["first_planned"] = r.first_planned;
  j["double_support_fraction"] = r.plan.double_support_fraction;
  return j;
}

}  // namespace steplab::footsteps
