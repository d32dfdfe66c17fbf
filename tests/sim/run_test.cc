#include "sim/run.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "capture_point_controller.h"
#include "control/built_controller.h"
#include "model/solver.h"
#include "scenario/input_error.h"

namespace steplab::sim {
namespace {

const char* kScenario = R"(
robot: {preset: hrp4_seed}
walk: {start: [0, 0, 0], goal: [1, 0, 0], steps: 3}
plant: ideal
pushes:
  - {step: 3, offset_s: 0.15, duration_s: 0.1, force_n: [30, 0]}
timing: {control_period_s: 0.01, duration_s: 4.0}
)";

// Feet 0, 1 at x = 0; footsteps 2..4 land at 1.0, 1.5, 2.0 s.
walk::FootstepPlan WalkPlan() {
  walk::FootstepPlan plan = testing::StandingPlan();
  for (int j = 2; j <= 4; ++j) {
    walk::Footstep s = plan.steps[j % 2];
    s.position.x() = 0.05 * (j - 1);
    s.t_impact_s = 0.5 * j;
    plan.steps.push_back(s);
  }
  return plan;
}

std::string InputMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const scenario::InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(ApplyOverrides, PushFlagsReplaceTheScenarioPush) {
  scenario::Scenario s = scenario::ParseScenario(kScenario, "s.yaml");
  SimulateOverrides f;
  f.push_force_n = 50;
  f.push_direction = "y";
  ApplyOverrides(f, &s);
  ASSERT_EQ(s.pushes.size(), 1u);
  EXPECT_EQ(s.pushes[0].force_n, Eigen::Vector2d(0, 50));
  EXPECT_EQ(s.pushes[0].step, 3);           // from the scenario
  EXPECT_DOUBLE_EQ(s.pushes[0].offset_s, 0.15);
  EXPECT_DOUBLE_EQ(s.pushes[0].duration_s, 0.1);
  f = {};
  f.push_direction = "45";
  f.push_step = 2;
  f.push_offset_s = 0.2;
  f.push_duration_s = 0.05;
  f.plant = "physical";
  ApplyOverrides(f, &s);
  EXPECT_NEAR(s.pushes[0].force_n.x(), 50 / std::sqrt(2.0), 1e-12);
  EXPECT_EQ(s.pushes[0].step, 2);
  EXPECT_DOUBLE_EQ(s.pushes[0].offset_s, 0.2);
  EXPECT_EQ(s.plant, scenario::PlantMode::kPhysical);
  EXPECT_EQ(DirectionName(s.pushes[0].force_n), "45");
  EXPECT_EQ(DirectionName({0, 1}), "y");
  EXPECT_EQ(DirectionName({2, 0}), "x");
}

TEST(ApplyOverrides, BadFlagsNameTheFlag) {
  const scenario::Scenario base = scenario::ParseScenario(kScenario, "s.yaml");
  struct Case {
    std::function<void(SimulateOverrides&)> set;
    const char* fragment;
  };
  const Case cases[] = {
      {[](SimulateOverrides& f) { f.push_force_n = -1; }, "command line: --push-force: expected"},
      {[](SimulateOverrides& f) { f.push_force_n = NAN; }, "--push-force: expected"},
      {[](SimulateOverrides& f) { f.push_direction = "z"; },
       "--push-direction: expected x, y or an angle in degrees from +x, got 'z'"},
      {[](SimulateOverrides& f) { f.push_direction = "45deg"; }, "got '45deg'"},
      {[](SimulateOverrides& f) { f.push_step = 9; }, "--push-step: expected a footstep of the "
                                                      "walk, in [2, 4]"},
      {[](SimulateOverrides& f) { f.push_offset_s = -0.1; }, "--push-offset: expected"},
      {[](SimulateOverrides& f) { f.push_duration_s = 0; }, "--push-duration: expected"},
      {[](SimulateOverrides& f) { f.push_duration_s = 1e9; },
       "--push-duration: expected a number of seconds in (0, 100], got 1000000000"},
      {[](SimulateOverrides& f) { f.plant = "real"; }, "--plant: expected ideal|physical"},
      {[](SimulateOverrides& f) { f.horizon_s = INFINITY; }, "--horizon: expected"},
  };
  for (const Case& c : cases) {
    scenario::Scenario s = base;
    SimulateOverrides f;
    c.set(f);
    const std::string msg = InputMessage([&] { ApplyOverrides(f, &s); });
    EXPECT_NE(msg.find(c.fragment), std::string::npos) << msg;
  }
  // No push in the scenario: the flags must give force, step and duration.
  scenario::Scenario s = base;
  s.pushes.clear();
  SimulateOverrides f;
  f.push_force_n = 10;
  EXPECT_NE(InputMessage([&] { ApplyOverrides(f, &s); }).find("--push-step: expected"),
            std::string::npos);
}

TEST(RunWithController, ResolvesPushesAndSummarises) {
  const scenario::Scenario s = scenario::ParseScenario(kScenario, "s.yaml");
  const walk::FootstepPlan plan = WalkPlan();
  testing::CapturePointController controller(plan, s.robot.eta(), 3.0, 0.08, 0.08);
  SimulateOverrides f;
  f.solver = "closed_form";
  const RunReport r = RunWithController(s, plan, controller, f);
  EXPECT_EQ(r.controller, "capture_point");
  EXPECT_EQ(r.solver, "closed_form");
  EXPECT_FALSE(r.tail.has_value());
  EXPECT_EQ(r.plant, scenario::PlantMode::kIdeal);
  EXPECT_EQ(r.push.direction, "x");
  EXPECT_DOUBLE_EQ(*r.push.t_start_s, 1.0 + 0.15);  // footstep 2 lands at 1.0
  EXPECT_EQ(r.result.ticks, 400);
  EXPECT_FALSE(r.result.verdict.fell) << r.result.verdict.detail;

  // A step-relative push that would start after the 4 s run is refused (it
  // was credited in the summary though never applied), naming the key...
  scenario::Scenario late = s;
  late.pushes[0].offset_s = 3.5;  // 1.0 + 3.5 s > 4 s
  EXPECT_NE(InputMessage([&] { RunWithController(late, plan, controller, f); })
                .find("s.yaml: pushes[0].offset_s: expected a push that starts before the end "
                      "of the run at t = 4 s (footstep 2 lands at t = 1 s, so offset_s < 3 s)"),
            std::string::npos);
  // ... or the flag that set it.
  scenario::Scenario flagged = s;
  SimulateOverrides late_flag = f;
  late_flag.push_offset_s = 3.0;  // exactly the end: never applied either
  ApplyOverrides(late_flag, &flagged);
  EXPECT_NE(InputMessage([&] { RunWithController(flagged, plan, controller, late_flag); })
                .find("command line (with s.yaml): --push-offset: expected a push that starts "
                      "before the end of the run"),
            std::string::npos);

  scenario::Scenario bad = s;
  bad.pushes[0].step = 7;  // the plan has footsteps 0..4
  EXPECT_NE(InputMessage([&] { RunWithController(bad, plan, controller, f); })
                .find("s.yaml: pushes[0].step: expected a footstep of the nominal plan, in [2, 4]"),
            std::string::npos);
}

// A solver that only names itself (the QP of FakeQpController is never solved).
class NamedSolver : public model::Solver {
 public:
  const char* name() const override { return "auto"; }
  bool Supports(model::ProblemType) const override { return true; }
  model::SolveStatus Solve(model::Problem&, model::Solution* s) override { return s->status; }
};

// The capture-point controller showing a QP whose "solutions" name the
// back-end that answered: "dense" before t = 2 s, "pdas" after.
class FakeQpController : public testing::CapturePointController {
 public:
  using CapturePointController::CapturePointController;
  void Step(const PlantState& state, ControlCommand* command, double* log_values) override {
    CapturePointController::Step(state, command, log_values);
    solution.status = model::SolveStatus::kSolved;
    solution.backend = state.t_s < 2.0 ? "dense" : "pdas";
  }
  model::Problem problem;
  model::Solution solution;
};

TEST(RunBuiltController, ObservesTheQpAndNamesTheBackendsThatAnswered) {
  const scenario::Scenario s = scenario::ParseScenario(kScenario, "dir/s.yaml");
  const walk::FootstepPlan plan = WalkPlan();
  auto owned = std::make_unique<FakeQpController>(plan, s.robot.eta(), 3.0, 0.08, 0.08);
  FakeQpController& c = *owned;
  NamedSolver solver;
  BuiltController built(std::move(owned));
  built.qp = {&c.problem, &c.solution, &solver};
  built.formulation = "closed_form";
  int qps = 0, ticks_before = 0, last_qp_tick = -1;
  const RunReport r = RunBuiltController(
      s, plan, built, SimulateOverrides{},
      [&](int tick, const PlantState&, model::Problem& problem, const model::Solution& solution) {
        EXPECT_EQ(&problem, &c.problem);
        EXPECT_EQ(&solution, &c.solution);
        EXPECT_EQ(tick, last_qp_tick + 1);
        last_qp_tick = tick;
        ++qps;
      },
      [&](int tick, const PlantState&) { EXPECT_EQ(tick, ticks_before++); });
  EXPECT_EQ(r.result.ticks, 400);
  EXPECT_EQ(qps, 400);
  EXPECT_EQ(ticks_before, 400);
  EXPECT_EQ(r.solver_backends, (std::vector<std::string>{"dense", "pdas"}));  // sorted
  EXPECT_EQ(r.solver, "auto");            // the solver the controller was given
  EXPECT_EQ(r.formulation, "closed_form");
  EXPECT_EQ(r.scenario_file, "dir/s.yaml");
  EXPECT_EQ(r.scenario_name, "s");
}

TEST(RunBuiltController, WithoutAQpOnlyTicksAreObserved) {
  const scenario::Scenario s = scenario::ParseScenario(kScenario, "s.yaml");
  const walk::FootstepPlan plan = WalkPlan();
  BuiltController built(
      std::make_unique<testing::CapturePointController>(plan, s.robot.eta(), 3.0, 0.08, 0.08));
  struct Stop {};
  int ticks = 0;
  EXPECT_THROW(RunBuiltController(s, plan, built, SimulateOverrides{}, {},
                                  [&](int tick, const PlantState&) {
                                    if (tick == 10) throw Stop{};
                                    ++ticks;
                                  }),
               Stop);
  EXPECT_EQ(ticks, 10);
  const RunReport r = RunBuiltController(s, plan, built, SimulateOverrides{});
  EXPECT_TRUE(r.solver_backends.empty());
  // Asking for the QPs of a controller that shows none is an error, not silence.
  EXPECT_THROW(RunBuiltController(s, plan, built, SimulateOverrides{},
                                  [](int, const PlantState&, model::Problem&,
                                     const model::Solution&) {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace steplab::sim
