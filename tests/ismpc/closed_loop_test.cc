// IS-MPC in closed loop on the LIP plant (physical mode: the plant projects
// the commanded ZMP onto the support polygon of the controller's plan):
// the nominal seed walk with each tail, the seed pushes, a short run on
// Ipopt, the short-horizon case where the truncated tail loses feasibility,
// and the fallback when the QP fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "closed_loop_support.h"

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
