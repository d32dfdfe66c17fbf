// The application's registries (cli/controller_registry.h,
// cli/plan_provider.h) in a process that links steplab::cli: the built-in
// controllers and planner are there without anyone naming them (the static
// library keeps them, cli/builtins.h), a controller registered here joins
// them and runs through cli::RunSimulation.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "../sim/capture_point_controller.h"
#include "cli/controller_registry.h"
#include "cli/plan_provider.h"
#include "cli/run_simulation.h"
#include "cli/version.h"
#include "scenario/input_error.h"
#include "scenario/scenario.h"

namespace steplab::cli {
namespace {

const char* kScenario = R"(
robot: {preset: hrp4_seed}
walk: {start: [0, 0, 0], goal: [1, 0, 0], steps: 3}
plant: ideal
timing: {control_period_s: 0.01, duration_s: 3.0}
)";

std::string InputMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const scenario::InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

BuiltController MakeCapturePoint(const scenario::Scenario& s, const walk::FootstepPlan& plan,
                                 const SimulateOverrides&) {
  return std::make_unique<sim::testing::CapturePointController>(plan, s.robot.eta(), 3.0,
                                                                s.robot.d_zx_m, s.robot.d_zy_m);
}

TEST(Registries, BuiltInsAreLinkedAndARegisteredControllerJoinsThem) {
  EXPECT_TRUE(HasControllerFactory("dcm"));
  EXPECT_TRUE(HasControllerFactory("ismpc"));
  EXPECT_TRUE(HasPlanProvider());
  RegisterControllerFactory("capture_point", MakeCapturePoint);
  EXPECT_THROW(RegisterControllerFactory("capture_point", MakeCapturePoint),
               std::invalid_argument);
  EXPECT_EQ(RegisteredControllers(),
            (std::vector<std::string>{"capture_point", "dcm", "ismpc"}));

  const scenario::Scenario s = scenario::ParseScenario(kScenario, "s.yaml");
  SimulateOverrides f;
  f.controller = "mpc";
  EXPECT_NE(InputMessage([&] { RunSimulation(s, f); })
                .find("command line: --controller: expected one of capture_point|dcm|ismpc, "
                      "got 'mpc'"),
            std::string::npos);

  f.controller = "capture_point";
  const sim::RunReport r = RunSimulation(s, f);
  EXPECT_EQ(r.controller, "capture_point");
  EXPECT_EQ(r.result.nominal.size(), 5);  // the built-in planner: 2 initial feet + 3 steps
  EXPECT_FALSE(r.result.verdict.fell) << r.result.verdict.detail;
  EXPECT_EQ(r.steplab_version, SteplabVersion());
  EXPECT_EQ(r.steplab_commit, SteplabGitCommit());
  // Only one planner: the built-in one is registered.
  EXPECT_THROW(RegisterPlanProvider("again", [](const scenario::Scenario&) {
                 return walk::FootstepPlan();
               }),
               std::invalid_argument);
}

TEST(Version, IsTheProjectVersion) {
  EXPECT_STRNE(SteplabVersion(), "unknown");
  EXPECT_NE(VersionText().find(std::string("steplab ") + SteplabVersion()), std::string::npos);
}

}  // namespace
}  // namespace steplab::cli
