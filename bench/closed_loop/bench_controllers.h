// The two controllers as the benchmarks build them from a scenario.
// bench/closed_loop builds them with the `steplab simulate` factories
// themselves (sim::BuildController; lib/cli/*_controller_factory.cc, linked in
// through steplab_bench_common). This header keeps what the recording
// benchmarks need besides: the IS-MPC settings of the scenario (those of the
// factory) and a DCM controller with a solver handed in (so that a
// RecordingSolver can be put in between).
#ifndef STEPLAB_BENCH_BENCH_CONTROLLERS_H_
#define STEPLAB_BENCH_BENCH_CONTROLLERS_H_

#include <memory>
#include <utility>

#include "cli/ismpc_controller_factory.h"
#include "dcm/dcm_controller.h"
#include "dcm/dcm_settings.h"
#include "footsteps/planner.h"
#include "footsteps/scenario_planning.h"
#include "ismpc/ismpc_settings.h"
#include "model/solver.h"
#include "scenario/scenario.h"
#include "scenario/yaml_reader.h"
#include "sim/simulate_overrides.h"

namespace steplab::bench {

// The settings `steplab simulate --controller ismpc` runs the scenario with.
inline ismpc::IsmpcSettings IsmpcSettingsOf(const scenario::Scenario& s) {
  return cli::IsmpcSettingsFromScenario(s, sim::SimulateOverrides{});
}

inline dcm::DcmSettings DcmSettingsOf(const scenario::Scenario& s) {
  scenario::YamlReader reader(s.ControllerSection("dcm"), s.file, "controller.dcm");
  return dcm::ParseDcmSettings(reader, s.robot);
}

// As dcm::MakeDcmController (dcm/dcm_from_scenario.h) but with `solver`
// instead of one made by name. TODO: drop this once dcm_from_scenario.h takes
// a solver (it makes its own by name, so the factory cannot be given one).
inline std::unique_ptr<dcm::DcmController> MakeDcmController(
    const scenario::Scenario& s, const walk::FootstepPlan& nominal,
    std::unique_ptr<model::Solver> solver) {
  const dcm::DcmSettings settings = DcmSettingsOf(s);
  dcm::LaterStepsPlanner planner;
  if (settings.later_steps == dcm::LaterSteps::kPlanner) {
    auto footstep_planner = std::make_shared<footsteps::FootstepPlanner>(
        footsteps::PlannerSettingsFromScenario(s));
    const footsteps::WalkRequest walk = footsteps::WalkFromScenario(s);
    planner = [footstep_planner, walk](const walk::FootstepPlan& plan, int last_kept) {
      return footstep_planner->Replan(plan, last_kept, walk, footsteps::TimingMethod::kGreedy)
          .plan;
    };
  }
  return std::make_unique<dcm::DcmController>(s.robot, nominal, settings, std::move(solver),
                                              std::move(planner), s.timing.control_period_s);
}

}  // namespace steplab::bench

#endif  // STEPLAB_BENCH_BENCH_CONTROLLERS_H_
