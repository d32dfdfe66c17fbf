#include "sim/simulation.h"

#include <gtest/gtest.h>

#include "capture_point_controller.h"
#include "sim/plan_comparison.h"
#include "sim/solve_stats.h"
#include "walk/robot.h"

namespace steplab::sim {
namespace {

using testing::CapturePointController;
using testing::StandingPlan;

const walk::RobotParams kSeed = walk::RobotPreset("hrp4_seed");

SimulationConfig Config(int ticks, std::vector<lip::TimedPush> pushes,
                        scenario::PlantMode mode = scenario::PlantMode::kPhysical) {
  SimulationConfig c;
  c.robot = kSeed;
  c.plant = mode;
  c.control_period_s = 0.01;
  c.ticks = ticks;
  c.pushes = std::move(pushes);
  return c;
}

TEST(Simulate, StandingRobotRecoversFromASmallPush) {
  CapturePointController controller(StandingPlan(), kSeed.eta(), 3.0, 0.08, 0.08);
  const SimulationResult r =
      Simulate(Config(300, {{0.5, 0.6, {20.0, 0.0}}}), StandingPlan(), controller);
  EXPECT_EQ(r.ticks, 300);
  EXPECT_EQ(r.log.rows(), 300);
  EXPECT_TRUE(r.verdict.recovered) << r.verdict.detail;
  EXPECT_FALSE(r.verdict.fell);
  EXPECT_EQ(r.plan_change.steps_adapted, 0);
  EXPECT_EQ(r.qp_failures, 0);
  EXPECT_EQ(r.solve_time.count, 300);
  // The log: time, the push, the support letter, the controller's columns.
  EXPECT_NEAR(r.log.value(299, SimulationLog::kT), 2.99, 1e-12);
  EXPECT_NEAR(r.log.value(55, SimulationLog::kPushX), 20.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.log.value(45, SimulationLog::kPushX), 0.0);
  EXPECT_EQ(r.log.support(10), 'D');
  EXPECT_STREQ(r.log.solver_status(10), "solved");
  EXPECT_STREQ(r.log.solver_detail(10), "closed_form");
  EXPECT_DOUBLE_EQ(r.log.value(10, SimulationLog::kNumColumns + 1), 0.0);  // target_y
  // Physical mode: the applied ZMP never leaves the polygon.
  for (int k = 0; k < r.log.rows(); ++k) {
    EXPECT_LE(std::abs(r.log.value(k, SimulationLog::kZmpX)), 0.04 + 1e-12);
  }
}

TEST(Simulate, LargePushFallsAndStopsTheRun) {
  CapturePointController controller(StandingPlan(), kSeed.eta(), 3.0, 0.08, 0.08);
  const SimulationResult r =
      Simulate(Config(300, {{0.5, 0.7, {400.0, 0.0}}}), StandingPlan(), controller);
  EXPECT_TRUE(r.verdict.fell) << r.verdict.detail;
  EXPECT_FALSE(r.verdict.recovered);
  EXPECT_LT(r.ticks, 300);
  EXPECT_GT(r.verdict.t_fell_s, 0.5);
  // At the falling tick the DCM is beyond the capture distance of the feet.
  const int last = r.log.rows() - 1;
  EXPECT_GT(r.log.value(last, SimulationLog::kDcmX), 0.04 + r.capture_distance_m);
  EXPECT_GT(r.max_zmp_violation_m, 0.0);  // the controller asked for the impossible
}

// The log's rows hold each tick's start; the state at the end of the last
// tick is judged too, so a push in the final tick is not invisible.
TEST(Simulate, APushInTheFinalTickThatFellsIsAFall) {
  // 10 kN over the last 10 ms: Δċ ≈ 2.6 m/s, the DCM ≈ 0.7 m beyond the feet,
  // past the 0.32 m capture distance.
  CapturePointController controller(StandingPlan(), kSeed.eta(), 3.0, 0.08, 0.08);
  const SimulationResult r =
      Simulate(Config(300, {{2.99, 3.0, {1e4, 0.0}}}), StandingPlan(), controller);
  EXPECT_EQ(r.ticks, 300);
  EXPECT_TRUE(r.verdict.fell) << r.verdict.detail;
  EXPECT_FALSE(r.verdict.recovered);
  EXPECT_NEAR(r.verdict.t_fell_s, 3.0, 1e-9);
}

TEST(Simulate, APushInTheFinalTickThatMovesTheDcmOffTheFeetIsNotRecovered) {
  // 1 kN over the last 10 ms: the DCM ends ≈ 7 cm ahead, off the 4 cm half
  // foot but well inside the capture distance: not fallen, not recovered.
  CapturePointController controller(StandingPlan(), kSeed.eta(), 3.0, 0.08, 0.08);
  const SimulationResult r =
      Simulate(Config(300, {{2.99, 3.0, {1e3, 0.0}}}), StandingPlan(), controller);
  EXPECT_FALSE(r.verdict.fell) << r.verdict.detail;
  EXPECT_FALSE(r.verdict.recovered) << r.verdict.detail;
  EXPECT_NE(r.verdict.detail.find("at the end of the run"), std::string::npos)
      << r.verdict.detail;
  // The same run without the push recovers (the push is what is judged).
  CapturePointController quiet(StandingPlan(), kSeed.eta(), 3.0, 0.08, 0.08);
  EXPECT_TRUE(Simulate(Config(300, {}), StandingPlan(), quiet).verdict.recovered);
}

TEST(Simulate, IdealPlantAppliesWhatThePhysicalOneCannot) {
  // 150 N for 0.2 s with a stiff gain: the ideal plant applies the ZMP far
  // outside the foot and catches the DCM; the physical one saturates and falls.
  const std::vector<lip::TimedPush> push = {{0.5, 0.7, {150.0, 0.0}}};
  CapturePointController ideal_controller(StandingPlan(), kSeed.eta(), 10.0, 0.08, 0.08);
  const SimulationResult ideal = Simulate(Config(300, push, scenario::PlantMode::kIdeal),
                                          StandingPlan(), ideal_controller);
  EXPECT_FALSE(ideal.verdict.fell) << ideal.verdict.detail;
  EXPECT_TRUE(ideal.verdict.recovered) << ideal.verdict.detail;
  EXPECT_GT(ideal.max_zmp_violation_m, 0.02);
  CapturePointController physical_controller(StandingPlan(), kSeed.eta(), 10.0, 0.08, 0.08);
  const SimulationResult physical = Simulate(Config(300, push, scenario::PlantMode::kPhysical),
                                             StandingPlan(), physical_controller);
  EXPECT_TRUE(physical.verdict.fell) << physical.verdict.detail;
}

TEST(Simulate, SupportFollowsTheControllersPlan) {
  walk::FootstepPlan plan = StandingPlan();
  walk::Footstep step = plan.steps[0];
  step.position = {0.2, -0.1};
  step.t_impact_s = 1.0;
  plan.steps[1].t_impact_s = 0.0;
  plan.steps.push_back(step);
  CapturePointController controller(plan, kSeed.eta(), 3.0, 0.08, 0.08);
  const SimulationResult r = Simulate(Config(150, {}), plan, controller);
  // Foot 1 (left) is the stance foot in [0.2, 0.8]; the final DS from 0.8.
  EXPECT_EQ(r.log.support(10), 'D');
  EXPECT_EQ(r.log.support(50), 'L');
  EXPECT_EQ(r.log.support(100), 'D');
}

TEST(ComparePlans, CountsAndMeasuresChanges) {
  walk::FootstepPlan a = StandingPlan(), b = StandingPlan();
  EXPECT_EQ(ComparePlans(a, b).steps_adapted, 0);
  b.steps[1].position.x() += 0.03;
  b.steps[1].t_impact_s += 0.02;
  b.steps.push_back(b.steps[0]);
  const PlanChange c = ComparePlans(a, b);
  EXPECT_EQ(c.steps_adapted, 2);  // one moved, one extra
  EXPECT_NEAR(c.max_step_change_m, 0.03, 1e-15);
  EXPECT_NEAR(c.max_timing_change_s, 0.02, 1e-15);
}

TEST(SolveStats, NearestRankPercentiles) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);
  const SolveTimeStats s = ComputeSolveTimeStats(v);
  EXPECT_EQ(s.count, 100);
  EXPECT_DOUBLE_EQ(s.median_us, 50);
  EXPECT_DOUBLE_EQ(s.p90_us, 90);
  EXPECT_DOUBLE_EQ(s.p99_us, 99);
  EXPECT_DOUBLE_EQ(s.max_us, 100);
  EXPECT_EQ(ComputeSolveTimeStats({}).count, 0);
}

}  // namespace
}  // namespace steplab::sim
