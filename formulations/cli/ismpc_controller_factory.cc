// Registers the IS-MPC gait generator (formulations/ismpc, docs/ismpc.md) as
// `--controller ismpc`: settings from the scenario's controller.ismpc
// section (ismpc/ismpc_settings.h), overridden by --tail, --horizon,
// --preview, --formulation, --timing-adaptation and --solver. The sampling
// time is the scenario's control period unless the section sets it (then it
// must be equal). Bad values: scenario::InputError naming the flag or key.
// Shows its QP (the IS-MPC problem and solution) and its tail
// (control::BuiltController).
#include "cli/ismpc_controller_factory.h"

#include <cmath>
#include <memory>
#include <string>

#include "ismpc/ismpc_controller.h"
#include "ismpc/ismpc_settings.h"
#include "scenario/input_error.h"
#include "scenario/yaml_reader.h"
#include "cli/controller_registry.h"
#include "solvers/registry.h"

namespace steplab::cli {
namespace {

[[noreturn]] void FlagError(const std::string& flag, const std::string& expected,
                            const std::string& got) {
  throw scenario::InputError("command line: " + flag + ": expected " + expected + ", got " + got);
}

}  // namespace

ismpc::IsmpcSettings IsmpcSettingsFromScenario(const scenario::Scenario& s,
                                               const sim::SimulateOverrides& flags) {
  const YAML::Node section = s.ControllerSection("ismpc");
  scenario::YamlReader reader(section, s.file, "controller.ismpc");
  const bool section_sets_sampling = reader.Has("sampling_time");
  ismpc::IsmpcSettings settings = ismpc::ParseIsmpcSettings(reader, section);
  const double period = s.timing.control_period_s;
  if (!section_sets_sampling) {
    settings.sampling_s = period;
  } else if (std::abs(settings.sampling_s - period) > 1e-12) {
    throw scenario::InputError(s.file + ": controller.ismpc.sampling_time: expected the " +
                               "control period " + std::to_string(period) + " s, got " +
                               std::to_string(settings.sampling_s));
  }
  const bool section_sets_preview = reader.Has("preview");
  if (flags.tail) {
    try {
      settings.tail = ismpc::ParseTailKind(*flags.tail);
    } catch (const std::invalid_argument&) {
      FlagError("--tail", "truncated|periodic|anticipative", "'" + *flags.tail + "'");
    }
  }
  if (flags.formulation) {
    try {
      settings.formulation = ismpc::ParseFormulation(*flags.formulation);
    } catch (const std::invalid_argument&) {
      FlagError("--formulation", ismpc::FormulationChoices(), "'" + *flags.formulation + "'");
    }
  }
  if (flags.horizon_s) {
    settings.horizon_s = *flags.horizon_s;
    // Without an explicit preview, keep T_p ≥ T_c.
    if (!flags.preview_s && !section_sets_preview && settings.preview_s < settings.horizon_s) {
      settings.preview_s = settings.horizon_s;
    }
  }
  if (flags.preview_s) settings.preview_s = *flags.preview_s;
  if (flags.timing_adaptation) settings.timing_adaptation = *flags.timing_adaptation;
  if (flags.solver) settings.solver = *flags.solver;
  if (settings.zmp_state == ismpc::ZmpState::kAuto) {
    const bool multibody = flags.plant ? *flags.plant == "mujoco"
                                       : s.plant == scenario::PlantMode::kMujoco;
    settings.zmp_state = multibody ? ismpc::ZmpState::kCommanded : ismpc::ZmpState::kMeasured;
  }
  ismpc::ValidateIsmpcSettings(settings, "command line / " + s.file + ": controller.ismpc");
  return settings;
}

namespace {

control::BuiltController MakeIsmpc(const scenario::Scenario& s, const walk::FootstepPlan& nominal,
                               const sim::SimulateOverrides& flags) {
  const ismpc::IsmpcSettings settings = IsmpcSettingsFromScenario(s, flags);
  std::unique_ptr<model::Solver> solver;
  try {
    solver = solvers::MakeSolver(settings.solver, settings.solver_options);
  } catch (const std::invalid_argument& e) {
    const std::string where =
        flags.solver ? "command line: --solver" : s.file + ": controller.ismpc.solver";
    throw scenario::InputError(where + ": " + e.what());
  }
  auto controller =
      std::make_unique<ismpc::IsmpcController>(settings, s.robot, nominal, std::move(solver));
  control::BuiltController built;
  built.qp.problem = &controller->qp().problem();
  built.qp.solution = &controller->solution();
  built.qp.solver = &controller->solver();
  built.tail = ismpc::ToString(settings.tail);
  built.formulation = ismpc::ToString(settings.formulation);
  built.controller = std::move(controller);
  return built;
}

}  // namespace
}  // namespace steplab::cli

STEPLAB_REGISTER_CONTROLLER(ismpc, steplab::cli::MakeIsmpc);
