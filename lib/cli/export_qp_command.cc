// `steplab export-qp SCENARIO --controller dcm|ismpc [--tail T] [--solver NAME]
//                    [--formulation F] [--horizon S] [--preview S]
//                    [--timing-adaptation on|off] --ticks A:B --out DIR`
//
// Runs the scenario in closed loop (as `steplab simulate`) and writes every QP
// the controller solves in ticks A..B (inclusive; tick k starts at
// t = t_0 + k·δ, k = 0 the first tick) in the Maros–Meszaros MAT layout
// (solvers/qp/mat_io.h: P full symmetric, q, r, A, l, u, n, m; the variable
// bounds are the last n rows of A), with steplab's own solution beside it:
//
//   DIR/tick_000123.mat             the QP of tick 123, as the solver got it
//   DIR/tick_000123.solution.json   tick, t_s, solver, status, objective
//                                   (½xᵀPx + qᵀx + r of the exported QP), x,
//                                   y (one per row of A, y > 0 at the upper
//                                   side), iterations, residuals
//   DIR/export.json                 the run: scenario, controller, flags, ticks
//
// so that `steplab solve-qp DIR --solver NAME` (or any solver reading the
// layout) can be tried on steplab's problems. The IS-MPC QP is solved every
// tick; the DCM step adapter only in single support (ticks without a QP are
// skipped). Every flag is checked before anything runs or is written
// (exit status 2 on bad input). docs/benchmarks.md, "Exporting QPs".
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/command_registry.h"
#include "dcm/dcm_controller.h"
#include "dcm/dcm_settings.h"
#include "footsteps/planner.h"
#include "footsteps/scenario_planning.h"
#include "ismpc/ismpc_controller.h"
#include "ismpc/ismpc_settings.h"
#include "model/qp_data.h"
#include "model/solver.h"
#include "qp/mat_io.h"
#include "scenario/input_error.h"
#include "scenario/scenario.h"
#include "scenario/yaml_reader.h"
#include "sim/controller.h"
#include "sim/plan_provider.h"
#include "sim/run.h"
#include "sim/simulate_overrides.h"
#include "solvers/registry.h"

namespace steplab::cli {
namespace {

struct ExportOptions {
  std::string scenario, controller, tail, solver, formulation, timing_adaptation, ticks, out;
  double horizon_s = 0, preview_s = 0;
  bool quiet = false;
  CLI::Option *o_tail = nullptr, *o_solver = nullptr, *o_formulation = nullptr,
              *o_horizon = nullptr, *o_preview = nullptr, *o_timing = nullptr;
};

struct TickRange {
  int first = 0, last = 0;
};

[[noreturn]] void Bad(const std::string& flag, const std::string& expected,
                      const std::string& got) {
  throw scenario::InputError("command line: " + flag + ": expected " + expected + ", got '" +
                             got + "'");
}

// "A:B" with 0 ≤ A ≤ B < num_ticks.
TickRange ParseTicks(const std::string& text, int num_ticks) {
  const std::string expected = "A:B with integers 0 <= A <= B < " + std::to_string(num_ticks) +
                               " (the scenario's ticks)";
  const size_t colon = text.find(':');
  if (colon == std::string::npos) Bad("--ticks", expected, text);
  auto parse = [&](const std::string& part) {
    if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos ||
        part.size() > 9)
      Bad("--ticks", expected, text);
    return std::stoi(part);
  };
  TickRange r{parse(text.substr(0, colon)), parse(text.substr(colon + 1))};
  if (r.first > r.last || r.last >= num_ticks) Bad("--ticks", expected, text);
  return r;
}

// One exported QP.
struct ExportedQp {
  int tick = 0;
  double t_s = 0;
  model::QpData qp;
  model::Solution solution;
};

// Forwards to the real solver; inside the tick range, keeps a copy of the
// lowered QP and of the solution.
class ExportingSolver : public model::Solver {
 public:
  ExportingSolver(std::unique_ptr<model::Solver> inner, TickRange range)
      : inner_(std::move(inner)), range_(range) {}
  const char* name() const override { return inner_->name(); }
  bool Supports(model::ProblemType type) const override { return inner_->Supports(type); }
  model::SolveStatus Solve(model::Problem& problem, model::Solution* solution) override {
    if (tick_ < range_.first || tick_ > range_.last) return inner_->Solve(problem, solution);
    ExportedQp e;
    e.tick = tick_;
    e.t_s = t_s_;
    e.qp = problem.LowerToQp();
    const model::SolveStatus status = inner_->Solve(problem, solution);
    e.solution = *solution;
    exported.push_back(std::move(e));
    return status;
  }
  void SetTick(int tick, double t_s) {
    tick_ = tick;
    t_s_ = t_s;
  }
  std::vector<ExportedQp> exported;

 private:
  std::unique_ptr<model::Solver> inner_;
  TickRange range_;
  int tick_ = -1;
  double t_s_ = 0;
};

// Tells the solver which tick it is in, and stops the run after the range.
class TickingController : public sim::Controller {
 public:
  TickingController(std::unique_ptr<sim::Controller> inner, ExportingSolver* solver,
                    int last_tick)
      : inner_(std::move(inner)), solver_(solver), last_tick_(last_tick) {}
  struct Done {};
  std::string name() const override { return inner_->name(); }
  std::vector<std::string> LogColumns() const override { return inner_->LogColumns(); }
  void Step(const sim::PlantState& state, sim::ControlCommand* command,
            double* log_values) override {
    if (tick_ > last_tick_) throw Done{};
    solver_->SetTick(tick_, state.t_s);
    inner_->Step(state, command, log_values);
    ++tick_;
  }
  const walk::FootstepPlan& plan() const override { return inner_->plan(); }
  int ticks() const { return tick_; }

 private:
  std::unique_ptr<sim::Controller> inner_;
  ExportingSolver* solver_;
  int last_tick_;
  int tick_ = 0;
};

void Reject(const CLI::Option* o, const char* flag) {
  if (o->count() > 0)
    throw scenario::InputError(std::string("command line: ") + flag +
                               ": expected no value with --controller dcm (an IS-MPC option)");
}

std::unique_ptr<model::Solver> MakeNamedSolver(const std::string& name,
                                               const model::SolverOptions& options,
                                               const std::string& where) {
  try {
    return solvers::MakeSolver(name, options);
  } catch (const std::invalid_argument& e) {
    throw scenario::InputError(where + ": " + e.what());
  }
}

// The IS-MPC settings of the scenario with the flags applied (as simulate).
ismpc::IsmpcSettings IsmpcSettingsFor(const scenario::Scenario& s, const ExportOptions& o,
                                      std::string* solver_where) {
  scenario::YamlReader reader(s.ControllerSection("ismpc"), s.file, "controller.ismpc");
  const bool section_sets_sampling = reader.Has("sampling_time");
  ismpc::IsmpcSettings settings = ismpc::ParseIsmpcSettings(reader, s.ControllerSection("ismpc"));
  // As `steplab simulate` (lib/cli/ismpc_controller_factory.cc): δ is the
  // control period unless the section sets it, and then it must be equal.
  if (!section_sets_sampling) {
    settings.sampling_s = s.timing.control_period_s;
  } else if (std::abs(settings.sampling_s - s.timing.control_period_s) > 1e-12) {
    throw scenario::InputError(s.file + ": controller.ismpc.sampling_time: expected the " +
                               "control period " + std::to_string(s.timing.control_period_s) +
                               " s, got " + std::to_string(settings.sampling_s));
  }
  *solver_where = s.file + ": controller.ismpc.solver";
  if (o.o_tail->count() > 0) settings.tail = ismpc::ParseTailKind(o.tail);
  if (o.o_formulation->count() > 0) settings.formulation = ismpc::ParseFormulation(o.formulation);
  if (o.o_horizon->count() > 0) {
    settings.horizon_s = o.horizon_s;
    // As in the scenario file: the preview grows with the horizon unless given.
    if (o.o_preview->count() == 0) settings.preview_s = std::max(settings.preview_s, o.horizon_s);
  }
  if (o.o_preview->count() > 0) settings.preview_s = o.preview_s;
  if (o.o_timing->count() > 0) settings.timing_adaptation = o.timing_adaptation == "on";
  if (o.o_solver->count() > 0) {
    settings.solver = o.solver;
    *solver_where = "command line: --solver";
  }
  ismpc::ValidateIsmpcSettings(settings, "command line (--horizon, --preview, scenario)");
  return settings;
}

std::unique_ptr<sim::Controller> MakeDcmController(const scenario::Scenario& s,
                                                   const walk::FootstepPlan& nominal,
                                                   dcm::DcmSettings settings,
                                                   std::unique_ptr<model::Solver> solver) {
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

std::vector<double> ToVector(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

void WriteText(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw scenario::InputError(path.string() + ": expected a writable file");
    out << text;
    if (!out) throw scenario::InputError(path.string() + ": write failed");
  }
  std::filesystem::rename(tmp, path);
}

nlohmann::json SolutionJson(const ExportedQp& e, const std::string& controller,
                            const std::string& solver, const std::string& scenario_file) {
  const model::Solution& s = e.solution;
  nlohmann::json j;
  j["tick"] = e.tick;
  j["t_s"] = e.t_s;
  j["scenario"] = scenario_file;
  j["controller"] = controller;
  j["solver"] = solver;
  j["status"] = model::ToString(s.status);
  j["solver_status"] = s.solver_status;
  j["n"] = e.qp.n();
  j["m"] = e.qp.m();
  const bool sized = s.x.size() == e.qp.n();
  j["objective"] = sized ? model::QpObjective(e.qp, s.x) : s.objective;
  j["solver_objective"] = s.objective;
  j["iterations"] = s.iterations;
  j["primal_residual"] = s.primal_residual;
  j["dual_residual"] = s.dual_residual;
  j["duality_gap"] = s.duality_gap;
  j["solve_time_s"] = s.timing.total_s;
  j["x"] = ToVector(s.x);
  // Duals in the row order of the exported A: the linear rows, then the bounds.
  if (s.y_rows.size() + s.y_bounds.size() == e.qp.m()) {
    Eigen::VectorXd y(e.qp.m());
    y << s.y_rows, s.y_bounds;
    j["y"] = ToVector(y);
  }
  return j;
}

void RunExport(const ExportOptions& o) {
  // 1. Every input is checked before anything runs or is written.
  const scenario::Scenario s = scenario::LoadScenario(o.scenario);
  const TickRange range = ParseTicks(o.ticks, s.timing.ticks());
  std::error_code ec;
  if (std::filesystem::exists(o.out, ec) && !std::filesystem::is_directory(o.out, ec)) {
    throw scenario::InputError("command line: --out: expected a directory, got the file '" +
                               o.out + "'");
  }
  std::unique_ptr<model::Solver> inner;
  ismpc::IsmpcSettings ismpc_settings;
  dcm::DcmSettings dcm_settings;
  if (o.controller == "dcm") {
    Reject(o.o_tail, "--tail");
    Reject(o.o_formulation, "--formulation");
    Reject(o.o_horizon, "--horizon");
    Reject(o.o_preview, "--preview");
    Reject(o.o_timing, "--timing-adaptation");
    scenario::YamlReader reader(s.ControllerSection("dcm"), s.file, "controller.dcm");
    dcm_settings = dcm::ParseDcmSettings(reader, s.robot);
    std::string where = s.file + ": controller.dcm.solver";
    if (o.o_solver->count() > 0) {
      dcm_settings.solver = o.solver;
      where = "command line: --solver";
    }
    if (!dcm_settings.adapt_steps) {
      throw scenario::InputError(s.file +
                                 ": controller.dcm.adapt_steps: expected true for export-qp "
                                 "(without the step adapter the DCM controller solves no QP)");
    }
    inner = MakeNamedSolver(dcm_settings.solver, dcm_settings.solver_options, where);
  } else {
    std::string where;
    ismpc_settings = IsmpcSettingsFor(s, o, &where);
    inner = MakeNamedSolver(ismpc_settings.solver, ismpc_settings.solver_options, where);
  }
  if (!inner->Supports(model::ProblemType::kQP)) {
    throw scenario::InputError(std::string("command line: --solver: expected a QP solver, got '") +
                               inner->name() + "'");
  }
  const std::string solver_name = inner->name();
  const walk::FootstepPlan nominal = sim::NominalPlan(s);

  // 2. The closed loop, stopped after tick B.
  auto owned = std::make_unique<ExportingSolver>(std::move(inner), range);
  ExportingSolver* exporter = owned.get();
  std::unique_ptr<sim::Controller> controller;
  if (o.controller == "dcm") {
    controller = MakeDcmController(s, nominal, dcm_settings, std::move(owned));
  } else {
    controller = std::make_unique<ismpc::IsmpcController>(ismpc_settings, s.robot, nominal,
                                                          std::move(owned));
  }
  TickingController ticking(std::move(controller), exporter, range.last);
  sim::SimulateOverrides flags;
  flags.controller = o.controller;
  bool fell = false;
  try {
    const sim::RunReport report = sim::RunWithController(s, nominal, ticking, flags);
    fell = report.result.verdict.fell;
  } catch (const TickingController::Done&) {
  }
  if (exporter->exported.empty()) {
    throw ExitStatus(1, "export-qp: no QP was solved in ticks " + std::to_string(range.first) +
                            ":" + std::to_string(range.last) + " (the run has " +
                            std::to_string(ticking.ticks()) +
                            " ticks; the DCM step adapter solves only in single support)");
  }

  // 3. The files.
  std::filesystem::create_directories(o.out);
  nlohmann::json manifest;
  manifest["scenario"] = o.scenario;
  manifest["controller"] = o.controller;
  manifest["solver"] = solver_name;
  if (o.controller == "ismpc") {
    manifest["tail"] = ismpc::ToString(ismpc_settings.tail);
    manifest["formulation"] = ismpc::ToString(ismpc_settings.formulation);
    manifest["horizon_s"] = ismpc_settings.horizon_s;
    manifest["preview_s"] = ismpc_settings.preview_s;
    manifest["timing_adaptation"] = ismpc_settings.timing_adaptation;
  }
  manifest["ticks_requested"] = {range.first, range.last};
  manifest["ticks_run"] = ticking.ticks();
  manifest["fell"] = fell;
  manifest["layout"] = "Maros-Meszaros MAT (P full symmetric, q, r, A, l, u, n, m)";
  for (const ExportedQp& e : exporter->exported) {
    char base[32];
    std::snprintf(base, sizeof(base), "tick_%06d", e.tick);
    const std::filesystem::path dir(o.out);
    const std::filesystem::path mat_tmp = dir / (std::string(base) + ".mat.tmp");
    qp::WriteQpMat(mat_tmp.string(), e.qp);
    std::filesystem::rename(mat_tmp, dir / (std::string(base) + ".mat"));
    WriteText(dir / (std::string(base) + ".solution.json"),
              SolutionJson(e, o.controller, solver_name, o.scenario).dump(2) + "\n");
    manifest["files"].push_back({{"tick", e.tick},
                                 {"qp", std::string(base) + ".mat"},
                                 {"solution", std::string(base) + ".solution.json"},
                                 {"status", model::ToString(e.solution.status)}});
  }
  WriteText(std::filesystem::path(o.out) / "export.json", manifest.dump(2) + "\n");
  if (!o.quiet) {
    std::cerr << "steplab export-qp: " << exporter->exported.size() << " QPs of ticks "
              << range.first << ":" << range.last << " (" << o.controller << ", " << solver_name
              << ") written to " << o.out << "/tick_*.{mat,solution.json}\n";
    if (ticking.ticks() <= range.last)
      std::cerr << "steplab export-qp: the run ended at tick " << ticking.ticks()
                << (fell ? " (the robot fell)" : "") << "\n";
  }
}

void AddExportQpCommand(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "export-qp",
      "Run a scenario in closed loop and write each QP the controller solves in ticks A..B in "
      "the Maros-Meszaros MAT layout (DIR/tick_NNNNNN.mat) with steplab's solution "
      "(DIR/tick_NNNNNN.solution.json), for `steplab solve-qp DIR` or other solvers.");
  cmd->add_option("scenario", o->scenario, "Scenario file (YAML, docs/plant-and-scenarios.md)")
      ->required();
  cmd->add_option("--controller", o->controller, "Controller whose QPs are exported")
      ->required()
      ->check(CLI::IsMember({"dcm", "ismpc"}));
  o->o_tail = cmd->add_option("--tail", o->tail, "IS-MPC tail of the stability constraint")
                  ->check(CLI::IsMember({"truncated", "periodic", "anticipative"}));
  o->o_solver = cmd->add_option("--solver", o->solver,
                                "QP solver of the run by name (solvers/registry.h), e.g. sparse");
  o->o_formulation = cmd->add_option("--formulation", o->formulation, "IS-MPC QP formulation")
                         ->check(CLI::IsMember({"condensed", "sparse"}));
  o->o_horizon = cmd->add_option("--horizon", o->horizon_s, "IS-MPC control horizon T_c [s]");
  o->o_preview = cmd->add_option("--preview", o->preview_s,
                                 "IS-MPC preview horizon T_p [s] (anticipative tail)");
  o->o_timing = cmd->add_option("--timing-adaptation", o->timing_adaptation,
                                "IS-MPC step timing adaptation on|off")
                    ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--ticks", o->ticks,
                  "Ticks A:B to export, inclusive (tick 0 is the first control tick) [-]")
      ->required();
  cmd->add_option("--out", o->out, "Output directory DIR (created)")->required();
  cmd->add_flag("--quiet,-q", o->quiet, "No summary on stderr");
  cmd->callback([o] { RunExport(*o); });
}

}  // namespace
}  // namespace steplab::cli

STEPLAB_REGISTER_COMMAND(export_qp, steplab::cli::AddExportQpCommand);
