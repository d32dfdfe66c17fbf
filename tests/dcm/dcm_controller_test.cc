// Closed-loop runs of the DCM controller on the LIP plant (sim/), from the
// footstep planner's nominal plan of the seed scenarios.
#include "dcm/dcm_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "dcm/dcm_from_scenario.h"
#include "footsteps/scenario_planning.h"
#include "scenario/scenario.h"
#include "scenario/yaml_reader.h"
#include "sim/run.h"
#include "solvers/registry.h"
#include "walk/swing_reach.h"

namespace steplab::dcm {
namespace {

std::string ScenarioPath(const std::string& name) {
  return std::string(STEPLAB_SOURCE_DIR) + "/examples/scenarios/" + name + ".yaml";
}

struct ClosedLoop {
  scenario::Scenario scenario;
  walk::FootstepPlan nominal;
  std::unique_ptr<DcmController> controller;
  sim::RunReport report;

  const sim::SimulationLog& log() const { return report.result.log; }
  int Column(const std::string& name) const {
    const auto& c = log().controller_columns();
    const int i = static_cast<int>(std::find(c.begin(), c.end(), name) - c.begin());
    EXPECT_LT(i, static_cast<int>(c.size())) << name;
    return sim::SimulationLog::kNumColumns + i;
  }
  double Value(int row, const std::string& name) const { return log().value(row, Column(name)); }
  double T(int row) const { return log().value(row, sim::SimulationLog::kT); }
  // Largest value of a column over ticks with t in [t0, t1].
  double Max(const std::string& name, double t0, double t1) const {
    double m = -1e300;
    for (int r = 0; r < log().rows(); ++r)
      if (T(r) >= t0 && T(r) <= t1) m = std::max(m, Value(r, name));
    return m;
  }
  double push_start() const { return report.result.pushes.at(0).t_begin_s; }
};

DcmSettings SettingsOf(const scenario::Scenario& s) {
  scenario::YamlReader reader(s.ControllerSection("dcm"), s.file, "controller.dcm");
  return ParseDcmSettings(reader, s.robot);
}

ClosedLoop Simulate(const std::string& name, scenario::PlantMode plant, const std::string& solver,
                    void (*tweak)(DcmSettings*) = nullptr) {
  ClosedLoop run;
  run.scenario = scenario::LoadScenario(ScenarioPath(name));
  run.scenario.plant = plant;
  run.nominal = footsteps::PlanScenario(run.scenario).plan;
  DcmSettings settings = SettingsOf(run.scenario);
  settings.solver = solver;
  if (tweak) tweak(&settings);
  run.controller = MakeDcmController(run.scenario, run.nominal, settings, "test");
  sim::SimulateOverrides flags;
  flags.controller = "dcm";
  run.report = sim::RunWithController(run.scenario, run.nominal, *run.controller, flags);
  return run;
}

TEST(DcmController, NominalWalkNeedsNoAdaptationAndTracksTheDcm) {
  const ClosedLoop run = Simulate("seed_nominal", scenario::PlantMode::kIdeal, "dense");
  const sim::SimulationResult& r = run.report.result;
  EXPECT_TRUE(r.verdict.recovered) << r.verdict.detail;
  EXPECT_EQ(r.plan_change.steps_adapted, 0);
  EXPECT_EQ(run.controller->stats().replans, 0);
  EXPECT_GT(run.controller->stats().adapter_solves, 300);
  EXPECT_EQ(run.controller->stats().adapter_failures, 0);
  EXPECT_LT(run.controller->stats().max_dcm_error_m, 1e-3);
  EXPECT_LT(run.Max("dcm_error_m", 0, 1e9), 1e-3);
  EXPECT_EQ(r.qp_failures, 0);
}

TEST(DcmController, SeedLawWithContinuousFeedforwardAlsoWalksTheNominalPlan) {
  // Eq. 10 as written: its feedforward is not exact under the 10 ms hold, so
  // the DCM error is larger (it is reported in docs/dcm-controller.md).
  const ClosedLoop run =
      Simulate("seed_nominal", scenario::PlantMode::kIdeal, "dense",
               [](DcmSettings* s) { s->feedforward = Feedforward::kContinuous; });
  EXPECT_TRUE(run.report.result.verdict.recovered);
  EXPECT_GT(run.controller->stats().max_dcm_error_m, 1e-3);
}

TEST(DcmController, SagittalPushLengthensAndShortensTheNextStep) {
  const ClosedLoop run = Simulate("seed_push_sagittal", scenario::PlantMode::kIdeal, "dense");
  const sim::SimulationResult& r = run.report.result;
  EXPECT_TRUE(r.verdict.recovered) << r.verdict.detail;
  EXPECT_FALSE(r.verdict.fell);
  EXPECT_GT(run.controller->stats().replans, 0);
  // Footstep 6 (the pushed swing lands it): further ahead, earlier (seed Figs. 1, 3).
  const walk::Footstep& nominal6 = run.nominal.steps.at(6);
  const walk::Footstep& executed6 = r.executed.steps.at(6);
  EXPECT_GT(executed6.position.x() - nominal6.position.x(), 0.02);
  EXPECT_LT(executed6.t_impact_s - nominal6.t_impact_s, -0.05);
  // Earlier footsteps untouched.
  for (int j = 0; j < 6; ++j) {
    EXPECT_EQ(r.executed.steps[j].position, run.nominal.steps[j].position) << j;
    EXPECT_EQ(r.executed.steps[j].t_impact_s, run.nominal.steps[j].t_impact_s) << j;
  }
  // The adapter's DCM^eos moves forward during the push (seed Fig. 2).
  const double t0 = run.push_start();
  const double before = run.Max("dcm_eos_x", t0 - 0.05, t0 - 0.01);
  const double after = run.Max("dcm_eos_x", t0, t0 + 0.15);
  EXPECT_GT(after - before, 0.03);
}

TEST(DcmController, AnyRegisteredSolverGivesTheSameWalk) {
  const ClosedLoop dense = Simulate("seed_push_sagittal", scenario::PlantMode::kIdeal, "dense");
  const ClosedLoop ipopt = Simulate("seed_push_sagittal", scenario::PlantMode::kIdeal, "ipopt");
  const walk::FootstepPlan& a = dense.report.result.executed;
  const walk::FootstepPlan& b = ipopt.report.result.executed;
  ASSERT_EQ(a.size(), b.size());
  for (int j = 0; j < a.size(); ++j) {
    EXPECT_LT((a.steps[j].position - b.steps[j].position).norm(), 1e-6) << j;
    EXPECT_NEAR(a.steps[j].t_impact_s, b.steps[j].t_impact_s, 1e-6) << j;
  }
  EXPECT_EQ(ipopt.report.result.qp_failures, 0);
}

TEST(DcmController, LateralPushDrivesTheVrpOutOfTheSupportPolygon) {
  // The seed's §4.3.1 finding: in ideal mode the commanded VRP leaves the
  // support polygon by far after the lateral push; in physical mode the
  // plant clips it. Outcomes as observed (docs/dcm-controller.md): with the
  // default, matched limits (IS-MPC's stance box, reachable touch-downs) the
  // physical run falls at 78 N; the seed's adapter (box around the nominal,
  // no swing limit) recovers it with single supports of 40–90 ms.
  const ClosedLoop ideal = Simulate("seed_push_lateral", scenario::PlantMode::kIdeal, "dense");
  const ClosedLoop physical =
      Simulate("seed_push_lateral", scenario::PlantMode::kPhysical, "dense");
  const ClosedLoop seed =
      Simulate("seed_push_lateral", scenario::PlantMode::kPhysical, "dense", [](DcmSettings* s) {
        s->adapter.kinematic_region = KinematicRegion::kNominal;
        s->adapter.swing_reach = false;
      });
  const double t0 = ideal.push_start();
  EXPECT_GT(ideal.Max("vrp_outside_m", t0, t0 + 1.0), 0.1);
  EXPECT_GT(physical.Max("vrp_outside_m", t0, t0 + 1.0), 0.1);
  EXPECT_GT(seed.Max("vrp_outside_m", t0, t0 + 1.0), 0.1);
  EXPECT_TRUE(ideal.report.result.verdict.recovered) << ideal.report.result.verdict.detail;
  EXPECT_TRUE(physical.report.result.verdict.fell) << physical.report.result.verdict.detail;
  EXPECT_TRUE(seed.report.result.verdict.recovered) << seed.report.result.verdict.detail;
  // Physical: the applied ZMP stays in the polygon, so the DCM error grows.
  EXPECT_GT(seed.controller->stats().max_dcm_error_m, ideal.controller->stats().max_dcm_error_m);
}

TEST(DcmController, ShiftPolicyMovesLaterStepsWithTheAdaptedOne) {
  const ClosedLoop run = Simulate("seed_push_sagittal", scenario::PlantMode::kIdeal, "dense",
                                  [](DcmSettings* s) { s->later_steps = LaterSteps::kShift; });
  const walk::FootstepPlan& e = run.report.result.executed;
  const walk::FootstepPlan& n = run.nominal;
  EXPECT_TRUE(run.report.result.verdict.recovered);
  ASSERT_EQ(e.size(), n.size());
  // Steps after the last adapted one keep the nominal spacing and durations.
  const int last = e.size() - 1;
  const Eigen::Vector2d d = e.steps[last].position - n.steps[last].position;
  const double dt = e.steps[last].t_impact_s - n.steps[last].t_impact_s;
  EXPECT_GT(d.norm(), 0.01);
  EXPECT_LT((e.steps[last - 1].position - n.steps[last - 1].position - d).norm(), 0.02);
  EXPECT_NEAR(e.steps[last - 1].t_impact_s - n.steps[last - 1].t_impact_s, dt, 0.02);
}

// The largest needed swing speed of an executed plan [m/s]: per footstep
// j ≥ 2, walk::RestToRestPeakSpeed of footstep j − footstep j−2 (its lift-off
// point) over the single support of foot j−1, (1−2f)(t_j − t_{j−1}) plus
// the adapter's 1 µs tolerance (at the acceleration limit the peak speed
// jumps from AT/2 to +inf), per axis of foot j−1's frame.
double MaxNeededSwingSpeed(const walk::FootstepPlan& plan, double max_acceleration_mps2) {
  double worst = 0.0;
  const double f = plan.double_support_fraction;
  for (int j = 2; j < plan.size(); ++j) {
    const walk::Footstep& stance = plan.steps[j - 1];
    const double c = std::cos(stance.yaw_rad), s = std::sin(stance.yaw_rad);
    const Eigen::Vector2d d = plan.steps[j].position - plan.steps[j - 2].position;
    const Eigen::Vector2d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
    const double single_support =
        (1 - 2 * f) * (plan.steps[j].t_impact_s - stance.t_impact_s) + 1e-6;
    for (int i = 0; i < 2; ++i) {
      worst = std::max(worst,
                       walk::RestToRestPeakSpeed(local(i), single_support, max_acceleration_mps2));
    }
  }
  return worst;
}

// The seed pushes with the default settings (stance region, swing reach) are
// recovered, and every executed step is one a swing foot within the robot's
// limits can make; the seed's adapter (nominal region, no reach) needs faster
// swings on the lateral push. Values as measured (docs/dcm-controller.md).
TEST(DcmController, SeedPushesRecoverWithReachableSteps) {
  for (const char* name : {"seed_push_sagittal", "seed_push_lateral"}) {
    const ClosedLoop run = Simulate(name, scenario::PlantMode::kIdeal, "dense");
    const sim::SimulationResult& r = run.report.result;
    const walk::RobotParams& robot = run.scenario.robot;
    EXPECT_TRUE(r.verdict.recovered) << name << ": " << r.verdict.detail;
    EXPECT_FALSE(r.verdict.fell) << name;
    EXPECT_GT(r.plan_change.steps_adapted, 0) << name;
    const double speed = MaxNeededSwingSpeed(r.executed, robot.max_swing_acceleration_mps2);
    std::printf("%s: max needed swing speed %.3f m/s, reach-raised ticks %d, unresolved %d\n", name,
                speed, run.controller->stats().reach_raised_ticks,
                run.controller->stats().reach_unresolved_ticks);
    EXPECT_LE(speed, robot.max_swing_speed_mps + 1e-6) << name;
    EXPECT_EQ(run.controller->stats().reach_unresolved_ticks, 0) << name;
    // Every executed step lies in IS-MPC's kinematic box of its stance foot.
    for (int j = 2; j < r.executed.size(); ++j) {
      const walk::Footstep& stance = r.executed.steps[j - 1];
      const double c = std::cos(stance.yaw_rad), s = std::sin(stance.yaw_rad);
      const Eigen::Vector2d d = r.executed.steps[j].position - stance.position;
      const Eigen::Vector2d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
      const double ell = r.executed.steps[j].foot == walk::Foot::kLeft ? robot.ell_m : -robot.ell_m;
      EXPECT_LE(std::abs(local.x()), 0.5 * robot.d_ax_m + 1e-6) << name << " step " << j;
      EXPECT_LE(std::abs(local.y() - ell), 0.5 * robot.d_ay_m + 1e-6) << name << " step " << j;
    }
  }
}

// OnFootstepLanded: the landed footstep replaces the plan's, later ones
// follow (shift: by the same displacement), and the DCM reference is
// regenerated from it (its single-support VRP is the new foot centre).
TEST(DcmController, LandedFootstepReplacesThePlansAndTheReference) {
  const scenario::Scenario s = scenario::LoadScenario(ScenarioPath("seed_nominal"));
  const walk::FootstepPlan nominal = footsteps::PlanScenario(s).plan;
  DcmSettings settings = SettingsOf(s);
  settings.later_steps = LaterSteps::kShift;
  DcmController controller(s.robot, nominal, settings, solvers::MakeSolver("dense", {}), {},
                           s.timing.control_period_s);
  const int j = 4;
  const walk::FootstepPlan& plan = controller.plan();
  const double f = plan.double_support_fraction;
  const double t_ss =
      plan.steps[j].t_impact_s + 0.5 * (plan.steps[j + 1].t_impact_s - plan.steps[j].t_impact_s);
  const Eigen::Vector2d eos_before = controller.reference().xi_eos(j);
  controller.OnFootstepLanded(j, plan.steps[j].position);  // where planned: no change
  EXPECT_EQ(controller.stats().footsteps_relocated, 0);
  EXPECT_EQ(controller.reference().xi_eos(j), eos_before);

  const Eigen::Vector2d dp(0.03, -0.02);
  const Eigen::Vector2d landed = nominal.steps[j].position + dp;
  controller.OnFootstepLanded(j, landed);
  EXPECT_EQ(controller.stats().footsteps_relocated, 1);
  EXPECT_EQ(plan.steps[j].position, landed);
  for (int i = 0; i < j; ++i) EXPECT_EQ(plan.steps[i].position, nominal.steps[i].position) << i;
  for (int i = j + 1; i < plan.size(); ++i) {
    EXPECT_LT((plan.steps[i].position - nominal.steps[i].position - dp).norm(), 1e-12) << i;
    EXPECT_EQ(plan.steps[i].t_impact_s, nominal.steps[i].t_impact_s) << i;
  }
  ASSERT_FALSE(walk::PhaseAt(plan, t_ss).double_support);
  ASSERT_GT(t_ss, plan.steps[j].t_impact_s + f * 0.1);
  EXPECT_LT((controller.reference().Evaluate(t_ss).vrp - landed).norm(), 1e-9);
  EXPECT_GT((controller.reference().xi_eos(j) - eos_before).norm(), 0.01);
  EXPECT_THROW(controller.OnFootstepLanded(plan.size(), landed), std::invalid_argument);
  EXPECT_THROW(controller.OnFootstepLanded(j, Eigen::Vector2d(std::nan(""), 0)),
               std::invalid_argument);
}

// A back-end that always fails: the controller keeps its plan, reports the
// status and flags the fallback.
class FailingSolver : public model::Solver {
 public:
  const char* name() const override { return "failing"; }
  bool Supports(model::ProblemType) const override { return true; }
  model::SolveStatus Solve(model::Problem&, model::Solution* s) override {
    s->status = model::SolveStatus::kNumericalFailure;
    s->solver_status = "always_fails";
    return s->status;
  }
};

TEST(DcmController, SolverFailureFallsBackToThePlanAndIsReported) {
  const scenario::Scenario s = scenario::LoadScenario(ScenarioPath("seed_push_sagittal"));
  const walk::FootstepPlan nominal = footsteps::PlanScenario(s).plan;
  DcmSettings settings = SettingsOf(s);
  settings.later_steps = LaterSteps::kShift;
  DcmController controller(s.robot, nominal, settings, std::make_unique<FailingSolver>(), {},
                           s.timing.control_period_s);
  sim::SimulateOverrides flags;
  flags.controller = "dcm";
  const sim::RunReport report = sim::RunWithController(s, nominal, controller, flags);
  const sim::SimulationResult& r = report.result;
  EXPECT_GT(r.fallback_ticks, 100);
  EXPECT_EQ(r.qp_failures, r.fallback_ticks);
  EXPECT_EQ(controller.stats().adapter_failures, controller.stats().adapter_solves);
  EXPECT_EQ(r.plan_change.steps_adapted, 0);  // nothing adapted
  bool seen = false;
  for (int i = 0; i < r.log.rows(); ++i) {
    if (std::string(r.log.solver_detail(i)) != "always_fails") continue;
    seen = true;
    EXPECT_TRUE(r.log.fallback(i));
    EXPECT_EQ(std::string(r.log.solver_status(i)),
              model::ToString(model::SolveStatus::kNumericalFailure));
  }
  EXPECT_TRUE(seen);
}

TEST(DcmController, RejectsMisuse) {
  const scenario::Scenario s = scenario::LoadScenario(ScenarioPath("seed_nominal"));
  const walk::FootstepPlan nominal = footsteps::PlanScenario(s).plan;
  DcmSettings settings = SettingsOf(s);
  // later_steps = planner needs a planner function.
  EXPECT_THROW(DcmController(s.robot, nominal, settings, std::make_unique<FailingSolver>()),
               std::invalid_argument);
  walk::FootstepPlan two = nominal;
  two.steps.resize(2);
  settings.later_steps = LaterSteps::kShift;
  EXPECT_THROW(DcmController(s.robot, two, settings, std::make_unique<FailingSolver>()),
               std::invalid_argument);
  settings.solver = "no_such_solver";
  EXPECT_THROW(MakeDcmController(s, nominal, settings, "test"), scenario::InputError);
}

}  // namespace
}  // namespace steplab::dcm
