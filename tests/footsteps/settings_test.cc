#include <gtest/gtest.h>

#include <string>

#include "footsteps/planner_settings.h"
#include "footsteps/scenario_planning.h"
#include "scenario/input_error.h"
#include "scenario/scenario.h"
#include "scenario/yaml_reader.h"
#include "walk/robot.h"

namespace steplab::footsteps {
namespace {

PlannerSettings Parse(const std::string& yaml) {
  YAML::Node node = YAML::Load(yaml);
  scenario::YamlReader reader(node, "test.yaml", "planner");
  return ParsePlannerSettings(reader, walk::RobotPreset("hrp4_seed"));
}

std::string ParseError(const std::string& yaml) {
  try {
    Parse(yaml);
  } catch (const scenario::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PlannerSettings, DefaultsAreTheSeedsWithTheRobotsTimingAndWidth) {
  const PlannerSettings s = Parse("{}");
  EXPECT_EQ(s.k_t, 0.01);
  EXPECT_EQ(s.k_x, 1.0);
  EXPECT_EQ(s.t_min_s, 0.2);
  EXPECT_EQ(s.t_max_s, 0.65);
  EXPECT_EQ(s.ell_m, 0.2);
  EXPECT_EQ(s.cruise_speed_mps, 0.3);
  EXPECT_EQ(s.feedback_gain, 0.1);
  EXPECT_EQ(s.displacement_m, 0.1);
  EXPECT_EQ(s.sample_time_s, 0.01);
  EXPECT_EQ(s.timing, TimingMethod::kGreedy);
  EXPECT_EQ(s.first_swing_foot, walk::Foot::kRight);
}

TEST(PlannerSettings, OverridesAreRead) {
  const PlannerSettings s = Parse(
      "{k_t: 0.02, t_min: 0.3, t_max: 0.8, d_max: 0.35, theta_max: 0.3, cruise_speed: 0.25,"
      " first_swing_foot: left, timing: ceres}");
  EXPECT_EQ(s.k_t, 0.02);
  EXPECT_EQ(s.t_min_s, 0.3);
  EXPECT_EQ(s.t_max_s, 0.8);
  EXPECT_EQ(s.d_max_m, 0.35);
  EXPECT_EQ(s.theta_max_rad, 0.3);
  EXPECT_EQ(s.cruise_speed_mps, 0.25);
  EXPECT_EQ(s.first_swing_foot, walk::Foot::kLeft);
  EXPECT_EQ(s.timing, TimingMethod::kCeres);
}

TEST(PlannerSettings, BadValuesNameTheKey) {
  EXPECT_NE(ParseError("{k_t: -1}").find("k_t"), std::string::npos);
  EXPECT_NE(ParseError("{t_min: 0.7}").find("t_min < t_max"), std::string::npos)
      << ParseError("{t_min: 0.7}");
  EXPECT_NE(ParseError("{timing: newton}").find("timing"), std::string::npos);
  EXPECT_NE(ParseError("{bogus: 1}").find("bogus"), std::string::npos);
  EXPECT_NE(ParseError("{sample_time: 0.5}").find("sample_time"), std::string::npos);
  EXPECT_NE(ParseError("{theta_max: 4}").find("theta_max"), std::string::npos);
}

TEST(ScenarioPlanning, SeedNominalScenarioGivesTable3sSteps) {
  const scenario::Scenario sc = scenario::LoadScenario(std::string(STEPLAB_SOURCE_DIR) +
                                                       "/examples/scenarios/seed_nominal.yaml");
  const PlanResult r = PlanScenario(sc);
  ASSERT_EQ(r.plan.size(), 2 + sc.walk.steps);
  EXPECT_EQ(r.method, TimingMethod::kGreedy);
  const double length = r.plan.steps[6].position.x() - r.plan.steps[5].position.x();
  EXPECT_NEAR(length, 0.1708, 0.03 * 0.1708);
  EXPECT_NEAR(r.plan.steps[6].t_impact_s - r.plan.steps[5].t_impact_s, 0.5843, 0.03 * 0.5843);
  EXPECT_EQ(PlanScenario(sc, TimingMethod::kCeres).method, TimingMethod::kCeres);
}

TEST(ScenarioPlanning, BadPlannerKeyNamesTheFile) {
  const scenario::Scenario sc = scenario::ParseScenario(
      "robot: {preset: hrp4_seed}\nwalk: {start: [0, 0, 0], goal: [1, 0, 0], steps: 4}\n"
      "planner: {d_max: -1}\ntiming: {duration_s: 8.0}\n",
      "bad.yaml");
  try {
    PlanScenario(sc);
    FAIL();
  } catch (const scenario::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("d_max"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace steplab::footsteps
