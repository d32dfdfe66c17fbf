#include <gtest/gtest.h>

#include <string>

#include "footsteps/planner_settings.h"
#include "scenario/input_error.h"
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

}  // namespace
}  // namespace steplab::footsteps
