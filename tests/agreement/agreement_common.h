// Shared by the agreement tests: a seed scenario, its nominal plan (as
// `steplab simulate` gets it: footsteps::PlanScenario, formulations/cli/plan_command.cc)
// and one closed-loop run with the controller the `steplab simulate` factory
// builds, run by the tick pipeline sim::RunBuiltController (every QP seen
// through its sim::QpObserver).
#ifndef STEPLAB_TESTS_AGREEMENT_AGREEMENT_COMMON_H_
#define STEPLAB_TESTS_AGREEMENT_AGREEMENT_COMMON_H_

#include <chrono>
#include <optional>
#include <set>
#include <string>

#include "footsteps/scenario_planning.h"
#include "model/solution.h"
#include "scenario/scenario.h"
#include "cli/controller_registry.h"
#include "sim/qp_observer.h"
#include "sim/run.h"
#include "sim/simulate_overrides.h"
#include "solvers/registry.h"

namespace steplab::agreement {

inline scenario::Scenario SeedScenario(const std::string& stem) {
  return scenario::LoadScenario(std::string(STEPLAB_SOURCE_DIR) + "/examples/scenarios/" + stem +
                                ".yaml");
}

// What one run did, QP by QP.
struct ObservedRun {
  sim::RunReport report;
  std::optional<std::string> tail;      // BuiltController::tail
  std::string solver_name;              // the solver the controller was given
  int qps = 0;                          // solves seen by the observer
  std::set<std::string> auto_backends;  // solvers::AutoSolverName of each QP
  std::set<std::string> solver_statuses;  // the back-end's status names
  double wall_time_s = 0;               // of the whole run, controller included
};

// `steplab simulate SCENARIO --controller C --solver S [--formulation F]`
// without the files.
inline ObservedRun RunObserved(scenario::Scenario s, const sim::SimulateOverrides& flags) {
  const auto t0 = std::chrono::steady_clock::now();
  sim::ApplyOverrides(flags, &s);
  const walk::FootstepPlan nominal = footsteps::PlanScenario(s).plan;
  sim::BuiltController built = cli::BuildController(flags.controller, s, nominal, flags);
  ObservedRun run;
  run.tail = built.tail;
  run.solver_name = built.qp.solver != nullptr ? built.qp.solver->name() : "";
  run.report = sim::RunBuiltController(
      s, nominal, built, flags,
      [&run](int, const sim::PlantState&, model::Problem& problem,
             const model::Solution& solution) {
        ++run.qps;
        run.auto_backends.insert(solvers::AutoSolverName(problem));
        run.solver_statuses.insert(solution.solver_status);
      });
  run.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

}  // namespace steplab::agreement

#endif  // STEPLAB_TESTS_AGREEMENT_AGREEMENT_COMMON_H_
