#include "sim/plant.h"

#include <gtest/gtest.h>

#include <cmath>

#include "lip/dcm.h"
#include "walk/robot.h"

namespace steplab::sim {
namespace {

walk::ConvexPolygon Square(double cx, double cy, double side) {
  walk::Footstep s;
  s.position = {cx, cy};
  return walk::FootRectangle(s, side, side);
}

ControlCommand Command(Eigen::Vector2d zmp, Eigen::Vector2d velocity = Eigen::Vector2d::Zero()) {
  ControlCommand c;
  c.zmp = zmp;
  c.zmp_velocity = velocity;
  return c;
}

const walk::RobotParams kRobot = walk::RobotPreset("hrp4_seed");

TEST(LipPlant, RestsWithZmpUnderTheCom) {
  LipPlant plant(kRobot, PlantMode::kIdeal, 0.01, {});
  plant.Reset(0.0, {0.1, 0.2}, {0, 0}, {0.1, 0.2});
  for (int k = 0; k < 100; ++k) plant.Step(Command({0.1, 0.2}), Square(0.1, 0.2, 0.08));
  EXPECT_NEAR(plant.state().t_s, 1.0, 1e-12);
  EXPECT_LT((plant.state().com - Eigen::Vector2d(0.1, 0.2)).norm(), 1e-15);
  EXPECT_LT(plant.state().com_velocity.norm(), 1e-15);
}

TEST(LipPlant, OneTickIsTheExactDiscretisation) {
  LipPlant plant(kRobot, PlantMode::kIdeal, 0.01, {});
  plant.Reset(0.0, {0.0, 0.05}, {0.3, -0.1}, {0.01, 0.0});
  plant.Step(Command({0.02, -0.01}, {0.5, 0.2}), Square(0, 0, 1.0));
  const lip::ZmpVelocityLip d = lip::DiscretizeZmpVelocity(kRobot.eta(), 0.01);
  const Eigen::Vector3d x = d.A * Eigen::Vector3d(0.0, 0.3, 0.02) + d.B * 0.5;
  const Eigen::Vector3d y = d.A * Eigen::Vector3d(0.05, -0.1, -0.01) + d.B * 0.2;
  EXPECT_NEAR(plant.state().com.x(), x(0), 1e-15);
  EXPECT_NEAR(plant.state().com_velocity.x(), x(1), 1e-15);
  EXPECT_NEAR(plant.state().zmp.x(), x(2), 1e-15);
  EXPECT_NEAR(plant.state().com.y(), y(0), 1e-15);
  EXPECT_NEAR(plant.state().zmp.y(), y(2), 1e-15);
}

// The seed's sagittal push (94 N, 0.10 s), here starting inside a tick: the
// DCM moves by f(e^{ηT} − 1)/(mη²) against the same run without the push.
TEST(LipPlant, PushShiftsTheDcmByTheClosedFormJump) {
  const lip::TimedPush push{0.155, 0.255, {94.0, -30.0}};
  LipPlant pushed(kRobot, PlantMode::kIdeal, 0.01, lip::PushSchedule({push}));
  LipPlant free(kRobot, PlantMode::kIdeal, 0.01, {});
  for (LipPlant* p : {&pushed, &free}) p->Reset(0.0, {0, 0}, {0.2, 0}, {0, 0});
  double mean_force_sum = 0;
  Eigen::Vector2d xi_pushed, xi_free;
  for (int k = 0; k < 40; ++k) {
    const ControlCommand c = Command({0.001 * k, 0.0}, {0.1, 0.0});
    mean_force_sum += pushed.Step(c, Square(0, 0, 1)).mean_push_force_n.x() * 0.01;
    free.Step(c, Square(0, 0, 1));
    if (k == 25) {  // t = 0.26 s: 5 ms after the push ended
      xi_pushed = pushed.state().dcm;
      xi_free = free.state().dcm;
    }
  }
  EXPECT_NEAR(mean_force_sum, 94.0 * 0.1, 1e-9);  // the logged impulse
  const double eta = kRobot.eta();
  const Eigen::Vector2d jump =
      lip::DcmJumpOfPush(Eigen::Vector2d(94.0, -30.0), kRobot.mass_kg, eta, 0.1) *
      std::exp(eta * 0.005);
  EXPECT_NEAR((xi_pushed - xi_free).x(), jump.x(), 1e-12);
  EXPECT_NEAR((xi_pushed - xi_free).y(), jump.y(), 1e-12);
}

TEST(LipPlant, IdealAppliesTheCommandPhysicalProjectsIt) {
  const walk::ConvexPolygon foot = Square(0, 0, 0.08);  // |x|, |y| ≤ 0.04
  const ControlCommand outside = Command({0.10, 0.0}, {-3.0, 0.0});  // 0.10 → 0.07 over a tick
  LipPlant ideal(kRobot, PlantMode::kIdeal, 0.01, {});
  LipPlant physical(kRobot, PlantMode::kPhysical, 0.01, {});
  const TickResult ti = ideal.Step(outside, foot);
  const TickResult tp = physical.Step(outside, foot);
  EXPECT_NEAR(ti.zmp_violation_m, 0.06, 1e-15);  // the farther end of the segment
  EXPECT_NEAR(tp.zmp_violation_m, 0.06, 1e-15);
  EXPECT_EQ(ti.zmp_begin, Eigen::Vector2d(0.10, 0.0));
  EXPECT_NEAR(ti.zmp_end.x(), 0.07, 1e-15);
  EXPECT_EQ(tp.zmp_begin, Eigen::Vector2d(0.04, 0.0));
  EXPECT_EQ(tp.zmp_end, Eigen::Vector2d(0.04, 0.0));
  EXPECT_EQ(physical.state().zmp, Eigen::Vector2d(0.04, 0.0));

  // Inside to outside: the end is projected, the ZMP moves linearly between.
  LipPlant p2(kRobot, PlantMode::kPhysical, 0.01, {});
  const TickResult t2 = p2.Step(Command({0.0, 0.0}, {0.0, 6.0}), foot);  // y: 0 → 0.06
  EXPECT_EQ(t2.zmp_begin, Eigen::Vector2d(0, 0));
  EXPECT_NEAR(t2.zmp_end.y(), 0.04, 1e-15);
  EXPECT_NEAR(t2.zmp_violation_m, 0.02, 1e-15);
  const lip::ZmpVelocityLip d = lip::DiscretizeZmpVelocity(kRobot.eta(), 0.01);
  const Eigen::Vector3d y = d.A * Eigen::Vector3d(0, 0, 0) + d.B * 4.0;  // 0.04 / 0.01 s
  EXPECT_NEAR(p2.state().com.y(), y(0), 1e-15);
}

TEST(LipPlant, RejectsBadSettings) {
  EXPECT_THROW(LipPlant(kRobot, PlantMode::kIdeal, 0.0, {}), std::invalid_argument);
  walk::RobotParams bad = kRobot;
  bad.mass_kg = -1;
  EXPECT_THROW(LipPlant(bad, PlantMode::kIdeal, 0.01, {}), std::invalid_argument);
}

}  // namespace
}  // namespace steplab::sim
