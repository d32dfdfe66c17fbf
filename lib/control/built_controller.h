// A controller together with the QP it solves, as a controller factory
// (cli/controller_registry.h) or a benchmark builds it. The QP is shown so
// that tools which look at every QP a controller solves (sim/qp_observer.h:
// `steplab export-qp`, the run summaries' back-ends, bench/, tests/agreement)
// work for any controller that exposes one.
#ifndef STEPLAB_CONTROL_BUILT_CONTROLLER_H_
#define STEPLAB_CONTROL_BUILT_CONTROLLER_H_

#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>

#include "control/controller.h"
#include "model/problem.h"
#include "model/solution.h"
#include "model/solver.h"

namespace steplab::control {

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
  // The QP formulation it uses (summary.json "formulation": IS-MPC's
  // condensed|sparse|offset, or the controller's own word); nullopt if none.
  std::optional<std::string> formulation;
};

}  // namespace steplab::control

namespace steplab::sim {
using control::BuiltController;
using control::QpAccess;
}  // namespace steplab::sim

#endif  // STEPLAB_CONTROL_BUILT_CONTROLLER_H_
