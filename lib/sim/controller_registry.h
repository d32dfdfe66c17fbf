// Controllers by name, so that `steplab simulate --controller NAME` finds
// controllers that live in other modules. A file
// lib/cli/<name>_controller_factory.cc (compiled into the steplab executable)
// registers one:
//
//   std::unique_ptr<sim::Controller> MakeDcm(const scenario::Scenario& s,
//       const walk::FootstepPlan& nominal, const sim::SimulateOverrides& flags) {...}
//   STEPLAB_REGISTER_CONTROLLER(dcm, MakeDcm);
//
// Factories read their own scenario section (s.ControllerSection("dcm")) with
// scenario::YamlReader and throw scenario::InputError for bad settings or
// flags (exit status 2).
#ifndef STEPLAB_SIM_CONTROLLER_REGISTRY_H_
#define STEPLAB_SIM_CONTROLLER_REGISTRY_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "scenario/scenario.h"
#include "sim/controller.h"
#include "sim/simulate_overrides.h"
#include "walk/footstep_plan.h"

namespace steplab::sim {

using ControllerFactory = std::function<std::unique_ptr<Controller>(
    const scenario::Scenario&, const walk::FootstepPlan& nominal_plan,
    const SimulateOverrides& flags)>;

// Throws std::invalid_argument for an empty name or a name registered twice.
void RegisterControllerFactory(const std::string& name, ControllerFactory factory);
bool HasControllerFactory(const std::string& name);
std::vector<std::string> RegisteredControllers();  // sorted
// Throws scenario::InputError ("command line: --controller: expected one of
// ..., got ...") for a name nobody registered.
std::unique_ptr<Controller> MakeController(const std::string& name,
                                           const scenario::Scenario& scenario,
                                           const walk::FootstepPlan& nominal_plan,
                                           const SimulateOverrides& flags);

struct ControllerRegistrar {
  ControllerRegistrar(const char* name, ControllerFactory factory) {
    RegisterControllerFactory(name, std::move(factory));
  }
};

}  // namespace steplab::sim

#define STEPLAB_REGISTER_CONTROLLER(name, factory)                            \
  static const ::steplab::sim::ControllerRegistrar steplab_controller_##name( \
      #name, factory)

#endif  // STEPLAB_SIM_CONTROLLER_REGISTRY_H_
