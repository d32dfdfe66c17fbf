// The two controllers as the benchmarks build them from a scenario, with a
// solver handed in (so that a RecordingSolver can be put in between). They
// follow the `steplab simulate` factories (lib/cli/*_controller_factory.cc):
// settings from the scenario's controller.<name> section, later DCM steps
// replanned by the greedy footstep planner unless the section says `shift`.
#ifndef STEPLAB_BENCH_BENCH_CONTROLLERS_H_
#define STEPLAB_BENCH_BENCH_CONTROLLERS_H_

#include <memory>
#include <utility>

#include "dcm/dcm_controller.h"
#include "dcm/dcm_settings.h"
#include "footsteps/planner.h"
#include "footsteps/scenario_planning.h"
#include "ismpc/ismpc_controller.h"
#include "ismpc/ismpc_settings.h"
#include "model/solver.h"
#include "scenario/scenario.h"
#include "scenario/yaml_reader.h"

namespace steplab::bench {

// δ is the scenario's control period unless the section sets it (as the
// `steplab simulate` factory does).
inline ismpc::IsmpcSettings IsmpcSettingsOf(const scenario::Scenario& s) {
  scenario::YamlReader reader(s.ControllerSection("ismpc"), s.file, "controller.ismpc");
  const bool sets_sampling = reader.Has("sampling_time");
  ismpc::IsmpcSettings settings = ismpc::ParseIsmpcSettings(reader, s.ControllerSection("ismpc"));
  if (!sets_sampling) settings.sampling_s = s.timing.control_period_s;
  return settings;
}

inline dcm::DcmSettings DcmSettingsOf(const scenario::Scenario& s) {
  scenario::YamlReader reader(s.ControllerSection("dcm"), s.file, "controller.dcm");
  return dcm::ParseDcmSettings(reader, s.robot);
}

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
