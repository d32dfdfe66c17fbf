// IS-MPC in closed loop on the LIP plant (physical mode: the plant projects
// the commanded ZMP onto the support polygon of the controller's plan):
// the nominal seed walk with each tail, the seed pushes, a short run on
// Ipopt, the short-horizon case where the truncated tail loses feasibility,
// and the fallback when the QP fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "closed_loop_support.h"
#include "ismpc/step_reach.h"
#include "walk/swing_reach.h"

namespace steplab::ismpc {
namespace {

using testing::RunIsmpc;
using testing::SeedScenario;

IsmpcSettings NativeSettings(TailKind tail) {
  IsmpcSettings s;
  s.tail = tail;
  s.solver = "sparse";  // steplab's sparse IPM (solvers/qp); Ipopt below
  s.formulation = Formulation::kSparse;
  return s;
}

int Column(const sim::SimulationLog& log, const std::string& name) {
  const auto& c = log.controller_columns();
  const auto it = std::find(c.begin(), c.end(), name);
  EXPECT_NE(it, c.end()) << name;
  return sim::SimulationLog::kNumColumns + static_cast<int>(it - c.begin());
}

double MaxFootstepDeviation(const walk::FootstepPlan& a, const walk::FootstepPlan& b) {
  double d = 0;
  for (int j = 0; j < a.size(); ++j) d = std::max(d, (a.steps[j].position - b.steps[j].position).norm());
  return d;
}

// Largest |x_c − x_z| over the run: the CoM bounded with respect to the ZMP.
double MaxComZmpOffset(const sim::SimulationLog& log) {
  double m = 0;
  for (int r = 0; r < log.rows(); ++r) {
    const Eigen::Vector2d c(log.value(r, sim::SimulationLog::kComX),
                            log.value(r, sim::SimulationLog::kComY));
    const Eigen::Vector2d z(log.value(r, sim::SimulationLog::kZmpX),
                            log.value(r, sim::SimulationLog::kZmpY));
    m = std::max(m, (c - z).norm());
  }
  return m;
}

class NominalWalk : public ::testing::TestWithParam<TailKind> {};

TEST_P(NominalWalk, ZmpInsideFootstepsOnPlanComBounded) {
  const auto run = RunIsmpc(SeedScenario("seed_nominal"), NativeSettings(GetParam()),
                            scenario::PlantMode::kPhysical, 0);
  const sim::SimulationResult& r = run.result;
  EXPECT_EQ(r.qp_failures, 0);
  EXPECT_EQ(r.fallback_ticks, 0);
  EXPECT_LE(r.max_zmp_violation_m, 1e-6);
  EXPECT_LT(MaxFootstepDeviation(run.nominal, run.controller->plan()), 1e-3);
  EXPECT_LT(MaxComZmpOffset(r.log), 0.15);
  EXPECT_TRUE(r.verdict.recovered) << r.verdict.detail;
  EXPECT_EQ(run.controller->num_timing_changes(), 0);
  // Every tick's x_u is inside its logged feasibility region.
  const int xu = Column(r.log, "xu_x"), lo = Column(r.log, "xu_min_x"), hi = Column(r.log, "xu_max_x");
  for (int k = 0; k < r.log.rows(); ++k) {
    ASSERT_GE(r.log.value(k, xu), r.log.value(k, lo) - 1e-6) << k;
    ASSERT_LE(r.log.value(k, xu), r.log.value(k, hi) + 1e-6) << k;
  }
}

INSTANTIATE_TEST_SUITE_P(IsmpcTails, NominalWalk,
                         ::testing::Values(TailKind::kTruncated, TailKind::kPeriodic,
                                           TailKind::kAnticipative),
                         [](const auto& info) { return std::string(ToString(info.param)); });

class SeedPush : public ::testing::TestWithParam<const char*> {};

TEST_P(SeedPush, AnticipativeRecoversAndAdapts) {
  const auto run = RunIsmpc(SeedScenario(GetParam()), NativeSettings(TailKind::kAnticipative),
                            scenario::PlantMode::kPhysical, 0);
  const sim::SimulationResult& r = run.result;
  EXPECT_TRUE(r.verdict.recovered) << r.verdict.detail;
  EXPECT_FALSE(r.verdict.fell);
  EXPECT_EQ(r.qp_failures, 0);
  EXPECT_LE(r.max_zmp_violation_m, 1e-6);
  // The push moved the footstep it hit by more than a millimetre ...
  EXPECT_GT(MaxFootstepDeviation(run.nominal, run.controller->plan()), 1e-3);
  // ... and the adaptation is in the log: the next footstep columns change.
  const int fx = Column(r.log, "next_footstep_x"), fy = Column(r.log, "next_footstep_y");
  bool logged = false;
  for (int k = 1; k < r.log.rows() && !logged; ++k) {
    logged = std::abs(r.log.value(k, fx) - r.log.value(k - 1, fx)) > 1e-3 &&
             std::abs(r.log.value(k, fx) - r.log.value(k - 1, fx)) < 0.1;
    logged = logged || (std::abs(r.log.value(k, fy) - r.log.value(k - 1, fy)) > 1e-3 &&
                        std::abs(r.log.value(k, fy) - r.log.value(k - 1, fy)) < 0.1);
  }
  EXPECT_TRUE(logged);
}

INSTANTIATE_TEST_SUITE_P(IsmpcPushes, SeedPush,
                         ::testing::Values("seed_push_sagittal", "seed_push_lateral"));

TEST(IsmpcClosedLoop, SagittalPushShortensTheStep) {
  const auto run = RunIsmpc(SeedScenario("seed_push_sagittal"),
                            NativeSettings(TailKind::kAnticipative),
                            scenario::PlantMode::kPhysical, 0);
  EXPECT_GT(run.controller->num_timing_changes(), 0);
  const int shift = Column(run.result.log, "timing_shift_s");
  double total = 0;
  for (int k = 0; k < run.result.log.rows(); ++k) total += run.result.log.value(k, shift);
  EXPECT_LT(total, -0.01);  // the pushed step ended earlier
  EXPECT_NEAR(run.controller->plan().steps[6].t_impact_s - run.nominal.steps[6].t_impact_s,
              total, 1e-9);
}

// The largest speed a swing foot needs for the footsteps executed by t_end:
// per axis of the stance frame, rest to rest from its lift-off (footstep
// j − 2) to footstep j over the single support (1 − 2f)(t_j − t_{j−1})
// (walk::RestToRestPeakSpeed). A footstep the reach puts on the boundary of
// what A allows (rest to rest in exactly T) is there up to the solver's
// tolerance, and a micrometre beyond it needs +inf: the distance is taken
// 1 µm shorter.
constexpr double kFootstepToleranceM = 1e-6;
struct NeededSwing {
  double speed_mps = 0;
  int step = -1;
};
NeededSwing MaxNeededSwingSpeed(const walk::FootstepPlan& plan, double t_end_s, double A) {
  NeededSwing out;
  const double f = plan.double_support_fraction;
  for (int j = 2; j < plan.size() && TouchDownTime(plan, j) <= t_end_s; ++j) {
    const Eigen::Vector2d d = Eigen::Rotation2Dd(-plan.steps[j - 1].yaw_rad) *
                              (plan.steps[j].position - plan.steps[j - 2].position);
    const double T = (1 - 2 * f) * (plan.steps[j].t_impact_s - plan.steps[j - 1].t_impact_s);
    for (int axis = 0; axis < 2; ++axis) {
      const double v =
          walk::RestToRestPeakSpeed(std::max(0.0, std::abs(d[axis]) - kFootstepToleranceM), T, A);
      if (v > out.speed_mps) out = {v, j};
    }
  }
  return out;
}

// The defaults (offset formulation, anticipative tail, swing_reach on) with
// `auto` (pdas): the seed pushes are recovered with footsteps a swing foot
// can reach (RobotParams::max_swing_speed_mps), also with swing_reach off
// (measured and printed, not asserted: the paper's QP has no such limit).
class SeedPushDefaults : public ::testing::TestWithParam<const char*> {};

TEST_P(SeedPushDefaults, RecoverWithReachableSteps) {
  const scenario::Scenario scenario = SeedScenario(GetParam());
  for (const bool reach : {true, false}) {
    IsmpcSettings s;
    s.solver = "auto";
    s.swing_reach = reach;
    const auto run = RunIsmpc(scenario, s, scenario::PlantMode::kPhysical, 0);
    const sim::SimulationResult& r = run.result;
    const NeededSwing needed =
        MaxNeededSwingSpeed(run.controller->plan(), r.ticks * scenario.timing.control_period_s,
                            scenario.robot.max_swing_acceleration_mps2);
    const IsmpcController& c = *run.controller;
    double step_change = 0, timing_change = 0;
    for (int j = 0; j < c.plan().size(); ++j) {
      step_change = std::max(step_change,
                             (c.plan().steps[j].position - run.nominal.steps[j].position).norm());
      timing_change = std::max(
          timing_change, std::abs(c.plan().steps[j].t_impact_s - run.nominal.steps[j].t_impact_s));
    }
    std::printf("%s swing_reach %d: needed swing speed %.3f m/s (step %d), max step change "
                "%.4f m, max timing change %.3f s, %d timing changes, qp failures %d, reach "
                "releases %d, %s\n",
                GetParam(), reach, needed.speed_mps, needed.step, step_change, timing_change,
                c.num_timing_changes(), r.qp_failures, c.num_reach_releases(),
                r.verdict.detail.c_str());
    EXPECT_TRUE(r.verdict.recovered) << reach << " " << r.verdict.detail;
    EXPECT_FALSE(r.verdict.fell) << reach;
    EXPECT_EQ(r.qp_failures, 0) << reach;
    EXPECT_LE(r.max_zmp_violation_m, 1e-6) << reach;
    EXPECT_GT(needed.step, 2);
    if (reach) {
      EXPECT_LE(needed.speed_mps, scenario.robot.max_swing_speed_mps + 1e-6);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(IsmpcPushes, SeedPushDefaults,
                         ::testing::Values("seed_push_sagittal", "seed_push_lateral"));

// A sagittal push of 150 N (1.6 times the seed's), physical plant with the
// swing-foot model (sim/swing_foot.h): the paper's QP asks for a step 6 no
// swing foot could make (rest to rest over > 0.36 m in a shorter single
// support than A = 20 m/s² allows: +inf), and the robot falls with or
// without swing_reach. Physical outcomes as measured (docs/ismpc.md), not
// targets.
TEST(IsmpcClosedLoop, StrongPushAsksForUnreachableSteps) {
  scenario::Scenario scenario = SeedScenario("seed_push_sagittal");
  ASSERT_EQ(scenario.pushes.size(), 1u);
  scenario.pushes[0].force_n = {150.0, 0.0};
  for (const bool reach : {true, false}) {
    IsmpcSettings s;
    s.solver = "auto";
    s.swing_reach = reach;
    const auto run = RunIsmpc(scenario, s, scenario::PlantMode::kPhysical, 0);
    const NeededSwing needed = MaxNeededSwingSpeed(
        run.controller->plan(), run.result.ticks * scenario.timing.control_period_s,
        scenario.robot.max_swing_acceleration_mps2);
    std::printf("150 N swing_reach %d: needed swing speed %.3f m/s (step %d), qp failures %d, "
                "reach releases %d, %s\n",
                reach, needed.speed_mps, needed.step, run.result.qp_failures,
                run.controller->num_reach_releases(), run.result.verdict.detail.c_str());
    EXPECT_GE(needed.step, 6) << reach;
    EXPECT_TRUE(run.result.verdict.fell) << reach << " " << run.result.verdict.detail;
    if (reach) {
      EXPECT_GT(run.controller->num_reach_releases(), 0);
    } else {
      EXPECT_GT(needed.speed_mps, scenario.robot.max_swing_speed_mps);
      EXPECT_EQ(run.controller->num_reach_releases(), 0);
    }
  }
}

// At least one closed loop on Ipopt (slow: ~25–90 ms per QP), kept short.
TEST(IsmpcClosedLoop, ShortWalkOnIpopt) {
  IsmpcSettings s;
  s.solver = "ipopt";
  s.formulation = Formulation::kSparse;
  const auto run = RunIsmpc(SeedScenario("seed_nominal"), s, scenario::PlantMode::kPhysical, 0.8);
  EXPECT_EQ(run.result.ticks, 80);
  EXPECT_EQ(run.result.qp_failures, 0);
  EXPECT_LE(run.result.max_zmp_violation_m, 1e-6);
  EXPECT_LT(MaxFootstepDeviation(run.nominal, run.controller->plan()), 1e-3);
}

// [IS-MPC §VII]: with a short control horizon (T_c = 0.5 s) and no timing
// adaptation, the truncated tail (stop at T_c) loses feasibility during the
// nominal walk, the anticipative tail (T_p = 1 s) does not.
TEST(IsmpcClosedLoop, ShortHorizonTruncatedLosesFeasibilityAnticipativeDoesNot) {
  for (const TailKind tail : {TailKind::kTruncated, TailKind::kAnticipative}) {
    IsmpcSettings s = NativeSettings(tail);
    s.horizon_s = 0.5;
    s.preview_s = 1.0;
    s.timing_adaptation = false;
    const auto run = RunIsmpc(SeedScenario("seed_nominal"), s, scenario::PlantMode::kPhysical, 0);
    if (tail == TailKind::kTruncated) {
      EXPECT_GT(run.result.qp_failures, 0);
      EXPECT_GT(run.controller->num_region_exits(), 0);
      EXPECT_EQ(run.result.fallback_ticks, run.result.qp_failures);
    } else {
      EXPECT_EQ(run.result.qp_failures, 0);
      EXPECT_EQ(run.controller->num_region_exits(), 0);
      EXPECT_TRUE(run.result.verdict.recovered) << run.result.verdict.detail;
    }
  }
}

// A QP made infeasible for a few ticks by a user term: the failure is in the
// log, the fallback replays the previous solution, the walk goes on.
TEST(IsmpcClosedLoop, FallbackOnInfeasibleQp) {
  scenario::Scenario sc = SeedScenario("seed_nominal");
  walk::FootstepPlan nominal = footsteps::PlanScenario(sc).plan;
  IsmpcSettings s = NativeSettings(TailKind::kAnticipative);
  IsmpcController controller(s, sc.robot, nominal, solvers::MakeSolver(s.solver, {}));
  model::Problem& p = controller.qp().problem();
  const model::BlockId ux = controller.qp().blocks().zmp_velocity_x;
  model::SparseMatrix row(1, s.control_samples());
  row.insert(0, 0) = 1.0;
  p.AddLinearConstraint("impossible", {ux}, row, Eigen::VectorXd::Constant(1, -model::kInfinity),
                        Eigen::VectorXd::Constant(1, model::kInfinity));
  controller.SetTickHook([](const IsmpcController& c, model::Problem& problem) {
    const bool on = c.state().t_s > 1.0 - 1e-9 && c.state().t_s < 1.05 - 1e-9;
    // ẋ_z^k = 100 m/s would leave the foot in one tick: infeasible.
    const double v = on ? 100.0 : model::kInfinity;
    problem.linear_constraint("impossible").SetBounds(Eigen::VectorXd::Constant(1, on ? v : -v),
                                                      Eigen::VectorXd::Constant(1, v));
  });
  sim::SimulationConfig config;
  config.robot = sc.robot;
  config.plant = scenario::PlantMode::kPhysical;
  config.ticks = 200;
  config.verdict = sc.verdict;
  const sim::SimulationResult r = sim::Simulate(config, nominal, controller);
  EXPECT_EQ(r.qp_failures, 5);
  EXPECT_EQ(r.fallback_ticks, 5);
  EXPECT_FALSE(r.verdict.fell);
  int fallback_rows = 0;
  for (int k = 0; k < r.log.rows(); ++k) {
    if (!r.log.fallback(k)) continue;
    ++fallback_rows;
    EXPECT_STRNE(r.log.solver_status(k), "solved");
    // Never a silent zero input: the previous solution's next velocity.
    const double vx = r.log.value(k, sim::SimulationLog::kZmpCmdX);
    EXPECT_TRUE(std::isfinite(vx));
  }
  EXPECT_EQ(fallback_rows, 5);
  EXPECT_LE(r.max_zmp_violation_m, 2e-3);  // open loop for 50 ms: small excursions at most
}

}  // namespace
}  // namespace steplab::ismpc
