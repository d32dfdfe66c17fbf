// The IS-MPC settings `steplab simulate --controller ismpc` runs with
// (formulations/cli/ismpc_controller_factory.cc registers the controller), for code
// that needs them without building the controller (bench/ismpc).
#ifndef STEPLAB_CLI_ISMPC_CONTROLLER_FACTORY_H_
#define STEPLAB_CLI_ISMPC_CONTROLLER_FACTORY_H_

#include "ismpc/ismpc_settings.h"
#include "scenario/scenario.h"
#include "sim/simulate_overrides.h"

namespace steplab::cli {

// The scenario's controller.ismpc section (ismpc/ismpc_settings.h),
// overridden by --tail, --horizon, --preview, --formulation,
// --timing-adaptation and --solver, validated. The sampling time is the
// scenario's control period unless the section sets it (then it must be
// equal). Bad values: scenario::InputError naming the flag or key.
ismpc::IsmpcSettings IsmpcSettingsFromScenario(const scenario::Scenario& s,
                                               const sim::SimulateOverrides& flags);

}  // namespace steplab::cli

#endif  // STEPLAB_CLI_ISMPC_CONTROLLER_FACTORY_H_
