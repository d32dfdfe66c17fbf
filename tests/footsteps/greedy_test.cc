#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "footsteps/greedy_search.h"
#include "footsteps/plan_metrics.h"
#include "footsteps/planner.h"
#include "scenario/input_error.h"
#include "walk/robot.h"

namespace steplab::footsteps {
namespace {

PlannerSettings Seed() { return DefaultPlannerSettings(walk::RobotPreset("hrp4_seed")); }

WalkRequest SeedWalk() {
  WalkRequest w;
  w.goal = {2.0, 0.0};
  w.num_steps = 9;  // Table 3's footsteps 2..10
  return w;
}

WalkRequest TurningWalk() {
  WalkRequest w;
  w.goal = {1.5, 0.8};
  return w;
}

// Every constraint of seed Eq. 3 on every planned step, and the convention.
void ExpectValidPlan(const PlanResult& r, const PlannerSettings& s) {
  const ConstraintViolation v = PlanViolation(r.plan, s, r.first_planned);
  EXPECT_LE(v.duration_s, 1e-9);
  EXPECT_LE(v.distance_m, 1e-9);
  EXPECT_LE(v.angle_rad, 1e-9);
  EXPECT_LE(r.violation.Largest(), 1e-9);
  for (int j = 1; j < r.plan.size(); ++j) {
    EXPECT_NE(r.plan.steps[j].foot, r.plan.steps[j - 1].foot) << "feet alternate at " << j;
    EXPECT_GE(r.plan.steps[j].t_impact_s, r.plan.steps[j - 1].t_impact_s);
  }
  EXPECT_NEAR(r.cost, PlanCost(r.plan, s, r.first_planned), 1e-12);
}

TEST(GreedyPlanner, SeedWalkMatchesTable3) {
  FootstepPlanner planner(Seed());
  const PlanResult r = planner.Plan(SeedWalk(), TimingMethod::kGreedy);
  ASSERT_EQ(r.plan.size(), 11);
  ExpectValidPlan(r, planner.settings());
  // Starts in double support with both feet at the origin, y = ±ℓ/2.
  EXPECT_EQ(r.plan.steps[0].foot, walk::Foot::kRight);
  EXPECT_EQ(r.plan.steps[1].foot, walk::Foot::kLeft);
  EXPECT_DOUBLE_EQ(r.plan.steps[0].t_impact_s, 0.0);
  // steps[1] "lands" initial_double_support after the start (walk opens in DS).
  EXPECT_DOUBLE_EQ(r.plan.steps[1].t_impact_s, Seed().initial_double_support_s);
  // Table 3 (formulations.md §0: times in 10 ms): steady steps (footsteps
  // 3..10) are (1.6141 − 0.2481)/8 = 0.1708 m long on average and last 0.59,
  // 0.59, 0.59, 0.58, 0.58, 0.58, 0.58 s (the 404 → 578 typo excluded), y = ±0.1.
  const double table_length_m = (1.6141 - 0.2481) / 8.0;
  const double table_duration_s = (3 * 0.59 + 4 * 0.58) / 7.0;
  for (int j = 3; j < r.plan.size(); ++j) {
    const auto& a = r.plan.steps[j - 1];
    const auto& b = r.plan.steps[j];
    const double length = b.position.x() - a.position.x();
    const double duration = b.t_impact_s - a.t_impact_s;
    EXPECT_NEAR(length, table_length_m, 0.03 * table_length_m) << "step " << j;
    EXPECT_NEAR(duration, table_duration_s, 0.03 * table_duration_s) << "step " << j;
    EXPECT_NEAR(std::abs(b.position.y()), 0.1, 1e-9);
    EXPECT_NEAR(b.yaw_rad, 0.0, 1e-12);
  }
  // Δt* = (K_t / (K_x v²))^(1/4) = 0.577 s rounded to the 10 ms samples.
  EXPECT_NEAR(r.plan.steps[5].t_impact_s - r.plan.steps[4].t_impact_s, 0.58, 1e-9);
  EXPECT_FALSE(r.reached_goal);
}

TEST(GreedyPlanner, WalksToTheGoalAndClosesTheFeetSideBySide) {
  FootstepPlanner planner(Seed());
  WalkRequest w;
  w.goal = {1.0, 0.0};
  const PlanResult r = planner.Plan(w, TimingMethod::kGreedy);
  ExpectValidPlan(r, planner.settings());
  ASSERT_TRUE(r.reached_goal);
  const auto& last = r.plan.steps[r.plan.size() - 1];
  const auto& second = r.plan.steps[r.plan.size() - 2];
  EXPECT_NEAR(0.5 * (last.position + second.position).x(), 1.0, 1e-3);
  EXPECT_NEAR((last.position - second.position).norm(), 0.2, 1e-6);
  EXPECT_NEAR(last.position.x(), second.position.x(), 1e-9);
}

TEST(GreedyPlanner, TurningWalkFeetFollowTheUnicycleHeading) {
  FootstepPlanner planner(Seed());
  const PlanResult r = planner.Plan(TurningWalk(), TimingMethod::kGreedy);
  ExpectValidPlan(r, planner.settings());
  ASSERT_TRUE(r.reached_goal);
  // Heading of the displaced point's straight run (unicycle_trajectory.h).
  const Eigen::Vector2d goal(1.5, 0.8);
  const Eigen::Vector2d run = goal + 0.1 * goal.normalized() - Eigen::Vector2d(0.1, 0);
  const double heading = std::atan2(run.y(), run.x());
  for (int j = 2; j < r.plan.size(); ++j) {
    const auto& f = r.plan.steps[j];
    // Each foot is ±ℓ/2 across its own yaw from the unicycle at its time.
    const Eigen::Vector3d q = planner.trajectory().PoseAt(f.t_impact_s);
    const double side = f.foot == walk::Foot::kLeft ? 0.1 : -0.1;
    EXPECT_NEAR(f.position.x(), q.x() - side * std::sin(q.z()), 1e-9);
    EXPECT_NEAR(f.position.y(), q.y() + side * std::cos(q.z()), 1e-9);
    EXPECT_NEAR(f.yaw_rad, q.z(), 1e-12);
  }
  // The yaw turns from 0 towards the goal direction, monotonically.
  for (int j = 3; j < r.plan.size(); ++j) {
    EXPECT_GE(r.plan.steps[j].yaw_rad, r.plan.steps[j - 1].yaw_rad - 1e-12);
  }
  EXPECT_NEAR(r.plan.steps.back().yaw_rad, heading, 0.01);
  // The first step turns as much as θ_max allows, and no more.
  EXPECT_GT(r.plan.steps[2].yaw_rad, 0.5 * planner.settings().theta_max_rad);
}

TEST(GreedyPlanner, TiesTakeTheEarliestSample) {
  // With K_x tiny the cost decreases with Δt: the longest step wins; with K_t
  // tiny it increases with Δt: the shortest wins.
  PlannerSettings s = Seed();
  s.k_x = 1e-12;
  FootstepPlanner slow(s);
  const PlanResult r1 = slow.Plan(SeedWalk(), TimingMethod::kGreedy);
  EXPECT_NEAR(r1.plan.steps[2].t_impact_s - r1.plan.steps[1].t_impact_s, s.t_max_s, 1e-9);
  s = Seed();
  s.k_t = 1e-12;
  FootstepPlanner fast(s);
  const PlanResult r2 = fast.Plan(SeedWalk(), TimingMethod::kGreedy);
  EXPECT_NEAR(r2.plan.steps[2].t_impact_s - r2.plan.steps[1].t_impact_s, s.t_min_s, 1e-9);
}

TEST(GreedyPlanner, ReplanningAnUnchangedPlanReproducesIt) {
  FootstepPlanner planner(Seed());
  const PlanResult full = planner.Plan(SeedWalk(), TimingMethod::kGreedy);
  for (int kept : {1, 2, 5, 9}) {
    const PlanResult re = planner.Replan(full.plan, kept, SeedWalk());
    ASSERT_EQ(re.plan.size(), full.plan.size()) << kept;
    EXPECT_EQ(re.first_planned, kept + 1);
    for (int j = 0; j < full.plan.size(); ++j) {
      EXPECT_NEAR((re.plan.steps[j].position - full.plan.steps[j].position).norm(), 0.0, 1e-6)
          << "kept " << kept << " step " << j;
      EXPECT_NEAR(re.plan.steps[j].t_impact_s, full.plan.steps[j].t_impact_s, 1e-9);
    }
  }
}

TEST(GreedyPlanner, ReplanningAfterAnAdaptedStepKeepsTheExecutedStepsAndStaysContinuous) {
  FootstepPlanner planner(Seed());
  const PlannerSettings& s = planner.settings();
  for (const WalkRequest& walk : {SeedWalk(), TurningWalk()}) {
    const PlanResult full = planner.Plan(walk, TimingMethod::kGreedy);
    // A step adapter moved footstep 6 forward and sideways and landed it early.
    walk::FootstepPlan adapted = full.plan;
    adapted.steps[6].position += Eigen::Vector2d(0.05, -0.03);
    adapted.steps[6].t_impact_s -= 0.08;
    const PlanResult re = planner.Replan(adapted, 6, walk);
    ASSERT_GT(re.plan.size(), 7);
    for (int j = 0; j <= 6; ++j) {
      EXPECT_EQ(re.plan.steps[j].position, adapted.steps[j].position) << j;
      EXPECT_EQ(re.plan.steps[j].t_impact_s, adapted.steps[j].t_impact_s) << j;
      EXPECT_EQ(re.plan.steps[j].foot, adapted.steps[j].foot) << j;
    }
    ExpectValidPlan(re, s);
    // Continuity: the first new step is an ordinary step from the adapted one.
    const auto& a = re.plan.steps[6];
    const auto& b = re.plan.steps[7];
    EXPECT_NE(a.foot, b.foot);
    EXPECT_NEAR((b.position - a.position).norm(),
                (full.plan.steps[7].position - full.plan.steps[6].position).norm(), 0.06);
    EXPECT_NEAR(b.t_impact_s - a.t_impact_s,
                full.plan.steps[7].t_impact_s - full.plan.steps[6].t_impact_s, 0.05);
    if (walk.num_steps > 0) {
      EXPECT_EQ(re.plan.size(), 2 + walk.num_steps);
    }
  }
}

TEST(GreedyPlanner, ReplanRejectsABadIndex) {
  FootstepPlanner planner(Seed());
  const PlanResult full = planner.Plan(SeedWalk(), TimingMethod::kGreedy);
  EXPECT_THROW(planner.Replan(full.plan, 0, SeedWalk()), std::invalid_argument);
  EXPECT_THROW(planner.Replan(full.plan, full.plan.size(), SeedWalk()), std::invalid_argument);
}

std::string PlanError(const PlannerSettings& s, const WalkRequest& w) {
  try {
    FootstepPlanner planner(s);
    planner.Plan(w, TimingMethod::kGreedy);
  } catch (const scenario::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(GreedyPlanner, InfeasibleSettingsNameTheViolatedConstraint) {
  PlannerSettings s = Seed();
  s.d_max_m = 0.05;  // less than ℓ: no foot can be placed
  EXPECT_NE(PlanError(s, SeedWalk()).find("no sample satisfies d_max = 0.05 m from step 1"),
            std::string::npos)
      << PlanError(s, SeedWalk());
  s = Seed();
  s.theta_max_rad = 0.05;  // the turning walk turns faster than that
  const std::string turn = PlanError(s, TurningWalk());
  EXPECT_NE(turn.find("no sample satisfies theta_max = 0.05 rad from step 1"), std::string::npos)
      << turn;
  // Feasible at first, then not: a goal behind the robot. The body turns
  // slowly at first (ω ∝ sin of the heading error), fastest at 90°.
  s = Seed();
  s.theta_max_rad = 0.3;
  WalkRequest behind;
  behind.goal = {-1.0, 0.3};
  const std::string later = PlanError(s, behind);
  EXPECT_NE(later.find("no sample satisfies theta_max = 0.3 rad from step "), std::string::npos)
      << later;
  EXPECT_EQ(later.find("from step 1 "), std::string::npos) << later;
}

TEST(GreedyPlanner, SettingsOutOfRangeAreInputErrors) {
  PlannerSettings s = Seed();
  s.t_min_s = 0.7;  // above t_max
  EXPECT_THROW(FootstepPlanner{s}, scenario::InputError);
  s = Seed();
  s.k_t = -1;
  EXPECT_THROW(FootstepPlanner{s}, scenario::InputError);
  s = Seed();
  s.sample_time_s = 0.3;  // above t_min
  EXPECT_THROW(FootstepPlanner{s}, scenario::InputError);
  try {
    s = Seed();
    s.t_max_s = 0.1;
    FootstepPlanner p(s);
    FAIL();
  } catch (const scenario::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t_min < t_max"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace steplab::footsteps

namespace steplab::footsteps {
namespace {

TEST(GreedyPlanner, ReplanningWithNothingLeftKeepsThePlan) {
  FootstepPlanner planner(Seed());
  const PlanResult full = planner.Plan(SeedWalk(), TimingMethod::kGreedy);
  const PlanResult re =
      planner.Replan(full.plan, full.plan.size() - 1, SeedWalk(), TimingMethod::kCeres);
  ASSERT_EQ(re.plan.size(), full.plan.size());
  EXPECT_EQ(re.first_planned, full.plan.size());
  EXPECT_EQ(re.cost, 0.0);
  for (int j = 0; j < full.plan.size(); ++j) {
    EXPECT_EQ(re.plan.steps[j].position, full.plan.steps[j].position);
  }
}

}  // namespace
}  // namespace steplab::footsteps
