#include "scenario/scenario.h"

#include <gtest/gtest.h>

#include <string>

#include "scenario/input_error.h"

namespace steplab::scenario {
namespace {

const std::string kGood = R"(
description: test
robot:
  preset: hrp4_seed
  mass_kg: 40
walk:
  start: [0, 0, 0]
  goal: [2, 0, 0]
  steps: 9
planner: {k_t: 0.01}
controller:
  name: dcm
  dcm: {gain: 1.1}
  ismpc: {tail: anticipative}
plant: physical
pushes:
  - step: 6
    offset_s: 0.15
    duration_s: 0.1
    force_n: [94, 0]
  - t_start_s: 1.0
    duration_s: 0.2
    force_n: [0, -10]
timing:
  control_period_s: 0.01
  duration_s: 8
verdict:
  settle_time_s: 1.5
)";

TEST(Scenario, ParsesEverySection) {
  const Scenario s = ParseScenario(kGood, "good.yaml");
  EXPECT_EQ(s.file, "good.yaml");
  EXPECT_EQ(s.description, "test");
  EXPECT_DOUBLE_EQ(s.robot.mass_kg, 40.0);
  EXPECT_EQ(s.robot.preset, "");  // an override makes it custom
  EXPECT_DOUBLE_EQ(s.robot.com_height_m, 0.75);
  EXPECT_EQ(s.walk.steps, 9);
  EXPECT_DOUBLE_EQ(s.walk.goal.x(), 2.0);
  EXPECT_DOUBLE_EQ(s.planner["k_t"].as<double>(), 0.01);
  EXPECT_EQ(s.default_controller, "dcm");
  EXPECT_DOUBLE_EQ(s.ControllerSection("dcm")["gain"].as<double>(), 1.1);
  EXPECT_EQ(s.ControllerSection("ismpc")["tail"].as<std::string>(), "anticipative");
  EXPECT_TRUE(s.ControllerSection("other").IsNull());
  EXPECT_EQ(s.plant, PlantMode::kPhysical);
  ASSERT_EQ(s.pushes.size(), 2u);
  EXPECT_EQ(s.pushes[0].start, lip::Push::Start::kStepOffset);
  EXPECT_EQ(s.pushes[0].step, 6);
  EXPECT_DOUBLE_EQ(s.pushes[0].offset_s, 0.15);
  EXPECT_DOUBLE_EQ(s.pushes[0].force_n.x(), 94.0);
  EXPECT_EQ(s.pushes[1].start, lip::Push::Start::kAbsolute);
  EXPECT_DOUBLE_EQ(s.pushes[1].t_start_s, 1.0);
  EXPECT_EQ(s.timing.ticks(), 800);
  EXPECT_DOUBLE_EQ(s.verdict.settle_time_s, 1.5);
}

TEST(Scenario, ShippedExamplesLoad) {
  const std::string dir = std::string(STEPLAB_SOURCE_DIR) + "/examples/scenarios/";
  const Scenario nominal = LoadScenario(dir + "seed_nominal.yaml");
  EXPECT_TRUE(nominal.pushes.empty());
  EXPECT_EQ(nominal.robot.preset, "hrp4_seed");
  const Scenario sagittal = LoadScenario(dir + "seed_push_sagittal.yaml");
  ASSERT_EQ(sagittal.pushes.size(), 1u);
  EXPECT_EQ(sagittal.pushes[0].step, 6);
  EXPECT_DOUBLE_EQ(sagittal.pushes[0].offset_s, 0.15);
  EXPECT_DOUBLE_EQ(sagittal.pushes[0].duration_s, 0.10);
  EXPECT_EQ(sagittal.pushes[0].force_n, Eigen::Vector2d(94, 0));
  const Scenario lateral = LoadScenario(dir + "seed_push_lateral.yaml");
  ASSERT_EQ(lateral.pushes.size(), 1u);
  EXPECT_EQ(lateral.pushes[0].force_n, Eigen::Vector2d(0, 78));
}

// Replaces the first occurrence of `from` in the good file by `to`.
std::string Broken(const std::string& from, const std::string& to) {
  std::string s = kGood;
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  s.replace(at, from.size(), to);
  return s;
}

struct BrokenCase {
  std::string yaml;
  std::string fragment;
};

TEST(Scenario, SwingLimitsAndVrpToleranceHaveDefaultsAndOverrides) {
  const std::string preset_only = R"(
robot: {preset: hrp4_tro2020}
walk: {start: [0, 0, 0], goal: [1, 0, 0], steps: 4}
timing: {duration_s: 4}
)";
  const Scenario d = ParseScenario(preset_only, "d.yaml");
  EXPECT_EQ(d.robot.preset, "hrp4_tro2020");
  EXPECT_EQ(d.robot.max_swing_speed_mps, 3.0);
  EXPECT_EQ(d.robot.max_swing_acceleration_mps2, 20.0);
  EXPECT_EQ(d.verdict.vrp_tolerance_m, 0.001);
  for (const char* key : {"max_swing_speed_mps: 2.5", "max_swing_acceleration_mps2: 12"}) {
    std::string yaml = preset_only;
    yaml.replace(yaml.find("{preset: hrp4_tro2020}"), 22,
                 std::string("{preset: hrp4_tro2020, ") + key + "}");
    yaml += "verdict: {vrp_tolerance_m: 0}\n";
    const Scenario s = ParseScenario(yaml, "s.yaml");
    EXPECT_EQ(s.robot.preset, "") << key;  // an override makes it custom
    EXPECT_EQ(s.verdict.vrp_tolerance_m, 0.0);
    EXPECT_EQ(s.robot.max_swing_speed_mps + s.robot.max_swing_acceleration_mps2,
              std::string(key).find("speed") != std::string::npos ? 22.5 : 15.0);
  }
}

TEST(Scenario, BrokenFilesNameFileKeyAndExpectation) {
  const BrokenCase cases[] = {
      {Broken("mass_kg: 40", "mass_kg: -40"), "b.yaml: robot.mass_kg: expected a number in [1, 500]"},
      {Broken("mass_kg: 40", "mass_kg: .nan"), "robot.mass_kg: expected"},
      {Broken("mass_kg: 40", "mass_kg: heavy"), "got 'heavy'"},
      {Broken("mass_kg: 40", "t_min_s: 0.7"), "robot.t_min_s: expected a value <= robot.t_max_s"},
      {Broken("preset: hrp4_seed", "preset: atlas"),
       "robot.preset: expected one of hrp4_seed|hrp4_tro2020, got 'atlas'"},
      {Broken("  preset: hrp4_seed\n", ""), "robot.preset: expected"},
      {Broken("mass_kg: 40", "mas_kg: 40"), "robot.mas_kg: expected one of the keys"},
      {Broken("description: test", "descripton: test"), "b.yaml: descripton: expected"},
      {Broken("steps: 9", "steps: 9.5"), "walk.steps: expected an integer"},
      {Broken("steps: 9", "steps: -1"), "walk.steps: expected an integer in [0"},
      {Broken("goal: [2, 0, 0]", "goal: [2, 0]"), "walk.goal: expected a list of 3"},
      {Broken("  goal: [2, 0, 0]\n", ""), "walk.goal: expected"},
      {Broken("step: 6", "step: 12"), "pushes[0].step: expected a footstep of the walk, in [2, 10]"},
      {Broken("step: 6", "step: 1"), "pushes[0].step: expected"},
      {Broken("duration_s: 0.1", "duration_s: 0"), "pushes[0].duration_s: expected"},
      {Broken("force_n: [94, 0]", "force_n: 94"), "pushes[0].force_n: expected a list of 2"},
      {Broken("force_n: [94, 0]", "force_n: [94, .inf]"), "pushes[0].force_n[1]: expected"},
      {Broken("    offset_s: 0.15\n", "    offset_s: 0.15\n    t_start_s: 1\n"),
       "pushes[0].step: expected exactly one of step"},
      {Broken("t_start_s: 1.0", "t_start_s: 9.0"), "pushes[1].t_start_s: expected a time before"},
      {Broken("pushes:\n", "pushes: 3\nx:\n"), "pushes: expected a list of pushes, got '3'"},
      {Broken("plant: physical", "plant: real"), "plant: expected one of ideal|physical"},
      {Broken("control_period_s: 0.01", "control_period_s: 0"),
       "timing.control_period_s: expected a number in (0, 0.1]"},
      {Broken("duration_s: 8", "duration_s: 8.005"), "timing.duration_s: expected a multiple"},
      {Broken("  duration_s: 8\n", ""), "timing.duration_s: expected"},
      {Broken("control_period_s: 0.01\n  duration_s: 8",
              "control_period_s: 0.001\n  duration_s: 3600"),
       "timing.duration_s: expected at most 1e6 control ticks"},
      {Broken("planner: {k_t: 0.01}", "planner: [1]"), "planner: expected a mapping"},
      {Broken("  dcm: {gain: 1.1}", "  dcn: {gain: 1.1}"), "controller.dcn: expected one of the keys"},
      {Broken("settle_time_s: 1.5", "settle_time_s: -1"), "verdict.settle_time_s: expected"},
      {Broken("settle_time_s: 1.5", "vrp_tolerance_m: -0.001"),
       "b.yaml: verdict.vrp_tolerance_m: expected a number in [0, 1], got -0.001"},
      {Broken("settle_time_s: 1.5", "vrp_tolerance_m: 2"), "verdict.vrp_tolerance_m: expected"},
      {Broken("settle_time_s: 1.5", "vrp_tolerance_m: .nan"), "verdict.vrp_tolerance_m: expected"},
      {Broken("mass_kg: 40", "max_swing_speed_mps: 0"),
       "b.yaml: robot.max_swing_speed_mps: expected a number in (0, 100], got 0"},
      {Broken("mass_kg: 40", "max_swing_speed_mps: 101"), "robot.max_swing_speed_mps: expected"},
      {Broken("mass_kg: 40", "max_swing_speed_mps: fast"), "robot.max_swing_speed_mps: expected"},
      {Broken("mass_kg: 40", "max_swing_acceleration_mps2: -5"),
       "b.yaml: robot.max_swing_acceleration_mps2: expected a number in (0, 1000], got -5"},
      {Broken("mass_kg: 40", "max_swing_acceleration_mps2: 1001"),
       "robot.max_swing_acceleration_mps2: expected"},
      {Broken("walk:", "walk: 3\nwalk2:"), "walk: expected a mapping, got '3'"},
      {Broken("robot:\n  preset: hrp4_seed\n  mass_kg: 40\n", ""), "robot: expected a mapping"},
      {"[1, 2]", "b.yaml: <document>: expected a mapping"},
      {"", "b.yaml: <document>: expected a mapping"},
      {"robot: {preset: hrp4_seed\n", "b.yaml: YAML syntax error at line"},
  };
  for (const BrokenCase& c : cases) {
    std::string msg = "(no error)";
    try {
      ParseScenario(c.yaml, "b.yaml");
    } catch (const InputError& e) {
      msg = e.what();
    }
    EXPECT_NE(msg.find(c.fragment), std::string::npos)
        << "expected '" << c.fragment << "' in: " << msg;
  }
}

TEST(Scenario, MissingFileIsAnInputError) {
  EXPECT_THROW(LoadScenario("/nonexistent/x.yaml"), InputError);
}

}  // namespace
}  // namespace steplab::scenario
