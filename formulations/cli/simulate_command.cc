// `steplab simulate SCENARIO --controller NAME ... --out DIR`: the closed
// loop on the LIP plant (docs/plant-and-scenarios.md, docs/file-formats.md).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "cli/command_registry.h"
#include "cli/result_set.h"
#include "scenario/input_error.h"
#include "scenario/scenario.h"
#include "cli/controller_registry.h"
#include "cli/plot_script.h"
#include "sim/output_files.h"
#include "cli/run_simulation.h"
#include "sim/run.h"

namespace steplab::cli {
namespace {

struct SimulateOptions {
  std::string scenario, controller, tail, solver, plant, formulation, timing_adaptation;
  std::string push_direction, out;
  double horizon_s = 0, preview_s = 0, push_force_n = 0, push_offset_s = 0, push_duration_s = 0;
  int push_step = 0;
  bool quiet = false;
  bool figures = false;
  CLI::Option *o_tail = nullptr, *o_solver = nullptr, *o_plant = nullptr, *o_horizon = nullptr,
              *o_preview = nullptr, *o_formulation = nullptr, *o_timing = nullptr,
              *o_force = nullptr, *o_direction = nullptr, *o_step = nullptr, *o_offset = nullptr,
              *o_duration = nullptr;
};

template <typename T>
std::optional<T> IfGiven(const CLI::Option* o, const T& value) {
  return o->count() > 0 ? std::optional<T>(value) : std::nullopt;
}

sim::SimulateOverrides Overrides(const SimulateOptions& o) {
  sim::SimulateOverrides f;
  f.controller = o.controller;
  f.tail = IfGiven(o.o_tail, o.tail);
  f.solver = IfGiven(o.o_solver, o.solver);
  f.plant = IfGiven(o.o_plant, o.plant);
  f.horizon_s = IfGiven(o.o_horizon, o.horizon_s);
  f.preview_s = IfGiven(o.o_preview, o.preview_s);
  f.formulation = IfGiven(o.o_formulation, o.formulation);
  if (o.o_timing->count() > 0) f.timing_adaptation = o.timing_adaptation == "on";
  f.push_force_n = IfGiven(o.o_force, o.push_force_n);
  f.push_direction = IfGiven(o.o_direction, o.push_direction);
  f.push_step = IfGiven(o.o_step, o.push_step);
  f.push_offset_s = IfGiven(o.o_offset, o.push_offset_s);
  f.push_duration_s = IfGiven(o.o_duration, o.push_duration_s);
  return f;
}

void RunSimulate(const SimulateOptions& o) {
  // 1. Everything the user gave is validated before anything runs or is written.
  scenario::Scenario s = scenario::LoadScenario(o.scenario);
  const sim::SimulateOverrides flags = Overrides(o);
  sim::ApplyOverrides(flags, &s);
  if (o.figures && s.plant != scenario::PlantMode::kMujoco) {
    throw scenario::InputError(
        "command line: --figures: expected the multibody plant (--plant mujoco or plant: mujoco "
        "in the scenario; the stick figures need skeleton.csv), got plant '" +
        std::string(scenario::ToString(s.plant)) + "'");
  }
  // The output directory last: taking it is the first write (result_set.h).
  ResultSet set(o.out, {"--out", "simulate", {"summary.json"}, {}});
  // 2. The run (nominal plan, controller, closed loop).
  const bool show_progress = !o.quiet && ::isatty(::fileno(stderr));
  sim::ProgressFn progress;
  if (show_progress) {
    progress = [](double t, double t_end) {
      std::fprintf(stderr, "\rsteplab simulate: t = %7.2f / %.2f s", t, t_end);
      std::fflush(stderr);
    };
  }
  const sim::RunReport report = RunSimulation(s, flags, progress);
  if (show_progress) std::fprintf(stderr, "\n");
  // 3. Outputs: the three files into the temporary directory, swapped in as one.
  sim::WriteRunOutputs(set.dir().string(), report);
  // The robot's figures (docs/visualization.md), into the same result set.
  int figures_status = 0;
  if (o.figures) {
    if (!MatplotlibFound()) {
      std::fprintf(stderr, "steplab simulate: matplotlib not found, no figures (apt-get install "
                           "python3-matplotlib python3-pil)\n");
      figures_status = 1;
    } else {
      figures_status = RunChild({"/usr/bin/python3", PlotScriptPath("plot_robot.py"), ".",
                                 "--out", "figures"},
                                (set.dir() / "figures.txt").string(), set.dir().string());
      if (figures_status != 0) {
        std::fprintf(stderr, "steplab simulate: the figure script failed (exit %d), see %s/figures.txt\n",
                     figures_status, o.out.c_str());
      }
    }
  }
  set.Commit();
  if (!o.quiet) {
    std::cerr << "steplab simulate: " << report.controller << ", " << report.result.ticks
              << " ticks in " << report.result.wall_time_s << " s: "
              << report.result.verdict.detail << "\n";
    const sim::Verdict& v = report.result.verdict;
    auto line = [](const char* name, bool ok, const std::string& why) {
      std::cerr << "  " << name << ": " << (ok ? "yes" : "no");
      if (!ok && !why.empty()) std::cerr << " (" << why << ")";
      std::cerr << "\n";
    };
    line("capture", v.capture, v.capture_reason);
    line("vrp_feasible", v.vrp_feasible, v.vrp_feasible_reason);
    line("reachable", v.reachable, v.reachable_reason);
    line("recovered_strict", v.recovered_strict, v.recovered_strict_reason);
    std::cerr << "steplab simulate: wrote " << o.out << "/{log.csv,footsteps.csv,summary.json"
              << (report.result.skeleton.rows > 0 ? ",skeleton.csv" : "") << "}"
              << (o.figures && figures_status == 0 ? " and figures/" : "") << "\n";
  }
  if (figures_status != 0) throw ExitStatus(1, "");
}

void AddSimulateCommand(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Run a scenario in closed loop on the LIP plant and write DIR/log.csv, "
      "DIR/footsteps.csv and DIR/summary.json. Flags override the scenario file.");
  cmd->add_option("scenario", o->scenario, "Scenario file (YAML, docs/plant-and-scenarios.md)")
      ->required();
  std::string controllers;
  for (const auto& n : RegisteredControllers()) {
    controllers += (controllers.empty() ? "" : "|") + n;
  }
  cmd->add_option("--controller", o->controller,
                  "Controller: " + (controllers.empty() ? std::string("(none built in)")
                                                        : controllers) +
                      " (default: the scenario's controller.name)");
  o->o_tail = cmd->add_option("--tail", o->tail,
                              "IS-MPC tail of the stability constraint (no unit)")
                  ->check(CLI::IsMember({"truncated", "periodic", "anticipative"}));
  o->o_solver = cmd->add_option("--solver", o->solver,
                                "QP/NLP solver by name, e.g. ipopt (no unit)");
  o->o_plant = cmd->add_option("--plant", o->plant,
                               "Plant mode: ideal applies the commanded ZMP as is; physical "
                               "projects it onto the support polygon (both the LIP); mujoco runs "
                               "the humanoid (docs/humanoid.md) through the whole-body QP at 1 kHz "
                               "and also writes skeleton.csv")
                   ->check(CLI::IsMember({"ideal", "physical", "mujoco"}));
  o->o_horizon = cmd->add_option("--horizon", o->horizon_s,
                                 "IS-MPC control horizon T_c [s]");
  o->o_preview = cmd->add_option("--preview", o->preview_s,
                                 "IS-MPC preview horizon T_p [s] (anticipative tail)");
  o->o_formulation = cmd->add_option("--formulation", o->formulation,
                                     "IS-MPC QP formulation: condensed|sparse|offset (same minimiser; docs/ismpc.md)")
                         ->check(CLI::IsMember({"condensed", "sparse", "offset"}));
  o->o_timing = cmd->add_option("--timing-adaptation", o->timing_adaptation,
                                "IS-MPC step timing adaptation on|off")
                    ->check(CLI::IsMember({"on", "off"}));
  o->o_force = cmd->add_option("--push-force", o->push_force_n,
                               "Push force magnitude on the CoM [N] (replaces the scenario's "
                               "pushes by one push)");
  o->o_direction = cmd->add_option("--push-direction", o->push_direction,
                                   "Push direction: x, y, or an angle from +x [degrees]");
  o->o_step = cmd->add_option("--push-step", o->push_step,
                              "Footstep K whose swing is pushed (plan index, K >= 2; the "
                              "push starts after footstep K-1 lands) [-]");
  o->o_offset = cmd->add_option("--push-offset", o->push_offset_s,
                                "Push start after footstep K-1 lands [s]");
  o->o_duration = cmd->add_option("--push-duration", o->push_duration_s,
                                  "Push duration [s]");
  cmd->add_option("--out", o->out, "Output directory DIR (created or replaced as a whole, docs/file-formats.md)")
      ->required();
  cmd->add_flag("--quiet,-q", o->quiet, "No progress or summary on stderr");
  cmd->add_flag("--figures", o->figures,
                "Also draw the robot (multibody plant only): DIR/figures/robot.gif (side and top "
                "view, stick figure, push arrow) and keyframes.png/.pdf (formulations/cli/"
                "plot_robot.py; docs/visualization.md)");
  cmd->callback([o] { RunSimulate(*o); });
}

}  // namespace
}  // namespace steplab::cli

STEPLAB_REGISTER_COMMAND(simulate, steplab::cli::AddSimulateCommand);
