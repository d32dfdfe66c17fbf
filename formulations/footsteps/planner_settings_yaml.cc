#include "footsteps/planner_settings.h"

namespace steplab::footsteps {

PlannerSettings ParsePlannerSettings(scenario::YamlReader& r, const walk::RobotParams& robot) {
  PlannerSettings s = DefaultPlannerSettings(robot);
  s.k_t = r.Double("k_t", s.k_t, 0, 1e6, /*open_min=*/true);
  s.k_x = r.Double("k_x", s.k_x, 0, 1e6, true);
  s.t_min_s = r.Double("t_min", s.t_min_s, 0.05, 10.0);
  s.t_max_s = r.Double("t_max", s.t_max_s, 0.05, 10.0);
  s.d_max_m = r.Double("d_max", s.d_max_m, 0, 10.0, true);
  s.theta_max_rad = r.Double("theta_max", s.theta_max_rad, 0, M_PI, true);
  s.sample_time_s = r.Double("sample_time", s.sample_time_s, 0, 1.0, true);
  s.cruise_speed_mps = r.Double("cruise_speed", s.cruise_speed_mps, 0, 10.0, true);
  s.feedback_gain = r.Double("feedback_gain", s.feedback_gain, 0, 100.0);
  s.displacement_m = r.Double("displacement", s.displacement_m, 0, 10.0, true);
  s.initial_double_support_s =
      r.Double("initial_double_support", s.initial_double_support_s, 0, 10.0);
  s.ell_m = r.Double("ell", s.ell_m, 0, 10.0, true);
  const std::string foot = r.String("first_swing_foot", "right", {"left", "right"});
  s.first_swing_foot = foot == "left" ? walk::Foot::kLeft : walk::Foot::kRight;
  s.timing = ParseTimingMethod(r.String("timing", "greedy", {"greedy", "ceres", "ipopt"}));
  r.Finish();
  // "<file>: <section>" in the messages: KeyPath("x") is "<section>.x".
  std::string section = r.KeyPath("x");
  section.pop_back();
  if (!section.empty() && section.back() == '.') section.pop_back();
  ValidatePlannerSettings(s, r.file() + ": " + (section.empty() ? "planner" : section));
  return s;
}

}  // namespace steplab::footsteps
