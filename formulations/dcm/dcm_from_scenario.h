// The DCM controller of a scenario file: settings from controller.dcm
// (dcm_settings.h), the step adapter's solver made by name through the solver
// registry (solvers/registry.h: "ipopt", "dense", "sparse", "auto", any
// back-end registered there), and the later footsteps replanned by the
// footstep planner (formulations/footsteps: greedy search towards the
// scenario's goal, from the adapted step) unless later_steps is `shift`.
// formulations/cli/dcm_controller_factory.cc registers it as `--controller dcm`.
#ifndef STEPLAB_DCM_DCM_FROM_SCENARIO_H_
#define STEPLAB_DCM_DCM_FROM_SCENARIO_H_

#include <memory>
#include <optional>
#include <string>

#include "dcm/dcm_controller.h"
#include "model/solver.h"
#include "scenario/scenario.h"
#include "walk/footstep_plan.h"

namespace steplab::dcm {

// `solver_override` (the --solver flag) replaces controller.dcm.solver.
// Throws scenario::InputError for bad settings or an unknown solver / bad
// solver options (the message names the key or the flag).
std::unique_ptr<DcmController> MakeDcmController(
    const scenario::Scenario& scenario, const walk::FootstepPlan& nominal,
    const std::optional<std::string>& solver_override = std::nullopt);

// The same with settings given (e.g. changed in code after parsing).
std::unique_ptr<DcmController> MakeDcmController(const scenario::Scenario& scenario,
                                                 const walk::FootstepPlan& nominal,
                                                 const DcmSettings& settings,
                                                 const std::string& solver_source);

// The same with the step adapter's solver given (e.g. a recording wrapper in
// bench/step_adapter); null only when settings.adapt_steps is false.
std::unique_ptr<DcmController> MakeDcmController(const scenario::Scenario& scenario,
                                                 const walk::FootstepPlan& nominal,
                                                 const DcmSettings& settings,
                                                 std::unique_ptr<model::Solver> solver);

}  // namespace steplab::dcm

#endif  // STEPLAB_DCM_DCM_FROM_SCENARIO_H_
