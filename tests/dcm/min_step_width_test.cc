// The tick hook of the DCM controller's step adapter on a closed loop: a
// minimum step width (min_step_width.h) on the seed's lateral push.
#include <utility>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "dcm/dcm_controller.h"
#include "dcm/dcm_from_scenario.h"
#include "footsteps/scenario_planning.h"
#include "min_step_width.h"
#include "scenario/scenario.h"
#include "scenario/yaml_reader.h"
#include "sim/run.h"

namespace steplab::dcm {
namespace {

std::string ScenarioPath(const std::string& name) {
  return std::string(STEPLAB_SOURCE_DIR) + "/examples/scenarios/" + name + ".yaml";
}

struct ClosedLoop {
  std::unique_ptr<DcmController> controller;
  sim::RunReport report;
};

// The scenario's closed loop with the defaults (solver dense), with a
// minimum step width of w_min_m when > 0.
ClosedLoop Simulate(const std::string& name, scenario::PlantMode plant, double w_min_m) {
  scenario::Scenario s = scenario::LoadScenario(ScenarioPath(name));
  s.plant = plant;
  const walk::FootstepPlan nominal = footsteps::PlanScenario(s).plan;
  scenario::YamlReader reader(s.ControllerSection("dcm"), s.file, "controller.dcm");
  DcmSettings settings = ParseDcmSettings(reader, s.robot);
  settings.solver = "dense";
  ClosedLoop run;
  run.controller = MakeDcmController(s, nominal, settings, "test");
  if (w_min_m > 0) testing::AddMinStepWidth(run.controller.get(), w_min_m);
  sim::SimulateOverrides flags;
  flags.controller = "dcm";
  run.report = sim::RunWithController(s, nominal, *run.controller, flags);
  return run;
}

// The smallest width over footsteps 2.. of the executed plan [m].
double MinWidth(const walk::FootstepPlan& executed) {
  double w = 1e300;
  for (int j = 2; j < executed.size(); ++j) w = std::min(w, testing::StepWidth(executed, j));
  return w;
}

// w_min is taken from the plain run, not tuned to pass: with the default
// stance region (|r_T,y ∓ ℓ| ≤ d_a,y/2 = 0.025 m, ℓ = 0.2 m) no step is ever
// narrower than 0.175 m, and the plain run puts the pushed step there (the
// seed's "narrower" step); 0.19 m lies between that edge and the nominal
// 0.2 m, so it binds on that step and leaves the nominal ones alone.
constexpr double kMinWidth_m = 0.19;
constexpr double kTolerance_m = 1e-3;

TEST(DcmMinStepWidth, LateralPushKeepsEveryStepAtLeastTheMinimumWide) {
  const ClosedLoop plain = Simulate("seed_push_lateral", scenario::PlantMode::kIdeal, 0);
  const ClosedLoop wide = Simulate("seed_push_lateral", scenario::PlantMode::kIdeal, kMinWidth_m);
  const sim::SimulationResult& p = plain.report.result;
  const sim::SimulationResult& w = wide.report.result;
  std::printf("min executed step width [m]: plain %.4f, with w_min %.3f: %.4f\n",
              MinWidth(p.executed), kMinWidth_m, MinWidth(w.executed));
  // Without the constraint the pushed step is narrower than w_min.
  EXPECT_TRUE(p.verdict.recovered) << p.verdict.detail;
  EXPECT_GT(p.plan_change.steps_adapted, 0);
  EXPECT_LT(MinWidth(p.executed), kMinWidth_m - kTolerance_m);
  // With it every executed step is at least w_min wide, the adapter still
  // adapts (the push is caught by the length and timing), and the robot
  // recovers.
  EXPECT_TRUE(w.verdict.recovered) << w.verdict.detail;
  EXPECT_FALSE(w.verdict.fell);
  EXPECT_GT(w.plan_change.steps_adapted, 0);
  EXPECT_EQ(wide.controller->stats().adapter_failures, 0);
  EXPECT_EQ(w.qp_failures, 0);
  for (int j = 2; j < w.executed.size(); ++j) {
    EXPECT_GE(testing::StepWidth(w.executed, j), kMinWidth_m - kTolerance_m) << "footstep " << j;
  }
}

TEST(DcmTickHook, IsCalledOnceBeforeEverySolveWithTheTicksValues) {
  scenario::Scenario s = scenario::LoadScenario(ScenarioPath("seed_push_sagittal"));
  const walk::FootstepPlan nominal = footsteps::PlanScenario(s).plan;
  scenario::YamlReader reader(s.ControllerSection("dcm"), s.file, "controller.dcm");
  DcmSettings settings = ParseDcmSettings(reader, s.robot);
  settings.solver = "dense";
  auto controller = MakeDcmController(s, nominal, settings, "test");
  int calls = 0, bad = 0;
  const model::Problem* adapter_problem = &controller->step_adapter()->problem();
  controller->SetTickHook([&](const DcmController& c, model::Problem& problem) {
    ++calls;
    const StepAdapterTick& tick = c.adapter_tick();
    const StepAdapter& a = *c.step_adapter();
    const bool ok =
        &problem == adapter_problem && c.stats().adapter_solves == calls - 1 &&  // before the solve
        tick.landing_step == tick.stance_step + 1 && tick.stance_step >= 1 &&
        tick.stance.position == c.plan().steps[tick.stance_step].position &&
        tick.landing_foot == c.plan().steps[tick.landing_step].foot &&
        tick.landing_foot != tick.stance.foot &&
        // steplab's values of this tick are written: the stance frame and
        // the timing window
        a.stance_origin() == tick.stance.position &&
        a.ToStanceFrame(tick.stance.position).norm() == 0.0 &&
        std::as_const(problem).linear_constraint("step_timing").lower()(0) == a.result().sigma_min &&
        c.adapter_input().t_s == tick.t_s;
    if (!ok) ++bad;
  });
  sim::SimulateOverrides flags;
  flags.controller = "dcm";
  const sim::RunReport report = sim::RunWithController(s, nominal, *controller, flags);
  EXPECT_GT(calls, 300);
  EXPECT_EQ(calls, controller->stats().adapter_solves);
  EXPECT_EQ(bad, 0);
  EXPECT_TRUE(report.result.verdict.recovered);
}

TEST(DcmTickHook, NeedsTheAdapter) {
  scenario::Scenario s = scenario::LoadScenario(ScenarioPath("seed_nominal"));
  const walk::FootstepPlan nominal = footsteps::PlanScenario(s).plan;
  scenario::YamlReader reader(s.ControllerSection("dcm"), s.file, "controller.dcm");
  DcmSettings settings = ParseDcmSettings(reader, s.robot);
  settings.solver = "dense";
  settings.adapt_steps = false;
  auto controller = MakeDcmController(s, nominal, settings, "test");
  EXPECT_EQ(controller->step_adapter(), nullptr);
  EXPECT_THROW(controller->SetTickHook([](const DcmController&, model::Problem&) {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace steplab::dcm
