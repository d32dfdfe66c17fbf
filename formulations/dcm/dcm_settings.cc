#include "dcm/dcm_settings.h"

#include <stdexcept>
#include <string>
#include <vector>

#include "dcm/simplified_model_control.h"
#include "scenario/input_error.h"

namespace steplab::dcm {
namespace {

model::OptionValue ParseOptionValue(const std::string& text) {
  try {
    std::size_t used = 0;
    const long i = std::stol(text, &used);
    if (used == text.size()) return static_cast<int>(i);
  } catch (const std::exception&) {
  }
  try {
    std::size_t used = 0;
    const double d = std::stod(text, &used);
    if (used == text.size()) return d;
  } catch (const std::exception&) {
  }
  return text;
}

}  // namespace

const char* ToString(LaterSteps policy) {
  return policy == LaterSteps::kPlanner ? "planner" : "shift";
}

DcmSettings DefaultDcmSettings(const walk::RobotParams& robot) {
  DcmSettings s;
  s.adapter.t_min_s = robot.t_min_s;
  s.adapter.t_max_s = robot.t_max_s;
  s.adapter.kinematic_half_box_m = Eigen::Vector2d(robot.d_ax_m, robot.d_ay_m);
  s.adapter.ell_m = robot.ell_m;
  s.adapter.stance_box_m = Eigen::Vector2d(robot.d_ax_m, robot.d_ay_m);
  s.adapter.swing_limits = walk::SwingLimitsOf(robot);
  return s;
}

void ValidateDcmSettings(const DcmSettings& s, const std::string& where) {
  const std::string why = CheckDcmGain(s.gain);
  if (!why.empty()) throw scenario::InputError(where + ": gain: " + why);
  try {
    ValidateStepAdapterSettings(s.adapter, where + ": step_adapter");
    ValidateReplanThresholds(s.replan, where + ": replanning");
  } catch (const std::invalid_argument& e) {
    throw scenario::InputError(e.what());
  }
  if (s.solver.empty()) throw scenario::InputError(where + ": solver: expected a solver name");
}

DcmSettings ParseDcmSettings(scenario::YamlReader& r) {
  return ParseDcmSettings(r, walk::RobotParams{});
}

DcmSettings ParseDcmSettings(scenario::YamlReader& r, const walk::RobotParams& robot) {
  DcmSettings s = DefaultDcmSettings(robot);
  const double k = r.Double("gain", 1.1, 1.0, 1e3, /*open_min=*/true);
  s.gain = k * Eigen::Matrix2d::Identity();
  if (r.Has("gain_matrix")) {
    const std::vector<double> m = r.Vector("gain_matrix", {}, 4, -1e3, 1e3);
    s.gain << m[0], m[1], m[2], m[3];
    const std::string why = CheckDcmGain(s.gain);
    if (!why.empty()) r.Fail("gain_matrix", "a K with every eigenvalue's real part > 1", why);
  }

  s.feedforward = ParseFeedforward(
      r.String("feedforward", ToString(s.feedforward), {"zero_order_hold", "continuous"}));

  scenario::YamlReader a = r.Child("step_adapter");
  s.adapt_steps = a.Bool("enabled", true);
  s.adapter.form =
      ParseAdapterForm(a.String("form", ToString(s.adapter.form), {"mean_zmp", "constant_zmp"}));
  s.adapter.kinematic_region = ParseKinematicRegion(
      a.String("kinematic_region", ToString(s.adapter.kinematic_region), {"stance", "nominal"}));
  s.adapter.swing_reach = a.Bool("swing_reach", s.adapter.swing_reach);
  const StepAdapterSettings& d = s.adapter;
  const std::vector<double> w = a.Vector("weights",
                                         {d.weight_step.x(), d.weight_step.y(), d.weight_offset.x(),
                                          d.weight_offset.y(), d.weight_timing},
                                         5, 1e-12, 1e12);
  s.adapter.weight_step = Eigen::Vector2d(w[0], w[1]);
  s.adapter.weight_offset = Eigen::Vector2d(w[2], w[3]);
  s.adapter.weight_timing = w[4];
  const std::vector<double> box = a.Vector(
      "kinematic_box", {d.kinematic_half_box_m.x(), d.kinematic_half_box_m.y()}, 2, 0.0, 10.0);
  s.adapter.kinematic_half_box_m = Eigen::Vector2d(box[0], box[1]);
  s.adapter.t_min_s = a.Double("t_min", d.t_min_s, 0.0, 10.0, /*open_min=*/true);
  s.adapter.t_max_s = a.Double("t_max", d.t_max_s, 0.0, 10.0, /*open_min=*/true);
  if (!(s.adapter.t_min_s < s.adapter.t_max_s)) {
    a.Fail("t_min", "a value below t_max (" + std::to_string(s.adapter.t_max_s) + " s)",
           std::to_string(s.adapter.t_min_s));
  }
  a.Finish();

  scenario::YamlReader p = r.Child("replanning");
  s.replan.footstep_m = p.Double("footstep_m", s.replan.footstep_m, 0.0, 10.0);
  s.replan.dcm_eos_m = p.Double("dcm_eos_m", s.replan.dcm_eos_m, 0.0, 10.0);
  s.replan.impact_s = p.Double("impact_s", s.replan.impact_s, 0.0, 10.0);
  s.later_steps = p.String("later_steps", "planner", {"planner", "shift"}) == "planner"
                      ? LaterSteps::kPlanner
                      : LaterSteps::kShift;
  p.Finish();

  s.solver = r.String("solver", s.solver);
  if (s.solver.empty()) r.Fail("solver", "a solver name", "an empty string");
  const YAML::Node options = r.Raw("solver_options");
  if (options.IsDefined() && !options.IsNull()) {
    if (!options.IsMap()) r.Fail("solver_options", "a mapping {option name: value}");
    for (const auto& kv : options) {
      const std::string name = kv.first.Scalar();
      if (!kv.second.IsScalar()) r.Fail("solver_options." + name, "a number or a string");
      s.solver_options[name] = ParseOptionValue(kv.second.Scalar());
    }
  }
  r.Finish();
  ValidateDcmSettings(s, r.file() + ": controller.dcm");
  return s;
}

}  // namespace steplab::dcm
