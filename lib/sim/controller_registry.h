// Controllers by name, so that `steplab simulate --controller NAME` finds
// controllers that live in other modules. A file
// lib/cli/<name>_controller_factory.cc (compiled into the steplab executable)
// registers one:
//
//   sim::BuiltController MakeDcm(const scenario::Scenario& s,
//       const walk::FootstepPlan& nominal, const sim::SimulateOverrides& flags) {...}
//   STEPLAB_REGISTER_CONTROLLER(dcm, MakeDcm);
//
// Factories read their own scenario section (s.ControllerSection("dcm")) with
// scenario::YamlReader and throw scenario::InputError for bad settings or
// flags (exit status 2). Besides the controller, a factory may show its QP
// (BuiltController::qp), so that tools which look at every QP a controller
// solves (`steplab export-qp`, bench/closed_loop, tests/agreement; see
// sim/qp_observer.h) build it with the same factory as `steplab simulate`.
#ifndef STEPLAB_SIM_CONTROLLER_REGISTRY_H_
#define STEPLAB_SIM_CONTROLLER_REGISTRY_H_

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "model/problem.h"
#include "model/solution.h"
#include "model/solver.h"
#include "scenario/scenario.h"
#include "sim/controller.h"
#include "sim/simulate_overrides.h"
#include "walk/footstep_plan.h"

namespace steplab::sim {

// The QP a controller solves, owned by the controller (valid while it lives):
// after a Step whose command status is not kNotSolved, `problem` holds that
// tick's values as the solver got them and `solution` the solver's answer.
// All null for a controller without a QP (or with it switched off).
struct QpAccess {
  model::Problem* problem = nullptr;
  const model::Solution* solution = nullptr;
  const model::Solver* solver = nullptr;  // the one given by name (e.g. "auto")
  bool available() const { return problem != nullptr && solution != nullptr; }
};

// What a factory builds.
struct BuiltController {
  BuiltController() = default;
  // A controller alone, without QP access or settings to report (implicit, so
  // that a factory may simply return its std::unique_ptr<SomeController>).
  template <typename C, typename = std::enable_if_t<std::is_base_of_v<Controller, C>>>
  BuiltController(std::unique_ptr<C> c)  // NOLINT(google-explicit-constructor)
      : controller(std::move(c)) {}

  std::unique_ptr<Controller> controller;
  QpAccess qp;
  // The IS-MPC tail the controller uses (summary.json "tail"), whether or
  // not --tail or the scenario gave it; nullopt for a controller without one.
  std::optional<std::string> tail;
};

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

}  // namespace steplab::sim

#define STEPLAB_REGISTER_CONTROLLER(name, factory)                            \
  static const ::steplab::sim::ControllerRegistrar steplab_controller_##name( \
      #name, factory)

#endif  // STEPLAB_SIM_CONTROLLER_REGISTRY_H_
