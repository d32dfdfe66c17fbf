#include "dcm/dcm_settings.h"

#include <gtest/gtest.h>

#include "scenario/input_error.h"
#include "walk/robot.h"

namespace steplab::dcm {
namespace {

DcmSettings Parse(const std::string& yaml) {
  const YAML::Node node = YAML::Load(yaml);
  scenario::YamlReader reader(node, "test.yaml", "controller.dcm");
  return ParseDcmSettings(reader, walk::RobotPreset("hrp4_seed"));
}

TEST(DcmSettings, DefaultsAreTheSeeds) {
  const DcmSettings s = Parse("{}");
  EXPECT_EQ(s.gain, 1.1 * Eigen::Matrix2d::Identity());
  EXPECT_TRUE(s.adapt_steps);
  EXPECT_EQ(s.adapter.form, AdapterForm::kMeanZmp);
  EXPECT_EQ(s.adapter.weight_step, Eigen::Vector2d(100, 100));
  EXPECT_EQ(s.adapter.weight_offset, Eigen::Vector2d(500, 500));
  EXPECT_EQ(s.adapter.weight_timing, 0.01);
  EXPECT_EQ(s.adapter.kinematic_half_box_m, Eigen::Vector2d(0.5, 0.05));
  // Matched to IS-MPC by default: the robot's stance-frame box, reachable steps.
  EXPECT_EQ(s.adapter.kinematic_region, KinematicRegion::kStance);
  EXPECT_EQ(s.adapter.ell_m, 0.2);
  EXPECT_EQ(s.adapter.stance_box_m, Eigen::Vector2d(0.5, 0.05));
  EXPECT_TRUE(s.adapter.swing_reach);
  EXPECT_EQ(s.adapter.swing_limits.max_speed_mps, 3.0);
  EXPECT_EQ(s.adapter.swing_limits.max_acceleration_mps2, 20.0);
  EXPECT_EQ(s.adapter.t_min_s, 0.2);
  EXPECT_EQ(s.adapter.t_max_s, 0.65);
  EXPECT_EQ(s.replan.footstep_m, 0.01);
  EXPECT_EQ(s.replan.dcm_eos_m, 0.01);
  EXPECT_EQ(s.replan.impact_s, 0.01);
  EXPECT_EQ(s.later_steps, LaterSteps::kPlanner);
  EXPECT_EQ(s.feedforward, Feedforward::kZeroOrderHold);
  EXPECT_EQ(s.solver, "auto");
  EXPECT_TRUE(s.solver_options.empty());
}

TEST(DcmSettings, ReadsEveryKey) {
  const DcmSettings s = Parse(R"(
gain_matrix: [1.5, 0.1, 0.0, 1.2]
feedforward: continuous
step_adapter:
  enabled: false
  form: constant_zmp
  weights: [1, 2, 3, 4, 5]
  kinematic_region: nominal
  kinematic_box: [0.2, 0.03]
  swing_reach: false
  t_min: 0.3
  t_max: 0.7
replanning: {footstep_m: 0.02, dcm_eos_m: 0.03, impact_s: 0.04, later_steps: shift}
solver: dense
solver_options: {max_iter: 50, tol: 1e-9, mode: fast}
)");
  Eigen::Matrix2d k;
  k << 1.5, 0.1, 0.0, 1.2;
  EXPECT_EQ(s.gain, k);
  EXPECT_EQ(s.feedforward, Feedforward::kContinuous);
  EXPECT_FALSE(s.adapt_steps);
  EXPECT_EQ(s.adapter.form, AdapterForm::kConstantZmp);
  EXPECT_EQ(s.adapter.weight_step, Eigen::Vector2d(1, 2));
  EXPECT_EQ(s.adapter.weight_offset, Eigen::Vector2d(3, 4));
  EXPECT_EQ(s.adapter.weight_timing, 5);
  EXPECT_EQ(s.adapter.kinematic_region, KinematicRegion::kNominal);
  EXPECT_EQ(s.adapter.kinematic_half_box_m, Eigen::Vector2d(0.2, 0.03));
  EXPECT_FALSE(s.adapter.swing_reach);
  EXPECT_EQ(s.adapter.t_min_s, 0.3);
  EXPECT_EQ(s.adapter.t_max_s, 0.7);
  EXPECT_EQ(s.replan.footstep_m, 0.02);
  EXPECT_EQ(s.replan.dcm_eos_m, 0.03);
  EXPECT_EQ(s.replan.impact_s, 0.04);
  EXPECT_EQ(s.later_steps, LaterSteps::kShift);
  EXPECT_EQ(s.solver, "dense");
  EXPECT_EQ(std::get<int>(s.solver_options.at("max_iter")), 50);
  EXPECT_EQ(std::get<double>(s.solver_options.at("tol")), 1e-9);
  EXPECT_EQ(std::get<std::string>(s.solver_options.at("mode")), "fast");
}

TEST(DcmSettings, GainNeedsEveryEigenvalueRealPartAboveOne) {
  // Complex eigenvalues 1.1 ± 5i: the error dynamics ω(I − K) is stable.
  EXPECT_NO_THROW(Parse("gain_matrix: [1.1, 5, -5, 1.1]"));
  EXPECT_TRUE(CheckDcmGain((Eigen::Matrix2d() << 1.1, 5, -5, 1.1).finished()).empty());
  // Eigenvalues 0.9 and 1.3 (symmetric, positive definite, but not > I).
  EXPECT_FALSE(CheckDcmGain((Eigen::Matrix2d() << 1.1, 0.2, 0.2, 1.1).finished()).empty());
  EXPECT_THROW(Parse("gain_matrix: [1.1, 0.2, 0.2, 1.1]"), scenario::InputError);
}

TEST(DcmSettings, RejectsBadValuesNamingTheKey) {
  auto fails_with = [](const std::string& yaml, const std::string& key) {
    try {
      Parse(yaml);
      ADD_FAILURE() << "no error for " << yaml;
    } catch (const scenario::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  fails_with("gain: 1.0", "controller.dcm.gain");  // K > I: open at 1
  fails_with("gain: 0.5", "controller.dcm.gain");
  fails_with("gain_matrix: [0.5, 0, 0, 2]", "gain_matrix");
  fails_with("step_adapter: {weights: [100, 100, 500, 500, 0]}", "step_adapter.weights");
  fails_with("step_adapter: {kinematic_box: [-0.1, 0.05]}", "step_adapter.kinematic_box");
  fails_with("step_adapter: {t_min: 0.7}", "step_adapter.t_min");
  fails_with("step_adapter: {form: median}", "step_adapter.form");
  fails_with("step_adapter: {kinematic_region: box}", "step_adapter.kinematic_region");
  fails_with("step_adapter: {swing_reach: maybe}", "step_adapter.swing_reach");
  fails_with("replanning: {impact_s: -0.01}", "replanning.impact_s");
  fails_with("replanning: {later_steps: never}", "replanning.later_steps");
  fails_with("feedforward: exact", "controller.dcm.feedforward");
  fails_with("gains: 1.1", "controller.dcm.gains");  // unknown key
  fails_with("step_adapter: {enable: true}", "step_adapter.enable");
  fails_with("solver_options: [1, 2]", "controller.dcm.solver_options");
}

}  // namespace
}  // namespace steplab::dcm
