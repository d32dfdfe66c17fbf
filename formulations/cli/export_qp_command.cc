// `steplab export-qp SCENARIO --controller NAME [--tail T] [--solver NAME]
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
//   DIR/export.json                 the run: scenario, controller, solver and
//                                   back-ends, formulation, flags, ticks,
//                                   steplab version and commit
//
// The exported x and y are a native solver's point (solved to its own
// tolerance): the run's when a native back-end (dense, pdas, sparse) solved
// the tick, else (Ipopt, or a solver of the controller's own) the exported
// QP solved again by `auto` (native for any QP); "reference" says which, with
// the point's residuals on the exported QP, and "run" keeps the run's own
// status, objective and residuals. Any registered controller that shows its
// QP (control::BuiltController::qp) can be exported.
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
#include "cli/result_set.h"
#include "cli/run_simulation.h"
#include "cli/version.h"
#include "ismpc/ismpc_controller.h"
#include "ismpc/ismpc_settings.h"
#include "model/problem.h"
#include "model/qp_data.h"
#include "model/solver.h"
#include "qp/mat_io.h"
#include "qp/qp_problem.h"
#include "solvers/registry.h"
#include "scenario/input_error.h"
#include "scenario/scenario.h"
#include "cli/controller_registry.h"
#include "cli/multibody_simulation.h"
#include "sim/output_files.h"
#include "cli/plan_provider.h"
#include "sim/qp_observer.h"
#include "sim/run.h"
#include "sim/simulate_overrides.h"

namespace steplab::cli {
namespace {

struct ExportOptions {
  std::string scenario, controller, tail, solver, formulation, timing_adaptation, ticks, out;
  std::string plant, qp = "controller";
  double horizon_s = 0, preview_s = 0;
  bool quiet = false;
  CLI::Option *o_tail = nullptr, *o_solver = nullptr, *o_formulation = nullptr,
              *o_horizon = nullptr, *o_preview = nullptr, *o_timing = nullptr,
              *o_plant = nullptr;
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
  int substep = -1;            // physics step within the tick (whole-body QPs), else -1
  const char* contacts = "";   // whole-body QPs: the contact set
  double t_s = 0;
  model::QpData qp;
  model::Solution solution;   // the run's
  model::Solution reference;  // the exported point (a native solver's)
  bool resolved = false;      // reference solved again from qp
};

// The back-ends whose points are exported as they are: steplab's own.
bool IsNativeBackend(const char* backend) {
  const std::string b = backend == nullptr ? "" : backend;
  return b == "dense" || b == "pdas" || b == "sparse" || b == "pdas(sparse)";
}

// The reference point of `e`: the run's own when a native back-end gave it,
// else the exported QP solved again by a native solver (`auto`).
void SetReference(model::Solver* native, ExportedQp* e) {
  if (IsNativeBackend(e->solution.backend) && model::IsSuccess(e->solution.status)) {
    e->reference = e->solution;
    return;
  }
  model::Problem problem;
  qp::BuildProblemFromQp(e->qp, &problem);
  model::Solution s;
  native->Solve(problem, &s);
  e->reference = s;
  e->resolved = true;
}

struct StopAfterRange {};

// The flags as `steplab simulate` takes them, for the controller factory.
sim::SimulateOverrides OverridesOf(const ExportOptions& o) {
  sim::SimulateOverrides f;
  f.controller = o.controller;
  if (o.o_tail->count() > 0) f.tail = o.tail;
  if (o.o_solver->count() > 0) f.solver = o.solver;
  if (o.o_formulation->count() > 0) f.formulation = o.formulation;
  if (o.o_horizon->count() > 0) f.horizon_s = o.horizon_s;
  if (o.o_preview->count() > 0) f.preview_s = o.preview_s;
  if (o.o_timing->count() > 0) f.timing_adaptation = o.timing_adaptation == "on";
  if (o.o_plant->count() > 0) f.plant = o.plant;
  return f;
}

std::vector<double> ToVector(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

nlohmann::json ResidualsJson(const model::QpData& qp, const model::Solution& s) {
  nlohmann::json j;
  if (s.x.size() != qp.n() || s.y_rows.size() + s.y_bounds.size() != qp.m()) return j;
  Eigen::VectorXd y(qp.m());
  y << s.y_rows, s.y_bounds;
  const model::QpResiduals r = model::ComputeQpResiduals(qp, s.x, y);
  j["primal_residual"] = r.primal;
  j["dual_residual"] = r.dual;
  j["duality_gap"] = r.gap;
  return j;
}

nlohmann::json SolutionJson(const ExportedQp& e, const std::string& controller,
                            const std::string& solver, const std::string& scenario_file) {
  const model::Solution& s = e.reference;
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
  j["backend"] = s.backend;
  nlohmann::json reference = ResidualsJson(e.qp, s);
  reference["source"] = e.resolved ? "resolved" : "run";
  reference["backend"] = s.backend;
  j["reference"] = reference;
  const model::Solution& run = e.solution;
  nlohmann::json run_json = ResidualsJson(e.qp, run);
  run_json["backend"] = run.backend;
  run_json["status"] = model::ToString(run.status);
  run_json["solver_status"] = run.solver_status;
  run_json["objective"] = run.x.size() == e.qp.n() ? model::QpObjective(e.qp, run.x)
                                                   : run.objective;
  run_json["iterations"] = run.iterations;
  run_json["solve_time_s"] = run.timing.total_s;
  j["run"] = run_json;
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
  // 1. Every input is checked before anything runs or is written; the
  // controller comes from the `steplab simulate` factory (flags checked there).
  const scenario::Scenario loaded = scenario::LoadScenario(o.scenario);
  const TickRange range = ParseTicks(o.ticks, loaded.timing.ticks());
  CheckUtf8Path("command line: scenario", o.scenario);  // written into export.json
  const sim::SimulateOverrides flags = OverridesOf(o);
  scenario::Scenario applied = loaded;
  sim::ApplyOverrides(flags, &applied);                            // --plant
  const scenario::Scenario s = ScenarioForPlant(applied, flags);  // the robot's LIP on mujoco
  if (!HasControllerFactory(o.controller)) {
    BuildController(o.controller, s, walk::FootstepPlan(), flags);  // the InputError
  }
  const walk::FootstepPlan nominal = NominalPlan(s);
  control::BuiltController built = BuildController(o.controller, s, nominal, flags);
  const bool wholebody = o.qp == "wholebody";
  if (wholebody && s.plant != scenario::PlantMode::kMujoco &&
      !(flags.plant && *flags.plant == "mujoco")) {
    throw scenario::InputError(
        "command line: --qp: expected controller unless the plant is mujoco (the whole-body QP "
        "runs only on the humanoid: add --plant mujoco), got 'wholebody'");
  }
  if (!wholebody) {
    if (!built.qp.available()) {
      if (o.controller == "dcm") {
        throw scenario::InputError(
            s.file + ": controller.dcm.step_adapter.enabled: expected true for export-qp "
                     "(without the step adapter the DCM controller solves no QP)");
      }
      throw scenario::InputError("command line: --controller: expected a controller that shows "
                                 "its QP (control::BuiltController::qp), got '" + o.controller +
                                 "', which shows none");
    }
    if (built.qp.solver == nullptr) {
      throw scenario::InputError("command line: --controller: expected a controller that names "
                                 "its solver (BuiltController::qp.solver), got '" + o.controller +
                                 "'");
    }
    if (!built.qp.solver->Supports(model::ProblemType::kQP)) {
      throw scenario::InputError(std::string("command line: --solver: expected a QP solver, got '") +
                                 built.qp.solver->name() + "'");
    }
  }
  const std::string solver_name =
      wholebody ? ParseMultibodySettings(s.mujoco, s.file).wbc_solver : built.qp.solver->name();
  // Taking the output directory is the first write (result_set.h).
  ResultSet set(o.out, {"--out", "export-qp", {"export.json"}, {}});

  // 2. The closed loop, stopped after tick B, keeping the QPs of A..B.
  std::vector<ExportedQp> exported;
  std::vector<std::string> backends;  // that answered the exported QPs, sorted
  int ticks_run = 0;
  bool fell = false;
  const auto add_backend = [&](const model::Solution& solution) {
    const std::string b = solution.backend == nullptr ? "" : solution.backend;
    if (!b.empty() && std::find(backends.begin(), backends.end(), b) == backends.end())
      backends.push_back(b);
  };
  // The whole-body QPs of ticks A..B, every physics step (--qp wholebody).
  const ScopedWholeBodyQpObserver observe_wholebody(
      !wholebody ? WholeBodyQpObserver()
                 : [&](int tick, int substep, double t_s, wholebody::ContactSet contacts,
                       model::Problem& problem, const model::Solution& solution) {
                     if (tick < range.first || tick > range.last) return;
                     ExportedQp e{tick, substep, wholebody::ToString(contacts), t_s,
                                  problem.LowerToQp(), solution, {}, false};
                     exported.push_back(std::move(e));
                     add_backend(solution);
                   });
  try {
    const sim::RunReport report = sim::RunBuiltController(
        s, nominal, built, flags,
        [&](int tick, const sim::PlantState& state, model::Problem& problem,
            const model::Solution& solution) {
          if (wholebody || tick < range.first || tick > range.last) return;
          exported.push_back({tick, -1, "", state.t_s, problem.LowerToQp(), solution, {}, false});
          add_backend(solution);
        },
        [&](int tick, const sim::PlantState&) {
          if (tick > range.last) throw StopAfterRange{};
          ticks_run = tick + 1;
        });
    fell = report.result.verdict.fell;
  } catch (const StopAfterRange&) {
  }
  std::sort(backends.begin(), backends.end());
  if (exported.empty()) {
    throw ExitStatus(1, "export-qp: no QP was solved in ticks " + std::to_string(range.first) +
                            ":" + std::to_string(range.last) + " (the run has " +
                            std::to_string(ticks_run) +
                            " ticks; the DCM step adapter solves only in single support)");
  }
  // The exported points: a native solver's (the run's, or solved again).
  const std::unique_ptr<model::Solver> native = solvers::MakeSolver("auto");
  for (ExportedQp& e : exported) SetReference(native.get(), &e);

  // 3. The files, into the temporary directory swapped in as a whole.
  nlohmann::json manifest;
  manifest["scenario"] = o.scenario;
  manifest["scenario_name"] = std::filesystem::path(o.scenario).stem().string();
  manifest["controller"] = o.controller;
  manifest["qp"] = o.qp;  // controller | wholebody
  manifest["plant"] = scenario::ToString(flags.plant ? scenario::ParsePlantMode(*flags.plant) : s.plant);
  manifest["solver"] = solver_name;
  manifest["solver_backends"] = backends;
  manifest["tail"] = built.tail ? nlohmann::json(*built.tail) : nlohmann::json(nullptr);
  manifest["formulation"] =
      built.formulation ? nlohmann::json(*built.formulation) : nlohmann::json(nullptr);
  const std::string commit = SteplabGitCommit();
  manifest["steplab"] = {{"version", SteplabVersion()},
                         {"git_commit", commit.empty() ? nlohmann::json(nullptr)
                                                       : nlohmann::json(commit)}};
  if (const auto* ismpc = dynamic_cast<const ismpc::IsmpcController*>(built.controller.get())) {
    const ismpc::IsmpcSettings& settings = ismpc->settings();
    manifest["horizon_s"] = settings.horizon_s;
    manifest["preview_s"] = settings.preview_s;
    manifest["timing_adaptation"] = settings.timing_adaptation;
  }
  manifest["ticks_requested"] = {range.first, range.last};
  manifest["ticks_run"] = ticks_run;
  manifest["fell"] = fell;
  manifest["layout"] = "Maros-Meszaros MAT (P full symmetric, q, r, A, l, u, n, m)";
  for (const ExportedQp& e : exported) {
    char base[40];
    if (e.substep >= 0) {
      std::snprintf(base, sizeof(base), "tick_%06d_%02d", e.tick, e.substep);
    } else {
      std::snprintf(base, sizeof(base), "tick_%06d", e.tick);
    }
    const std::filesystem::path dir = set.dir();
    qp::WriteQpMat((dir / (std::string(base) + ".mat")).string(), e.qp);
    sim::WriteFileAtomically((dir / (std::string(base) + ".solution.json")).string(),
                             JsonText(SolutionJson(e, o.controller, solver_name, o.scenario)));
    nlohmann::json entry = {{"tick", e.tick},
                                 {"qp", std::string(base) + ".mat"},
                                 {"solution", std::string(base) + ".solution.json"},
                                 {"status", model::ToString(e.reference.status)},
                                 {"reference", e.resolved ? "resolved" : "run"}};
    if (e.substep >= 0) {
      entry["substep"] = e.substep;
      entry["contacts"] = e.contacts;
    }
    manifest["files"].push_back(entry);
  }
  sim::WriteFileAtomically((set.dir() / "export.json").string(), JsonText(manifest));
  set.Commit();
  if (!o.quiet) {
    std::cerr << "steplab export-qp: " << exported.size() << " QPs of ticks " << range.first
              << ":" << range.last << " (" << o.controller << ", " << solver_name
              << ") written to " << o.out << "/tick_*.{mat,solution.json}\n";
    if (ticks_run <= range.last)
      std::cerr << "steplab export-qp: the run ended at tick " << ticks_run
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
  cmd->add_option("--controller", o->controller,
                  "Controller whose QPs are exported: any registered one that shows its QP")
      ->required();
  o->o_tail = cmd->add_option("--tail", o->tail, "IS-MPC tail of the stability constraint")
                  ->check(CLI::IsMember({"truncated", "periodic", "anticipative"}));
  o->o_solver = cmd->add_option("--solver", o->solver,
                                "QP solver of the run by name (solvers/registry.h; default: the "
                                "controller's, auto unless the scenario says otherwise)");
  o->o_formulation = cmd->add_option("--formulation", o->formulation,
                                     "IS-MPC QP formulation: condensed|sparse|offset (same minimiser; docs/ismpc.md)")
                         ->check(CLI::IsMember({"condensed", "sparse", "offset"}));
  o->o_horizon = cmd->add_option("--horizon", o->horizon_s, "IS-MPC control horizon T_c [s]");
  o->o_preview = cmd->add_option("--preview", o->preview_s,
                                 "IS-MPC preview horizon T_p [s] (anticipative tail)");
  o->o_timing = cmd->add_option("--timing-adaptation", o->timing_adaptation,
                                "IS-MPC step timing adaptation on|off")
                    ->check(CLI::IsMember({"on", "off"}));
  o->o_plant = cmd->add_option("--plant", o->plant,
                               "Plant of the run: ideal|physical (the LIP) or mujoco (the "
                               "humanoid; the QPs are still the controller's)")
                   ->check(CLI::IsMember({"ideal", "physical", "mujoco"}));
  cmd->add_option("--qp", o->qp,
                  "Which QPs: controller (the controller's, once per control tick; default) | "
                  "wholebody (the whole-body QP of every physics step, DIR/tick_NNNNNN_SS.mat; "
                  "needs --plant mujoco)")
      ->check(CLI::IsMember({"controller", "wholebody"}));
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
