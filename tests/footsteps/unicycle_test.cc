#include <gtest/gtest.h>

#include <cmath>

#include "footsteps/planner_settings.h"
#include "footsteps/unicycle_trajectory.h"
#include "scenario/input_error.h"
#include "walk/robot.h"

namespace steplab::footsteps {
namespace {

PlannerSettings Seed() { return DefaultPlannerSettings(walk::RobotPreset("hrp4_seed")); }

TEST(UnicycleTrajectory, StraightWalkCruisesAtTheReferenceSpeedAndStopsAtTheGoal) {
  const PlannerSettings s = Seed();
  const auto traj = UnicycleTrajectory::Simulate({0, 0}, 0.0, 1.5, {2.0, 0.0}, s, 1.0);
  EXPECT_DOUBLE_EQ(traj.time(0), 1.5);
  // Reference length 2.0 m at 0.3 m/s: arrival at 6.67 s → sample 667.
  EXPECT_EQ(traj.arrival_index(), 667);
  for (int k = 1; k < traj.arrival_index() - 1; k += 50) {
    EXPECT_NEAR(traj.rate(k).x(), s.cruise_speed_mps, 1e-9) << k;
    EXPECT_NEAR(traj.pose(k).y(), 0.0, 1e-12);
    EXPECT_NEAR(traj.pose(k).z(), 0.0, 1e-12);
  }
  const Eigen::Vector3d end = traj.pose(traj.num_samples() - 1);
  EXPECT_NEAR(end.x(), 2.0, 1e-4);                            // RK4 across the reference's stop
  EXPECT_GE(traj.num_samples() - traj.arrival_index(), 100);  // 1 s of padding
  EXPECT_EQ(traj.rate(traj.num_samples() - 1).norm(), 0.0);
}

TEST(UnicycleTrajectory, TurnsTowardsAnOffAxisGoalAndEndsNearIt) {
  const PlannerSettings s = Seed();
  const Eigen::Vector2d goal(1.5, 0.8);
  const auto traj = UnicycleTrajectory::Simulate({0, 0}, 0.0, 0.0, goal, s, 1.0);
  const Eigen::Vector3d end = traj.pose(traj.arrival_index());
  // The displaced point runs straight from p(0) = (d, 0) to goal + d·u; the
  // body ends heading along that segment, its centre within d·|Δheading| of
  // the goal.
  const Eigen::Vector2d u = goal.normalized();
  const Eigen::Vector2d segment = goal + s.displacement_m * u - Eigen::Vector2d(0.1, 0);
  const double heading = std::atan2(segment.y(), segment.x());
  EXPECT_NEAR(end.z(), heading, 0.01);
  EXPECT_LT((end.head<2>() - goal).norm(), 0.005);
  // The turn happens early: after 2 s the heading is within 1 % of u.
  EXPECT_NEAR(traj.pose(200).z(), heading, 0.01 * heading);
}

TEST(UnicycleTrajectory, HermiteInterpolationIsExactAtSamplesAndC1) {
  const PlannerSettings s = Seed();
  const auto traj = UnicycleTrajectory::Simulate({0.2, -0.3}, 0.3, 0.0, {1.0, 1.0}, s, 1.0);
  for (int k : {0, 1, 17, 123, traj.arrival_index()}) {
    EXPECT_NEAR((traj.PoseAt(traj.time(k)) - traj.pose(k)).norm(), 0.0, 1e-12) << k;
  }
  // Derivative from the interpolant (finite difference) matches the sampled
  // rate at interior samples, from both sides.
  const double h = 1e-7;
  for (int k : {5, 60, 150}) {
    const double t = traj.time(k);
    const Eigen::Vector3d left = (traj.PoseAt(t) - traj.PoseAt(t - h)) / h;
    const Eigen::Vector3d right = (traj.PoseAt(t + h) - traj.PoseAt(t)) / h;
    EXPECT_NEAR((left - traj.rate(k)).norm(), 0.0, 1e-5) << k;
    EXPECT_NEAR((right - traj.rate(k)).norm(), 0.0, 1e-5) << k;
  }
  // Mid-interval, the interpolant is close to the dynamics (sampled finely).
  const Eigen::Vector3d mid = traj.PoseAt(traj.time(40) + 0.5 * s.sample_time_s);
  EXPECT_NEAR((mid - 0.5 * (traj.pose(40) + traj.pose(41))).norm(), 0.0, 1e-3);
}

TEST(UnicycleTrajectory, FootPlacementIsSeedEquationOne) {
  const double pose[3] = {1.0, 2.0, M_PI / 2};
  double left[3], right[3];
  FootFromPose(pose, true, 0.2, left);
  FootFromPose(pose, false, 0.2, right);
  EXPECT_NEAR(left[0], 0.9, 1e-15);
  EXPECT_NEAR(left[1], 2.0, 1e-15);
  EXPECT_NEAR(right[0], 1.1, 1e-15);
  EXPECT_NEAR(right[1], 2.0, 1e-15);
  EXPECT_EQ(left[2], pose[2]);
}

TEST(UnicycleTrajectory, GoalAtTheStartIsAnInputError) {
  EXPECT_THROW(UnicycleTrajectory::Simulate({1, 1}, 0.0, 0.0, {1.0, 1.0}, Seed(), 1.0),
               scenario::InputError);
}

}  // namespace
}  // namespace steplab::footsteps
