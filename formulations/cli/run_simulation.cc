#include "cli/run_simulation.h"

#include <string>

#include "cli/controller_registry.h"
#include "cli/multibody_simulation.h"
#include "cli/plan_provider.h"
#include "cli/version.h"
#include "scenario/input_error.h"

namespace steplab::cli {
namespace {

std::string KnownControllers() {
  std::string known;
  for (const auto& n : RegisteredControllers()) known += (known.empty() ? "" : "|") + n;
  return known;
}

}  // namespace

void StampVersion(sim::RunReport* report) {
  report->steplab_version = SteplabVersion();
  report->steplab_commit = SteplabGitCommit();
}

sim::RunReport RunSimulation(const scenario::Scenario& s, const sim::SimulateOverrides& flags,
                             const sim::ProgressFn& progress) {
  sim::SimulateOverrides f = flags;
  if (f.controller.empty()) f.controller = s.default_controller;
  if (f.controller.empty()) {
    const std::string known = KnownControllers();
    throw scenario::InputError("command line: --controller: expected a controller (" +
                               (known.empty() ? std::string("none is built in") : known) +
                               "; or controller.name in " + s.file + "), got nothing");
  }
  if (!HasControllerFactory(f.controller)) {  // the clear error before planning
    if (flags.controller.empty()) {
      const std::string known = KnownControllers();
      throw scenario::InputError(s.file + ": controller.name: expected " +
                                 (known.empty() ? std::string("a controller built into steplab "
                                                              "(none is)")
                                                : "one of " + known) +
                                 ", got '" + f.controller + "'");
    }
    MakeController(f.controller, s, walk::FootstepPlan(), f);
  }
  const scenario::Scenario sp = ScenarioForPlant(s, f);  // the robot's LIP on mujoco
  const walk::FootstepPlan nominal = NominalPlan(sp);
  sim::ResolvePushes(sp, nominal, f);  // input errors before the controller is built
  BuiltController built = BuildController(f.controller, sp, nominal, f);
  sim::RunReport report = sim::RunBuiltController(sp, nominal, built, f, {}, {}, progress);
  StampVersion(&report);
  return report;
}

}  // namespace steplab::cli
