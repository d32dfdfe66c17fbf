#include "footsteps/scenario_planning.h"

#include "scenario/input_error.h"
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

namespace {

// Search errors ("planner: no sample satisfies ...") prefixed with the file.
PlanResult PlanWith(const scenario::Scenario& s, const PlannerSettings& settings,
                    TimingMethod method) {
  FootstepPlanner planner(settings);
  const WalkRequest walk = WalkFromScenario(s);
  try {
    return planner.Plan(walk, method);
  } catch (const scenario::InputError& e) {
    throw scenario::InputError(s.file + ": " + e.what());
  }
}

}  // namespace

PlanResult PlanScenario(const scenario::Scenario& s) {
  const PlannerSettings settings = PlannerSettingsFromScenario(s);
  return PlanWith(s, settings, settings.timing);
}

PlanResult PlanScenario(const scenario::Scenario& s, TimingMethod method) {
  return PlanWith(s, PlannerSettingsFromScenario(s), method);
}

}  // namespace steplab::footsteps
