// Closed-loop helpers of the IS-MPC tests: the seed scenarios, their nominal
// plan (the footstep planner) and a run of the IS-MPC controller on the plant.
#ifndef STEPLAB_TESTS_ISMPC_CLOSED_LOOP_SUPPORT_H_
#define STEPLAB_TESTS_ISMPC_CLOSED_LOOP_SUPPORT_H_

#include <memory>
#include <string>

#include "footsteps/scenario_planning.h"
#include "ismpc/ismpc_controller.h"
#include "scenario/scenario.h"
#include "sim/run.h"
#include "sim/simulation.h"
#include "solvers/registry.h"

namespace steplab::ismpc::testing {

inline scenario::Scenario SeedScenario(const std::string& name) {
  return scenario::LoadScenario(std::string(STEPLAB_SOURCE_DIR) + "/examples/scenarios/" + name +
                                ".yaml");
}

struct ClosedLoop {
  walk::FootstepPlan nominal;
  std::unique_ptr<IsmpcController> controller;
  sim::SimulationResult result;
};

// Runs `settings` on the scenario from the nominal plan `nominal` for
// `duration_s` (<= 0: the scenario's), in the given plant mode.
inline ClosedLoop RunIsmpcOnPlan(const scenario::Scenario& scenario_in,
                                 const IsmpcSettings& settings, scenario::PlantMode plant,
                                 double duration_s, const walk::FootstepPlan& nominal) {
  scenario::Scenario scenario = scenario_in;
  scenario.plant = plant;
  ClosedLoop out;
  out.nominal = nominal;
  out.controller = std::make_unique<IsmpcController>(
      settings, scenario.robot, out.nominal,
      solvers::MakeSolver(settings.solver, settings.solver_options));
  sim::SimulationConfig config;
  config.robot = scenario.robot;
  config.plant = plant;
  config.control_period_s = scenario.timing.control_period_s;
  const double d = duration_s > 0 ? duration_s : scenario.timing.duration_s;
  config.ticks = static_cast<int>(std::lround(d / config.control_period_s));
  config.pushes = sim::ResolvePushes(scenario, out.nominal);
  config.verdict = scenario.verdict;
  out.result = sim::Simulate(config, out.nominal, *out.controller);
  return out;
}

// Runs `settings` on the scenario for `duration_s` (<= 0: the scenario's),
// in the given plant mode, from the scenario's planned walk.
inline ClosedLoop RunIsmpc(const scenario::Scenario& scenario, const IsmpcSettings& settings,
                           scenario::PlantMode plant, double duration_s) {
  return RunIsmpcOnPlan(scenario, settings, plant, duration_s,
                        footsteps::PlanScenario(scenario).plan);
}

}  // namespace steplab::ismpc::testing

#endif  // STEPLAB_TESTS_ISMPC_CLOSED_LOOP_SUPPORT_H_
