// A scenario file: robot, walk, planner and controller settings, pushes,
// plant mode and timing (docs/plant-and-scenarios.md gives the format).
// Everything steplab itself owns is validated on load; the planner and
// controller sections are kept as raw YAML and parsed, with YamlReader, by
// the planner and controller modules.
#ifndef STEPLAB_SCENARIO_SCENARIO_H_
#define STEPLAB_SCENARIO_SCENARIO_H_

#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <map>
#include <string>
#include <vector>

#include "lip/push.h"
#include "walk/robot.h"

namespace steplab::scenario {

// What the plant does with the commanded ZMP (formulations.md §3, issue 3):
// kIdeal applies it as is; kPhysical projects it onto the support polygon.
// kMujoco is the multibody humanoid in MuJoCo driven through the whole-body
// QP (docs/humanoid.md): the ZMP command becomes CoM-acceleration tasks and
// the applied ZMP is the measured centre of pressure.
enum class PlantMode { kIdeal, kPhysical, kMujoco };
// "ideal|physical|mujoco" (for messages).
const char* PlantModeNames();
const char* ToString(PlantMode mode);
PlantMode ParsePlantMode(const std::string& text);  // throws std::invalid_argument

struct WalkSpec {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // x [m], y [m], yaw [rad]
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();   // x [m], y [m], yaw [rad]
  // Footsteps after the two initial feet (the plan has steps + 2 entries);
  // 0: walk until the feet stand side by side at the goal. The seed walk
  // (Table 3: footsteps 1..10, footstep 1 being an initial foot) is 9.
  int steps = 9;
};

struct TimingSpec {
  double control_period_s = 0.01;
  double duration_s = 8.0;
  int ticks() const;  // duration / period, rounded to the nearest integer
};

// The recovery verdict's numbers (sim/verdict.h; docs/plant-and-scenarios.md).
struct VerdictSpec {
  double settle_time_s = 1.0;        // after the last impact
  double max_com_speed_mps = 0.05;   // "at rest"
  int capture_steps = 0;             // N of the N-step capture distance; 0 = ∞
  // vrp_feasible: the commanded ZMP (= VRP) may leave the support polygon by
  // at most this much at any tick [m] (the seed's §4.3.1 test).
  double vrp_tolerance_m = 0.001;
};

struct Scenario {
  std::string file;         // as given on load (used in error messages)
  std::string description;  // free text
  walk::RobotParams robot;
  WalkSpec walk;
  YAML::Node planner;                            // raw `planner:` (may be null)
  std::map<std::string, YAML::Node> controller;  // raw `controller.<name>:` sections
  std::string default_controller;                // `controller.name:`, "" if absent
  std::vector<lip::Push> pushes;
  PlantMode plant = PlantMode::kIdeal;
  // Raw `mujoco:` section: the multibody plant's settings (model file, the
  // whole-body QP's weights, the walking tasks' gains; docs/humanoid.md),
  // read by the multibody simulator. May be null.
  YAML::Node mujoco;
  TimingSpec timing;
  VerdictSpec verdict;

  // The raw section of one controller (a null node when the file has none).
  YAML::Node ControllerSection(const std::string& name) const;
};

// The ranges of a push's fields, shared by the scenario file (`pushes:`) and
// the `steplab simulate --push-*` flags (sim::ApplyOverrides), so that a
// value refused in one is refused in the other (docs/robustness.md).
inline constexpr double kMaxPushForceN = 1e5;       // |force| [N], flag and file alike
inline constexpr double kMaxPushDurationS = 100.0;  // duration in (0, 100] s
inline constexpr double kMaxPushOffsetS = 100.0;    // offset after footstep K-1 in [0, 100] s
inline constexpr int kMaxPushStep = 100000;         // footstep index K in [2, 100000]

// A scenario file is at most this big: the largest shipped scenario is under
// 2 kB and one with every key of the format and a hundred pushes about 10 kB;
// 1 MiB leaves a factor of 100 and keeps a wrong file (a log, /dev/zero) from
// being read into memory.
inline constexpr long long kMaxScenarioFileBytes = 1 << 20;

// The controller sections a scenario may have (`controller.<name>:`).
std::vector<std::string> KnownControllerSections();

// Loads and validates. Throws InputError ("<file>: <key>: expected ..., got ..."),
// also for a file larger than kMaxScenarioFileBytes (checked while reading,
// so that a device or pipe without a size is refused too) and for a file
// with more than one YAML document.
Scenario LoadScenario(const std::string& path);
Scenario ParseScenario(const std::string& yaml_text, const std::string& file_name);

// Checks the cross-field rules (T_min ≤ T_max, pushes on existing steps and
// inside the run, ...). LoadScenario calls it; call it again after changing
// fields (e.g. from command-line flags). `source` names who set the values.
void ValidateScenario(const Scenario& scenario, const std::string& source);

}  // namespace steplab::scenario

#endif  // STEPLAB_SCENARIO_SCENARIO_H_
