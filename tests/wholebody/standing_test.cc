// Standing balance under the whole-body QP alone (issue #19): no walking
// controller; the ZMP command, at 100 Hz, is the plain DCM feedback
// z = ξ + (k/η)(ξ − ξ*) to the feet's midpoint ξ* (k = 3: a ZMP held at the
// midpoint would let the LIP diverge, as it must); the walking posture; 5 s
// of MuJoCo physics at 1 kHz with MuJoCo's own contacts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "humanoid/humanoid_model.h"
#include "humanoid/mujoco_plant.h"
#include "wholebody/wholebody_walker.h"

namespace steplab::wholebody {
namespace {

walk::FootstepPlan StandingPlan() {
  walk::FootstepPlan plan;
  walk::Footstep left, right;
  left.position = {0.0, 0.1};
  right.position = {0.0, -0.1};
  right.foot = walk::Foot::kRight;
  plan.steps = {right, left};
  return plan;
}

TEST(WholeBodyStanding, StandsFiveSecondsOnMujocoContacts) {
  const humanoid::HumanoidModel model;
  humanoid::MujocoPlant plant(model);
  const walk::FootstepPlan plan = StandingPlan();
  plant.Reset(0.0, plan.steps[1], plan.steps[0]);
  const walk::RobotParams lip = model.LipParams(walk::RobotPreset("hrp4_seed"));
  WholeBodyWalker walker(model, lip, WalkerSettings(), WholeBodyQpSettings(), "auto");
  walker.Reset(plant);
  control::ControlCommand command;
  command.zmp = Eigen::Vector2d::Zero();
  int failures = 0;
  double max_tilt = 0, max_com_error = 0, min_force = 1e9;
  for (int k = 0; k < 5000; ++k) {
    if (k % 10 == 0) {
      const double eta = lip.eta();
      const Eigen::Vector2d dcm = plant.com().head<2>() + plant.com_velocity().head<2>() / eta;
      command.zmp = dcm + (3.0 / eta) * dcm;
      walker.SetCommand(plant, command, plan);
    }
    const humanoid::ContactReading contacts = plant.ReadContacts();
    ASSERT_FALSE(contacts.non_foot_contact) << "t = " << plant.t_s();
    const PhysicsTick tick = walker.Tick(plant, plan, contacts);
    EXPECT_EQ(tick.contacts, ContactSet::kBoth);
    if (!model::IsSuccess(tick.status)) ++failures;
    plant.Step(walker.torques(), Eigen::Vector2d::Zero());
    max_tilt = std::max(max_tilt, plant.torso_tilt_rad());
    if (k > 500) {
      max_com_error = std::max(max_com_error, plant.com().head<2>().norm());
      min_force = std::min(min_force, contacts.normal_force_n[0] + contacts.normal_force_n[1]);
    }
  }
  EXPECT_EQ(failures, 0);
  EXPECT_LT(max_tilt, 2 * M_PI / 180);
  EXPECT_LT(max_com_error, 0.01);  // the CoM stays over the feet's midpoint [m]
  EXPECT_NEAR(plant.com().z(), lip.com_height_m, 0.01);
  EXPECT_LT(plant.com_velocity().norm(), 0.01);
  EXPECT_GT(min_force, 0.9 * model.total_mass_kg() * 9.81);  // the feet carry the robot
  std::printf("max tilt %.4f deg, max |c_xy| %.4f m, c_z %.4f m\n", max_tilt * 180 / M_PI,
              max_com_error, plant.com().z());
}

}  // namespace
}  // namespace steplab::wholebody
