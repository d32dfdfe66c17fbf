// Both controllers on the humanoid in MuJoCo (issue #19), through the same
// pipeline as `steplab simulate --plant mujoco` (cli::RunSimulation). Slow.
// Physical outcomes: the robot stays up, the footsteps land where and when
// the controller commanded them, the seed's pushes end as measured
// (docs/humanoid.md, "The seed experiment on the robot").
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cli/run_simulation.h"
#include "scenario/scenario.h"
#include "sim/run.h"
#include "sim/simulate_overrides.h"

namespace steplab {
namespace {

scenario::Scenario Seed(const std::string& name) {
  return scenario::LoadScenario(std::string(STEPLAB_SOURCE_DIR) + "/examples/scenarios/" + name +
                                ".yaml");
}

sim::RunReport RunOnRobot(const std::string& scenario, const std::string& controller) {
  sim::SimulateOverrides f;
  f.controller = controller;
  f.plant = "mujoco";
  scenario::Scenario s = Seed(scenario);
  sim::ApplyOverrides(f, &s);  // as `steplab simulate` does
  return cli::RunSimulation(s, f);
}

// Every landing (footsteps 2..10 of the seed's nominal plan) within 2 cm and
// 20 ms of the controller's command at touch-down.
void ExpectLandingsOnCommand(const sim::SimulationResult& r, double position_m, double time_s) {
  EXPECT_EQ(static_cast<int>(r.landings.size()), r.nominal.size() - 2);
  for (const sim::LandedFootstep& l : r.landings) {
    EXPECT_LE(l.landing_error_m(), position_m) << "footstep " << l.index;
  }
  EXPECT_LE(r.multibody.max_touchdown_position_error_m, position_m);
  EXPECT_LE(r.multibody.max_touchdown_time_error_s, time_s);
}

void ExpectWalkedUpright(const sim::RunReport& report) {
  const sim::SimulationResult& r = report.result;
  ASSERT_TRUE(r.multibody.present);
  EXPECT_FALSE(r.verdict.fell) << r.verdict.detail;
  EXPECT_TRUE(r.verdict.recovered) << r.verdict.detail;
  EXPECT_EQ(r.ticks, 800);
  EXPECT_EQ(r.multibody.wbc_failures, 0) << r.multibody.first_wbc_failure;
  EXPECT_EQ(r.qp_failures, 0);
  EXPECT_LT(r.multibody.max_torso_tilt_deg, 2.0);
  EXPECT_LE(r.multibody.max_torque_ratio, 1.0 + 1e-9);  // the QP keeps |τ| ≤ τ_max
  EXPECT_LT(r.multibody.max_foot_slip_m, 0.01);
}

TEST(RobotNominalWalk, IsmpcWalksItWithEveryFootstepOnCommand) {
  const sim::RunReport report = RunOnRobot("seed_nominal", "ismpc");
  ExpectWalkedUpright(report);
  ExpectLandingsOnCommand(report.result, 0.02, 0.02);
  // The robot walked the plan: the CoM ends between the last two feet.
  const sim::SimulationResult& r = report.result;
  const walk::FootstepPlan& e = r.executed;
  const Eigen::Vector2d mid = 0.5 * (e.steps[e.size() - 1].position + e.steps[e.size() - 2].position);
  const int last = r.log.rows() - 1;
  const Eigen::Vector2d com(r.log.value(last, sim::SimulationLog::kComX),
                            r.log.value(last, sim::SimulationLog::kComY));
  EXPECT_LT((com - mid).norm(), 0.05);
}

TEST(RobotNominalWalk, DcmWalksIt) {
  const sim::RunReport report = RunOnRobot("seed_nominal", "dcm");
  ExpectWalkedUpright(report);
  // Every planned footstep lands, but not within 2 cm and 20 ms of the
  // command: the seed's DCM controller lengthens the step and moves the
  // footstep in the last ~10 ms of a swing on the robot (its step adapter
  // and replanning rule answer the robot's DCM tracking error of a few mm),
  // when the foot is a few mm above the floor and touches before it can go
  // there (measured 2026-12-22: up to 3.5 cm and 63 ms; docs/humanoid.md).
  const sim::SimulationResult& r = report.result;
  EXPECT_EQ(static_cast<int>(r.landings.size()), r.nominal.size() - 2);
  EXPECT_GT(r.multibody.max_touchdown_position_error_m, 0.02);  // the shortfall, as measured
}

// The seed's pushes on the robot: every one of them ends in a fall with both
// controllers, measured 2026-12-22 (docs/humanoid.md explains why; on the
// LIP, IS-MPC recovers the sagittal and lateral pushes, the DCM controller
// the sagittal one). A change that makes one of them recover must update
// the docs, and this test.
struct PushCase {
  const char* scenario;
  const char* controller;
};

class RobotSeedPush : public testing::TestWithParam<PushCase> {};

TEST_P(RobotSeedPush, FallsAsMeasured) {
  const sim::RunReport report = RunOnRobot(GetParam().scenario, GetParam().controller);
  const sim::SimulationResult& r = report.result;
  EXPECT_TRUE(r.verdict.fell);
  EXPECT_FALSE(r.verdict.recovered);
  EXPECT_FALSE(r.multibody.fell_reason.empty());
  // It falls after the push, not before it.
  ASSERT_FALSE(r.pushes.empty());
  EXPECT_GT(r.verdict.t_fell_s, r.pushes[0].t_begin_s);
}

INSTANTIATE_TEST_SUITE_P(
    SeedPushes, RobotSeedPush,
    testing::Values(PushCase{"seed_push_sagittal", "ismpc"}, PushCase{"seed_push_sagittal", "dcm"},
                    PushCase{"seed_push_lateral", "ismpc"}, PushCase{"seed_push_lateral", "dcm"},
                    PushCase{"seed_push_lateral_neg", "ismpc"},
                    PushCase{"seed_push_lateral_neg", "dcm"}),
    [](const testing::TestParamInfo<PushCase>& info) {
      return std::string(info.param.scenario).substr(5) + "_" + info.param.controller;
    });

}  // namespace
}  // namespace steplab
