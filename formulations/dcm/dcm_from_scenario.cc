#include "dcm/dcm_from_scenario.h"

#include <stdexcept>
#include <utility>

#include "footsteps/planner.h"
#include "footsteps/scenario_planning.h"
#include "scenario/input_error.h"
#include "scenario/yaml_reader.h"
#include "solvers/registry.h"

namespace steplab::dcm {

std::unique_ptr<DcmController> MakeDcmController(const scenario::Scenario& s,
                                                 const walk::FootstepPlan& nominal,
                                                 const std::optional<std::string>& solver_override) {
  scenario::YamlReader reader(s.ControllerSection("dcm"), s.file, "controller.dcm");
  DcmSettings settings = ParseDcmSettings(reader, s.robot);
  std::string source = s.file + ": controller.dcm.solver";
  if (solver_override) {
    settings.solver = *solver_override;
    source = "command line: --solver";
  }
  return MakeDcmController(s, nominal, settings, source);
}

std::unique_ptr<DcmController> MakeDcmController(const scenario::Scenario& s,
                                                 const walk::FootstepPlan& nominal,
                                                 const DcmSettings& settings,
                                                 const std::string& solver_source) {
  ValidateDcmSettings(settings, s.file + ": controller.dcm");
  std::unique_ptr<model::Solver> solver;
  if (settings.adapt_steps) {
    try {
      solver = solvers::MakeSolver(settings.solver, settings.solver_options);
    } catch (const std::invalid_argument& e) {
      throw scenario::InputError(solver_source + ": " + e.what());
    }
  }
  return MakeDcmController(s, nominal, settings, std::move(solver));
}

std::unique_ptr<DcmController> MakeDcmController(const scenario::Scenario& s,
                                                 const walk::FootstepPlan& nominal,
                                                 const DcmSettings& settings,
                                                 std::unique_ptr<model::Solver> solver) {
  ValidateDcmSettings(settings, s.file + ": controller.dcm");
  LaterStepsPlanner planner;
  if (settings.adapt_steps && settings.later_steps == LaterSteps::kPlanner) {
    auto footstep_planner =
        std::make_shared<footsteps::FootstepPlanner>(footsteps::PlannerSettingsFromScenario(s));
    const footsteps::WalkRequest walk = footsteps::WalkFromScenario(s);
    planner = [footstep_planner, walk](const walk::FootstepPlan& plan, int last_kept) {
      return footstep_planner->Replan(plan, last_kept, walk, footsteps::TimingMethod::kGreedy)
          .plan;
    };
  }
  return std::make_unique<DcmController>(s.robot, nominal, settings, std::move(solver),
                                         std::move(planner), s.timing.control_period_s);
}

}  // namespace steplab::dcm
