// One `steplab simulate` run, from a loaded scenario to the report the
// output files are made of: flags applied, nominal plan, pushes resolved,
// controller made, closed loop simulated. Nothing is written here.
#ifndef STEPLAB_SIM_RUN_H_
#define STEPLAB_SIM_RUN_H_

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lip/push.h"
#include "scenario/scenario.h"
#include "sim/controller.h"
#include "sim/simulate_overrides.h"
#include "sim/simulation.h"

namespace steplab::sim {

// The run's (first) push as summary.json describes it.
struct PushSummary {
  double force_n = 0;              // magnitude
  std::optional<std::string> direction;  // "x", "y" or degrees from +x ("45")
  std::optional<int> step;         // step-relative start
  std::optional<double> offset_s;  // step-relative start
  double duration_s = 0;
  std::optional<double> t_start_s;  // resolved absolute start
};

struct RunReport {
  std::string scenario_file;
  std::string controller;
  std::optional<std::string> tail, solver;
  scenario::PlantMode plant = scenario::PlantMode::kIdeal;
  PushSummary push;
  SimulationResult result;
  // The back-ends that solved the run's QPs (model::Solution::backend; with
  // "auto", the ones it picked), sorted; empty when the controller shows no QP.
  std::vector<std::string> solver_backends;
};

// Applies the plant and push flags to the scenario. With any --push-* flag
// the run has exactly one push: each field from its flag, else from the
// scenario's first push; a field neither gives is an error (direction
// defaults to x, offset to 0). Throws InputError ("command line: --flag: ...").
void ApplyOverrides(const SimulateOverrides& flags, scenario::Scenario* scenario);

// Resolves the scenario's pushes against the nominal plan; InputError when a
// push names a footstep the plan does not have, or starts (step-relative) at
// or after the end of the run (nominal.steps[0] + timing.ticks() periods), as
// an absolute start after the run already is (ValidateScenario). With push
// flags in `flags` the message names the flag that set the start.
std::vector<lip::TimedPush> ResolvePushes(const scenario::Scenario& scenario,
                                          const walk::FootstepPlan& nominal,
                                          const SimulateOverrides& flags = {});

// "x", "y" or the angle from +x in degrees.
std::string DirectionName(const Eigen::Vector2d& force_n);

using ProgressFn = std::function<void(double t_s, double t_end_s)>;

// Runs `controller` on the scenario from `nominal` (flags already applied).
RunReport RunWithController(const scenario::Scenario& scenario,
                            const walk::FootstepPlan& nominal, Controller& controller,
                            const SimulateOverrides& flags, const ProgressFn& progress = {});
// The whole run: nominal plan from the registered provider, controller from
// the registry (flags.controller, else the scenario's controller.name).
RunReport RunSimulation(const scenario::Scenario& scenario, const SimulateOverrides& flags,
                        const ProgressFn& progress = {});

}  // namespace steplab::sim

#endif  // STEPLAB_SIM_RUN_H_
