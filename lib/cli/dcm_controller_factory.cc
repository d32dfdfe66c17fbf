// Registers the DCM three-layer controller with the step adapter
// (formulations/dcm, docs/dcm-controller.md) as `--controller dcm`:
// settings from the scenario's controller.dcm section, --solver NAME
// overriding its `solver:` (dcm/dcm_from_scenario.h). IS-MPC-only flags
// (--tail, --horizon, --preview, --formulation, --timing-adaptation) are
// errors with this controller, never silently ignored.
#include <memory>
#include <string>

#include "dcm/dcm_from_scenario.h"
#include "scenario/input_error.h"
#include "sim/controller_registry.h"

namespace steplab::cli {
namespace {

void RejectFlag(bool given, const char* flag) {
  if (given) {
    throw scenario::InputError(std::string("command line: ") + flag +
                               ": expected no value with --controller dcm (an IS-MPC option)");
  }
}

std::unique_ptr<sim::Controller> MakeDcm(const scenario::Scenario& s,
                                         const walk::FootstepPlan& nominal,
                                         const sim::SimulateOverrides& flags) {
  RejectFlag(flags.tail.has_value(), "--tail");
  RejectFlag(flags.horizon_s.has_value(), "--horizon");
  RejectFlag(flags.preview_s.has_value(), "--preview");
  RejectFlag(flags.formulation.has_value(), "--formulation");
  RejectFlag(flags.timing_adaptation.has_value(), "--timing-adaptation");
  return dcm::MakeDcmController(s, nominal, flags.solver);
}

}  // namespace
}  // namespace steplab::cli

STEPLAB_REGISTER_CONTROLLER(dcm, steplab::cli::MakeDcm);
