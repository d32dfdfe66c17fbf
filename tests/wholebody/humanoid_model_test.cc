// The humanoid model against the hrp4_seed preset (issue #19: 1 %), and the
// model's errors on bad files.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "humanoid/humanoid_model.h"
#include "humanoid/mujoco_plant.h"
#include "scenario/input_error.h"
#include "walk/robot.h"

namespace steplab::humanoid {
namespace {

TEST(HumanoidModel, MatchesTheSeedPresetWithinOnePercent) {
  const HumanoidModel model;
  const walk::RobotParams preset = walk::RobotPreset("hrp4_seed");
  EXPECT_NEAR(model.total_mass_kg(), preset.mass_kg, 0.01 * preset.mass_kg);
  EXPECT_NEAR(model.walking_com_height_m(), preset.com_height_m, 0.01 * preset.com_height_m);
  // Feet at least the ZMP box, and the hips at the nominal foot distance.
  EXPECT_GE(model.sole_size_m().x(), 0.99 * preset.d_zx_m);
  EXPECT_GE(model.sole_size_m().y(), 0.99 * preset.d_zy_m);
  EXPECT_NEAR(model.walking_foot_distance_m(), preset.ell_m, 0.01 * preset.ell_m);
  EXPECT_EQ(model.nv(), 18);  // floating base and two 6-DoF legs
  EXPECT_EQ(model.nu(), 12);
  EXPECT_EQ(model.timestep_s(), 0.001);
}

TEST(HumanoidModel, LipParametersComeFromTheModel) {
  const HumanoidModel model;
  const walk::RobotParams p = model.LipParams(walk::RobotPreset("hrp4_seed"));
  EXPECT_EQ(p.mass_kg, model.total_mass_kg());
  EXPECT_EQ(p.com_height_m, model.walking_com_height_m());
  EXPECT_EQ(p.d_zx_m, 0.08);  // the controller's ZMP box stays the preset's
  walk::RobotParams big = walk::RobotPreset("hrp4_seed");
  big.d_zx_m = 0.5;  // larger than the sole
  EXPECT_THROW(model.LipParams(big), std::invalid_argument);
}

TEST(HumanoidModel, TheWalkingPostureStandsOnTheFeetWhereReset) {
  const HumanoidModel model;
  MujocoPlant plant(model);
  walk::Footstep left, right;
  left.position = {3.0, 1.1};
  right.position = {3.0, 0.9};
  left.yaw_rad = right.yaw_rad = 0.5;
  right.foot = walk::Foot::kRight;
  // Turned by 0.5 rad, the hips' line turns too: put the feet across it.
  left.position = Eigen::Vector2d(3.0, 1.0) + 0.1 * Eigen::Vector2d(-std::sin(0.5), std::cos(0.5));
  right.position = Eigen::Vector2d(3.0, 1.0) - 0.1 * Eigen::Vector2d(-std::sin(0.5), std::cos(0.5));
  plant.Reset(2.0, left, right);
  EXPECT_EQ(plant.t_s(), 2.0);
  const FootPose l = plant.foot_pose(walk::Foot::kLeft), r = plant.foot_pose(walk::Foot::kRight);
  EXPECT_NEAR((l.position.head<2>() - left.position).norm(), 0, 1e-9);
  EXPECT_NEAR((r.position.head<2>() - right.position).norm(), 0, 1e-9);
  EXPECT_NEAR(l.position.z(), 0, 1e-9);
  EXPECT_NEAR(l.yaw_rad(), 0.5, 1e-9);
  EXPECT_NEAR(plant.com().z(), model.walking_com_height_m(), 1e-9);
  EXPECT_LT(plant.torso_tilt_rad(), 1e-9);
}

TEST(HumanoidModel, BadFilesAreInputErrorsNamingTheFile) {
  EXPECT_THROW(HumanoidModel("/nonexistent/robot.xml"), scenario::InputError);
  const std::string path = testing::TempDir() + "bad_model.xml";
  std::ofstream(path) << "<mujoco><worldbody><body name='x'></body></worldbody>";
  try {
    HumanoidModel m(path);
    FAIL() << "loaded a broken file";
  } catch (const scenario::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  const std::string other = testing::TempDir() + "other_model.xml";
  std::ofstream(other) << "<mujoco><worldbody><geom name='floor' type='plane' size='1 1 1'/>"
                          "</worldbody></mujoco>";
  try {
    HumanoidModel m(other);
    FAIL() << "loaded a model without a pelvis";
  } catch (const scenario::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pelvis"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace steplab::humanoid
