// One closed-loop run of a scenario, to the report the output files are made
// of (sim/output_files.h): flags applied, pushes resolved, the controller run
// through the closed loop (sim/simulation.h) and, when it shows its QP, seen
// through a QpObserver (sim/qp_observer.h) for the back-ends that answered.
// This is the one tick pipeline: `steplab simulate|sweep|compare|export-qp`
// (cli/run_simulation.h adds the nominal plan and the controller factory),
// bench/closed_loop and tests/agreement all run through RunBuiltController.
// Nothing is written here.
#ifndef STEPLAB_SIM_RUN_H_
#define STEPLAB_SIM_RUN_H_

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lip/push.h"
#include "scenario/scenario.h"
#include "control/built_controller.h"
#include "control/controller.h"
#include "sim/qp_observer.h"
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
  std::string scenario_file;  // as given
  std::string scenario_name;  // its file name without directory and extension
  std::string controller;
  // The IS-MPC tail; the solver the controller was given by name (e.g.
  // "auto"; the flag or the scenario's solver key when the controller shows
  // no QP); the QP formulation it uses (BuiltController::formulation).
  std::optional<std::string> tail, solver, formulation;
  // Who made the run: steplab's version and git commit ("" when unknown),
  // set by the application (cli/version.h) before the files are written.
  std::string steplab_version, steplab_commit;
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

// The closed loop's configuration for the scenario: its robot, plant,
// control period, run length, verdict settings and pushes (ResolvePushes,
// same errors). What RunWithController simulates; for code that calls
// sim::Simulate itself (examples, tests, a downstream project).
SimulationConfig MakeSimulationConfig(const scenario::Scenario& scenario,
                                      const walk::FootstepPlan& nominal,
                                      const SimulateOverrides& flags = {});

// "x", "y" or the angle from +x in degrees.
std::string DirectionName(const Eigen::Vector2d& force_n);

using ProgressFn = std::function<void(double t_s, double t_end_s)>;

// Runs `controller` on the scenario from `nominal` (flags already applied).
RunReport RunWithController(const scenario::Scenario& scenario,
                            const walk::FootstepPlan& nominal, Controller& controller,
                            const SimulateOverrides& flags, const ProgressFn& progress = {});
// RunWithController for a built controller (a factory's or the caller's):
// when it shows its QP (built.qp), the run goes through a QpObserver that
// records the back-ends that answered (RunReport::solver_backends) and calls
// on_qp after each solved QP; before_tick is called before every Step (it
// may throw to stop the run). The report also takes the controller's tail,
// formulation and solver name from `built`. Allocates nothing per tick
// beyond what the callbacks do.
RunReport RunBuiltController(const scenario::Scenario& scenario,
                             const walk::FootstepPlan& nominal, control::BuiltController& built,
                             const SimulateOverrides& flags, const QpObserver::OnQp& on_qp = {},
                             const QpObserver::BeforeTick& before_tick = {},
                             const ProgressFn& progress = {});

}  // namespace steplab::sim

#endif  // STEPLAB_SIM_RUN_H_
