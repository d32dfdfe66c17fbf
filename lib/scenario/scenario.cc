#include "scenario/scenario.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include "scenario/input_error.h"
#include "scenario/yaml_reader.h"

namespace steplab::scenario {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

[[noreturn]] void Fail(const std::string& source, const std::string& key,
                       const std::string& expected, const std::string& got) {
  throw InputError(source + ": " + key + ": expected " + expected + ", got " + got);
}

// The robot's ranges are those of a humanoid walking as a LIP, each with its
// reason in docs/robustness.md ("Ranges and caps"); outside them the
// model's numbers overflow (a push of 1e5 N on 1e-300 kg) or describe no
// robot (gravity 1e-6 m/s² makes the capture distance kilometres).
walk::RobotParams ReadRobot(YamlReader r) {
  const std::string preset = r.RequiredString("preset", walk::RobotPresetNames());
  walk::RobotParams p = walk::RobotPreset(preset);
  const walk::RobotParams base = p;
  p.mass_kg = r.Double("mass_kg", p.mass_kg, 1.0, 500.0);
  p.com_height_m = r.Double("com_height_m", p.com_height_m, 0.1, 3.0);
  p.gravity_mps2 = r.Double("gravity_mps2", p.gravity_mps2, 1.0, 30.0);
  p.t_min_s = r.Double("t_min_s", p.t_min_s, 0.05, 10.0);
  p.t_max_s = r.Double("t_max_s", p.t_max_s, 0.05, 10.0);
  p.ell_m = r.Double("ell_m", p.ell_m, 0.0, 1.0, true);
  p.d_ax_m = r.Double("d_ax_m", p.d_ax_m, 0.0, 2.0);
  p.d_ay_m = r.Double("d_ay_m", p.d_ay_m, 0.0, 2.0);
  p.d_zx_m = r.Double("d_zx_m", p.d_zx_m, 0.0, 1.0);
  p.d_zy_m = r.Double("d_zy_m", p.d_zy_m, 0.0, 1.0);
  p.double_support_fraction =
      r.Double("double_support_fraction", p.double_support_fraction, 0.0, 0.5, false, true);
  p.max_swing_speed_mps = r.Double("max_swing_speed_mps", p.max_swing_speed_mps, 0.0, 100.0, true);
  p.max_swing_acceleration_mps2 =
      r.Double("max_swing_acceleration_mps2", p.max_swing_acceleration_mps2, 0.0, 1000.0, true);
  r.Finish();
  const bool changed = p.mass_kg != base.mass_kg || p.com_height_m != base.com_height_m ||
                       p.gravity_mps2 != base.gravity_mps2 || p.t_min_s != base.t_min_s ||
                       p.t_max_s != base.t_max_s || p.ell_m != base.ell_m ||
                       p.d_ax_m != base.d_ax_m || p.d_ay_m != base.d_ay_m ||
                       p.d_zx_m != base.d_zx_m || p.d_zy_m != base.d_zy_m ||
                       p.double_support_fraction != base.double_support_fraction ||
                       p.max_swing_speed_mps != base.max_swing_speed_mps ||
                       p.max_swing_acceleration_mps2 != base.max_swing_acceleration_mps2;
  if (changed) p.preset = "";  // custom (robot.h's convention)
  return p;
}

Eigen::Vector3d Pose(YamlReader& r, const std::string& key) {
  const std::vector<double> v = r.Vector(key, {}, 3, -1e4, 1e4);
  if (v.empty()) r.Fail(key, "a list [x_m, y_m, yaw_rad]", "nothing (the key is missing)");
  return {v[0], v[1], v[2]};
}

WalkSpec ReadWalk(YamlReader r) {
  WalkSpec w;
  w.start = Pose(r, "start");
  w.goal = Pose(r, "goal");
  w.steps = r.RequiredInt("steps", 0, 10000);
  r.Finish();
  return w;
}

TimingSpec ReadTiming(YamlReader r) {
  TimingSpec t;
  t.control_period_s = r.Double("control_period_s", 0.01, 0.0, 0.1, true);
  t.duration_s = r.RequiredDouble("duration_s", 0.0, 3600.0, true);
  r.Finish();
  return t;
}

VerdictSpec ReadVerdict(YamlReader r) {
  VerdictSpec v;
  v.settle_time_s = r.Double("settle_time_s", v.settle_time_s, 0.0, 100.0);
  v.max_com_speed_mps = r.Double("max_com_speed_mps", v.max_com_speed_mps, 0.0, 10.0, true);
  v.capture_steps = r.Int("capture_steps", v.capture_steps, 0, 100);
  v.vrp_tolerance_m = r.Double("vrp_tolerance_m", v.vrp_tolerance_m, 0.0, 1.0);
  r.Finish();
  return v;
}

lip::Push ReadPush(YamlReader r) {
  lip::Push p;
  const bool has_step = r.Has("step"), has_time = r.Has("t_start_s");
  if (has_step == has_time) {
    r.Fail("step", "exactly one of step (with offset_s) or t_start_s",
           has_step ? "both" : "neither");
  }
  if (has_step) {
    p.start = lip::Push::Start::kStepOffset;
    p.step = r.RequiredInt("step", 2, kMaxPushStep);
    p.offset_s = r.Double("offset_s", 0.0, 0.0, kMaxPushOffsetS);
  } else {
    if (r.Has("offset_s")) r.Fail("offset_s", "offset_s only with step", "t_start_s");
    p.start = lip::Push::Start::kAbsolute;
    p.t_start_s = r.RequiredDouble("t_start_s", 0.0, 3600.0);
  }
  p.duration_s = r.RequiredDouble("duration_s", 0.0, kMaxPushDurationS, true);
  const std::vector<double> f = r.Vector("force_n", {}, 2, -kMaxPushForceN, kMaxPushForceN);
  if (f.empty()) r.Fail("force_n", "a list [f_x_n, f_y_n]", "nothing (the key is missing)");
  p.force_n = {f[0], f[1]};
  r.Finish();
  return p;
}

std::string Describe(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsMap()) return "a mapping";
  if (n.IsNull()) return "null";
  return "a list";
}

}  // namespace

const char* ToString(PlantMode mode) {
  switch (mode) {
    case PlantMode::kIdeal: return "ideal";
    case PlantMode::kPhysical: return "physical";
    case PlantMode::kMujoco: return "mujoco";
  }
  return "?";
}

const char* PlantModeNames() { return "ideal|physical|mujoco"; }

PlantMode ParsePlantMode(const std::string& text) {
  if (text == "ideal") return PlantMode::kIdeal;
  if (text == "physical") return PlantMode::kPhysical;
  if (text == "mujoco") return PlantMode::kMujoco;
  throw std::invalid_argument(std::string("plant mode: expected ") + PlantModeNames() + ", got '" +
                              text + "'");
}

int TimingSpec::ticks() const {
  return static_cast<int>(std::llround(duration_s / control_period_s));
}

YAML::Node Scenario::ControllerSection(const std::string& name) const {
  const auto it = controller.find(name);
  return it == controller.end() ? YAML::Node(YAML::NodeType::Null) : it->second;
}

std::vector<std::string> KnownControllerSections() { return {"dcm", "ismpc"}; }

void ValidateScenario(const Scenario& s, const std::string& source) {
  const walk::RobotParams& r = s.robot;
  if (r.t_min_s > r.t_max_s) {
    Fail(source, "robot.t_min_s", "a value <= robot.t_max_s (" + Num(r.t_max_s) + ")",
         Num(r.t_min_s));
  }
  if (s.timing.duration_s < s.timing.control_period_s) {
    Fail(source, "timing.duration_s",
         "at least one control period (" + Num(s.timing.control_period_s) + " s)",
         Num(s.timing.duration_s));
  }
  const double ticks = s.timing.duration_s / s.timing.control_period_s;
  if (std::abs(ticks - std::round(ticks)) > 1e-6 * std::max(1.0, ticks)) {
    Fail(source, "timing.duration_s",
         "a multiple of timing.control_period_s (" + Num(s.timing.control_period_s) + " s)",
         Num(s.timing.duration_s));
  }
  // The log is preallocated (≈ 300 bytes a tick): cap a run at 1e6 ticks.
  if (ticks > 1e6) {
    Fail(source, "timing.duration_s", "at most 1e6 control ticks (duration / period)",
         Num(ticks) + " ticks");
  }
  for (size_t i = 0; i < s.pushes.size(); ++i) {
    const lip::Push& p = s.pushes[i];
    const std::string key = "pushes[" + std::to_string(i) + "]";
    if (p.start == lip::Push::Start::kStepOffset) {
      // Footsteps 0 and 1 are the initial feet; the walk's are 2..steps+1.
      // With steps = 0 (walk to the goal) the plan decides, at simulate time.
      if (p.step < 2 || (s.walk.steps > 0 && p.step > s.walk.steps + 1)) {
        Fail(source, key + ".step",
             "a footstep of the walk, in [2, " +
                 (s.walk.steps > 0 ? std::to_string(s.walk.steps + 1) : std::string("...")) +
                 "] (walk.steps = " + std::to_string(s.walk.steps) +
                 "; footsteps 0 and 1 are the initial feet)",
             std::to_string(p.step));
      }
    } else if (p.t_start_s >= s.timing.duration_s) {
      Fail(source, key + ".t_start_s",
           "a time before the end of the run (" + Num(s.timing.duration_s) + " s)",
           Num(p.t_start_s));
    }
    if (!p.force_n.allFinite() || !std::isfinite(p.duration_s) || p.duration_s <= 0) {
      Fail(source, key, "a finite force and a duration > 0", "an invalid push");
    }
    if (p.duration_s > kMaxPushDurationS) {
      Fail(source, key + ".duration_s", "a number in (0, " + Num(kMaxPushDurationS) + "] s",
           Num(p.duration_s));
    }
    // The magnitude, as --push-force gives it (each component alone is
    // bounded on reading); the tolerance keeps --push-force 1e5 at 45 degrees,
    // whose components' norm rounds a few ulps above 1e5, in range.
    if (p.force_n.norm() > kMaxPushForceN * (1.0 + 1e-12)) {
      Fail(source, key + ".force_n",
           "a force of magnitude at most " + Num(kMaxPushForceN) + " N (as --push-force)",
           Num(p.force_n.norm()) + " N");
    }
  }
}

namespace {

// Sees a document's parse events and builds nothing: counts documents.
class DocumentCounter : public YAML::EventHandler {
 public:
  YAML::Mark last_start;  // where the last document seen starts
  void OnDocumentStart(const YAML::Mark& mark) override { last_start = mark; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// YAML text has no control characters but tab, LF and CR (YAML 1.2, 5.1).
// Checked before yaml-cpp sees the text: a NUL byte made LoadAll loop forever
// (the scenario fuzzer's timeout-7c9d9958..., tests/data/bad_inputs/scenario).
void CheckYamlCharacters(const std::string& text, const std::string& file_name) {
  int line = 1, column = 1;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if ((byte < 0x20 && c != '\t' && c != '\n' && c != '\r') || byte == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", byte);
      throw InputError(file_name + ": <document>: expected YAML text (no control characters "
                       "but tab, LF and CR), got the byte " + hex + " at line " +
                       std::to_string(line) + ", column " + std::to_string(column));
    }
    if (c == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
}

}  // namespace

Scenario ParseScenario(const std::string& yaml_text, const std::string& file_name) {
  CheckYamlCharacters(yaml_text, file_name);
  // The first two documents are parsed, so that a syntax error in either is
  // reported and a second document is an error rather than silently ignored.
  // (Not YAML::LoadAll, which loops until the parser says the stream ended.)
  YAML::Node root;
  try {
    std::istringstream in(yaml_text);
    YAML::Parser parser(in);
    DocumentCounter counter;
    parser.HandleNextDocument(counter);
    if (parser.HandleNextDocument(counter)) {
      throw InputError(file_name + ": <document>: expected one YAML document, got 2 or more (the "
                       "second starts at line " + std::to_string(counter.last_start.line + 1) +
                       ")");
    }
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(file_name + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) +
                     ", column " + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) {
    throw InputError(file_name + ": <document>: expected a mapping of sections (robot, walk, "
                     "timing, ...), got " + (root.IsDefined() ? Describe(root) : "nothing"));
  }
  YamlReader top(root, file_name, "");
  Scenario s;
  s.file = file_name;
  s.description = top.String("description", "");
  if (!top.Has("robot")) top.Fail("robot", "a mapping with preset:", "nothing (missing)");
  s.robot = ReadRobot(top.Child("robot"));
  if (!top.Has("walk")) top.Fail("walk", "a mapping with start, goal, steps", "nothing (missing)");
  s.walk = ReadWalk(top.Child("walk"));
  if (!top.Has("timing")) top.Fail("timing", "a mapping with duration_s", "nothing (missing)");
  s.timing = ReadTiming(top.Child("timing"));
  s.verdict = ReadVerdict(top.Child("verdict"));
  s.plant = ParsePlantMode(top.String("plant", "ideal", {"ideal", "physical", "mujoco"}));

  // planner: kept raw (a mapping or absent) for the planner module.
  top.Child("planner");  // checks it is a mapping
  s.planner = top.Raw("planner");
  top.Child("mujoco");  // checks it is a mapping; its keys are the multibody plant's
  s.mujoco = top.Raw("mujoco");

  // controller: `name:` plus one raw mapping per known controller.
  {
    YamlReader c = top.Child("controller");
    s.default_controller = c.String("name", "");
    for (const std::string& name : KnownControllerSections()) {
      c.Child(name);  // checks it is a mapping
      if (c.Has(name)) s.controller[name] = c.Raw(name);
    }
    c.Finish();
  }

  // pushes: a list of mappings.
  const YAML::Node list = top.Raw("pushes");
  if (!list.IsSequence() && !list.IsNull()) top.Fail("pushes", "a list of pushes", Describe(list));
  for (size_t i = 0; list.IsSequence() && i < list.size(); ++i) {
    s.pushes.push_back(
        ReadPush(YamlReader(list[i], file_name, "pushes[" + std::to_string(i) + "]")));
  }
  top.Finish();
  ValidateScenario(s, file_name);
  return s;
}

Scenario LoadScenario(const std::string& path) {
  const std::string too_big = path + ": expected a scenario file of at most " +
                              std::to_string(kMaxScenarioFileBytes) + " bytes, got ";
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path + ": expected a scenario file, got a directory");
  }
  if (std::filesystem::is_regular_file(path, ec)) {
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (!ec && size > static_cast<std::uintmax_t>(kMaxScenarioFileBytes)) {
      throw InputError(too_big + std::to_string(size) + " bytes");
    }
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the scenario file");
  // Read at most one byte past the cap: a device or pipe has no size to check.
  std::string text(static_cast<size_t>(kMaxScenarioFileBytes) + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(in.gcount()));
  if (static_cast<long long>(text.size()) > kMaxScenarioFileBytes) {
    throw InputError(too_big + "more (reading stopped there)");
  }
  return ParseScenario(text, path);
}

}  // namespace steplab::scenario
