// Registers the DCM three-layer controller with the step adapter
// (formulations/dcm, docs/dcm-controller.md) as `--controller dcm`.
//
// Settings: the scenario's controller.dcm section (dcm/dcm_settings.h);
// --solver NAME overrides its `solver:`. The solver is made by name through
// the registry (solvers/registry.h), so any back-end registered there can
// solve the step adapter. Later footsteps are replanned by the footstep
// planner (formulations/footsteps, greedy, towards the scenario's goal)
// unless controller.dcm.replanning.later_steps is `shift`. IS-MPC-only flags
// (--tail, --horizon, --preview, --formulation, --timing-adaptation) are
// errors with this controller, never silently ignored.
#include <memory>
#include <stdexcept>
#include <string>

#include "dcm/dcm_controller.h"
#include "dcm/dcm_settings.h"
#include "footsteps/planner.h"
#include "footsteps/scenario_planning.h"
#include "scenario/input_error.h"
#include "scenario/scenario.h"
#include "scenario/yaml_reader.h"
#include "sim/controller_registry.h"
#include "solvers/registry.h"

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

  scenario::YamlReader reader(s.ControllerSection("dcm"), s.file, "controller.dcm");
  dcm::DcmSettings settings = dcm::ParseDcmSettings(reader, s.robot);
  std::string where = s.file + ": controller.dcm.solver";
  if (flags.solver) {
    settings.solver = *flags.solver;
    where = "command line: --solver";
  }
  std::unique_ptr<model::Solver> solver;
  if (settings.adapt_steps) {
    try {
      solver = solvers::MakeSolver(settings.solver, settings.solver_options);
    } catch (const std::invalid_argument& e) {
      throw scenario::InputError(where + ": " + e.what());
    }
  }

  dcm::LaterStepsPlanner planner;
  if (settings.later_steps == dcm::LaterSteps::kPlanner) {
    auto footstep_planner = std::make_shared<footsteps::FootstepPlanner>(
        footsteps::PlannerSettingsFromScenario(s));
    const footsteps::WalkRequest walk = footsteps::WalkFromScenario(s);
    planner = [footstep_planner, walk](const walk::FootstepPlan& plan, int last_kept) {
      return footstep_planner->Replan(plan, last_kept, walk, footsteps::TimingMethod::kGreedy).plan;
    };
  }
  return std::make_unique<dcm::DcmController>(s.robot, nominal, settings, std::move(solver),
                                              std::move(planner), s.timing.control_period_s);
}

}  // namespace
}  // namespace steplab::cli

STEPLAB_REGISTER_CONTROLLER(dcm, steplab::cli::MakeDcm);
