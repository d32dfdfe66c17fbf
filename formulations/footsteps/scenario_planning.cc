#include "footsteps/scenario_planning.h"

#include "scenario/yaml_reader.h"

namespace steplab::footsteps {

PlannerSettings PlannerSettingsFromScenario(const scenario::Scenario& s) {
  scenario::YamlReader reader(s.planner, s.file, "planner");
  return ParsePlannerSettings(reader, s.robot);
}

WalkRequest WalkFromScenario(const scenario::Scenario& s) {
  WalkRequest w;
  w.start = s.walk.start.head<2>();
  w.start_yaw_rad = s.walk.start[2];
  w.goal = s.walk.goal.head<2>();
  w.num_steps = s.walk.steps;
  w.t_start_s = 0.0;
  return w;
}

PlanResult PlanScenario(const scenario::Scenario& s) {
  const PlannerSettings settings = PlannerSettingsFromScenario(s);
  FootstepPlanner planner(settings);
  return planner.Plan(WalkFromScenario(s), settings.timing);
}

PlanResult PlanScenario(const scenario::Scenario& s, TimingMethod method) {
  FootstepPlanner planner(PlannerSettingsFromScenario(s));
  return planner.Plan(WalkFromScenario(s), method);
}

}  // namespace steplab::footsteps
