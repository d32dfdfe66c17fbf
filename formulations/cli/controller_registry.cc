#include "cli/controller_registry.h"

#include "cli/multibody_simulation.h"

#include <map>
#include <stdexcept>

#include "cli/builtins.h"
#include "scenario/input_error.h"

namespace steplab::cli {
namespace {

std::map<std::string, ControllerFactory>& Registry() {
  static std::map<std::string, ControllerFactory> registry;
  return registry;
}

}  // namespace

void RegisterControllerFactory(const std::string& name, ControllerFactory factory) {
  if (name.empty() || !factory) {
    throw std::invalid_argument("RegisterControllerFactory: empty name or factory");
  }
  if (!Registry().emplace(name, std::move(factory)).second) {
    throw std::invalid_argument("RegisterControllerFactory: '" + name + "' registered twice");
  }
}

bool HasControllerFactory(const std::string& name) {
  LinkBuiltins();
  return Registry().count(name) > 0;
}

std::vector<std::string> RegisteredControllers() {
  LinkBuiltins();
  std::vector<std::string> names;
  for (const auto& kv : Registry()) names.push_back(kv.first);
  return names;
}

BuiltController BuildController(const std::string& name, const scenario::Scenario& scenario,
                                const walk::FootstepPlan& nominal_plan,
                                const SimulateOverrides& flags) {
  LinkBuiltins();
  EnableMultibodyPlant();  // sim::Simulate can run PlantMode::kMujoco
  const auto it = Registry().find(name);
  if (it == Registry().end()) {
    std::string known;
    for (const auto& n : RegisteredControllers()) known += (known.empty() ? "" : "|") + n;
    throw scenario::InputError(
        "command line: --controller: expected " +
        (known.empty() ? std::string("a controller, but none is built into this steplab")
                       : "one of " + known) +
        ", got '" + name + "'");
  }
  BuiltController built = it->second(scenario, nominal_plan, flags);
  if (!built.controller) {
    throw std::runtime_error("controller factory '" + name + "' returned nothing");
  }
  return built;
}

std::unique_ptr<Controller> MakeController(const std::string& name,
                                           const scenario::Scenario& scenario,
                                           const walk::FootstepPlan& nominal_plan,
                                           const SimulateOverrides& flags) {
  return BuildController(name, scenario, nominal_plan, flags).controller;
}

}  // namespace steplab::cli
