// Controllers by name, so that `steplab simulate|compare|sweep|export-qp
// --controller NAME` finds controllers that live in other modules. A file
// formulations/cli/<name>_controller_factory.cc (part of steplab::cli)
// registers one, and so may a downstream executable that links steplab::cli
// and calls cli::Main (cli/main.h; tests/install/downstream/my_controller.cc):
//
//   control::BuiltController MakeDcm(const scenario::Scenario& s,
//       const walk::FootstepPlan& nominal, const sim::SimulateOverrides& flags) {...}
//   STEPLAB_REGISTER_CONTROLLER(dcm, MakeDcm);
//
// Factories read their own scenario section (s.ControllerSection("dcm")) with
// scenario::YamlReader and throw scenario::InputError for bad settings or
// flags (exit status 2). Besides the controller, a factory may show its QP
// (BuiltController::qp), so that tools which look at every QP a controller
// solves (`steplab export-qp`, bench/closed_loop, tests/agreement; see
// sim/qp_observer.h) build it with the same factory as `steplab simulate`.
// The built-in factories (dcm, ismpc) are always linked in: every function
// here calls cli::LinkBuiltins (cli/builtins.h), so a static libsteplab_cli.a
// does not lose them. A downstream factory is registered by the macro in the
// downstream's own object file, which its executable links anyway.
#ifndef STEPLAB_CLI_CONTROLLER_REGISTRY_H_
#define STEPLAB_CLI_CONTROLLER_REGISTRY_H_

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "model/problem.h"
#include "model/solution.h"
#include "model/solver.h"
#include "scenario/scenario.h"
#include "control/built_controller.h"
#include "control/controller.h"
#include "sim/simulate_overrides.h"
#include "walk/footstep_plan.h"

namespace steplab::cli {

using control::BuiltController;
using control::Controller;
using control::QpAccess;
using sim::SimulateOverrides;

using ControllerFactory = std::function<BuiltController(
    const scenario::Scenario&, const walk::FootstepPlan& nominal_plan,
    const SimulateOverrides& flags)>;

// Throws std::invalid_argument for an empty name or a name registered twice.
void RegisterControllerFactory(const std::string& name, ControllerFactory factory);
bool HasControllerFactory(const std::string& name);
std::vector<std::string> RegisteredControllers();  // sorted
// Throws scenario::InputError ("command line: --controller: expected one of
// ..., got ...") for a name nobody registered, std::runtime_error when the
// factory returns no controller.
BuiltController BuildController(const std::string& name, const scenario::Scenario& scenario,
                                const walk::FootstepPlan& nominal_plan,
                                const SimulateOverrides& flags);
// BuildController(...).controller.
std::unique_ptr<Controller> MakeController(const std::string& name,
                                           const scenario::Scenario& scenario,
                                           const walk::FootstepPlan& nominal_plan,
                                           const SimulateOverrides& flags);

struct ControllerRegistrar {
  ControllerRegistrar(const char* name, ControllerFactory factory) {
    RegisterControllerFactory(name, std::move(factory));
  }
};

}  // namespace steplab::cli

#define STEPLAB_REGISTER_CONTROLLER(name, factory)                            \
  extern "C" void steplab_cli_link_controller_##name() {}                     \
  static const ::steplab::cli::ControllerRegistrar steplab_controller_##name( \
      #name, factory)

#endif  // STEPLAB_CLI_CONTROLLER_REGISTRY_H_
