// One `steplab simulate` run from a loaded scenario (flags not yet applied
// to it): the nominal plan from the registered plan provider
// (cli/plan_provider.h), the controller from the registry
// (cli/controller_registry.h; flags.controller, else the scenario's
// controller.name), then the one tick pipeline, sim::RunBuiltController
// (sim/run.h). The report carries steplab's version and commit
// (cli/version.h). Nothing is written here.
#ifndef STEPLAB_CLI_RUN_SIMULATION_H_
#define STEPLAB_CLI_RUN_SIMULATION_H_

#include "scenario/scenario.h"
#include "sim/run.h"
#include "sim/simulate_overrides.h"

namespace steplab::cli {

// Throws scenario::InputError for an unknown controller (naming the flag or
// the scenario's controller.name) or a push the plan does not have, before
// the controller is built.
sim::RunReport RunSimulation(const scenario::Scenario& scenario,
                             const sim::SimulateOverrides& flags,
                             const sim::ProgressFn& progress = {});

// Sets report->steplab_version and steplab_commit (cli/version.h).
void StampVersion(sim::RunReport* report);

}  // namespace steplab::cli

#endif  // STEPLAB_CLI_RUN_SIMULATION_H_
