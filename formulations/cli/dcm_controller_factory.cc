// Registers the DCM three-layer controller with the step adapter
// (formulations/dcm, docs/dcm-controller.md) as `--controller dcm`:
// settings from the scenario's controller.dcm section, --solver NAME
// overriding its `solver:` (dcm/dcm_from_scenario.h). IS-MPC-only flags
// (--tail, --horizon, --preview, --formulation, --timing-adaptation) are
// errors with this controller, never silently ignored. Shows the step
// adapter's QP (control::BuiltController::qp; none with adapt_steps: false).
#include <memory>
#include <string>

#include "dcm/dcm_from_scenario.h"
#include "scenario/input_error.h"
#include "cli/controller_registry.h"

namespace steplab::cli {
namespace {

void RejectFlag(bool given, const char* flag) {
  if (given) {
    throw scenario::InputError(std::string("command line: ") + flag +
                               ": expected no value with --controller dcm (an IS-MPC option)");
  }
}

control::BuiltController MakeDcm(const scenario::Scenario& s, const walk::FootstepPlan& nominal,
                             const sim::SimulateOverrides& flags) {
  RejectFlag(flags.tail.has_value(), "--tail");
  RejectFlag(flags.horizon_s.has_value(), "--horizon");
  RejectFlag(flags.preview_s.has_value(), "--preview");
  RejectFlag(flags.formulation.has_value(), "--formulation");
  RejectFlag(flags.timing_adaptation.has_value(), "--timing-adaptation");
  std::unique_ptr<dcm::DcmController> controller = dcm::MakeDcmController(s, nominal, flags.solver);
  control::BuiltController built;
  if (dcm::StepAdapter* adapter = controller->step_adapter()) {
    built.qp.problem = &adapter->problem();
    built.qp.solution = &adapter->solution();
    built.qp.solver = &adapter->solver();
    built.formulation = "step_adapter";  // its one QP (docs/dcm-controller.md)
  }
  built.controller = std::move(controller);
  return built;
}

}  // namespace
}  // namespace steplab::cli

STEPLAB_REGISTER_CONTROLLER(dcm, steplab::cli::MakeDcm);
