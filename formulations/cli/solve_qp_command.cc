// steplab solve-qp PATH... [--solver sparse|dense|pdas|ipopt|auto]
//                  [--option KEY=VALUE]... [--repeat N] [--warm]
//                  [--json FILE] [--time-limit S] [--eps E]
// Solves QPs in the Maros–Meszaros MAT layout (solvers/qp/mat_io.h) through
// the chosen back-end (solvers/registry.h) and prints per problem the status,
// iterations, primal and dual residuals, duality gap (absolute, infinity
// norm, model::ComputeQpResiduals), objective and time, then a total line. A
// problem counts as solved when the status is a success and all three
// residuals are ≤ --eps (the qpbenchmark "mid accuracy" for 1e-6).
//
// --option sets a back-end option, typed by the back-end's option table
// (docs/qp-solvers.md); --repeat solves each problem N times, each with a
// fresh solver (set-up included), and reports the median, min and max time;
// --warm solves the files as a chain in the order given (a directory in its
// sorted order) with one solver, each warm-started from the previous
// solution as a controller does (the same Problem updated in place when the
// next file has the same structure). docs/qp-solvers.md.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/command_registry.h"
#include "model/problem.h"
#include "model/qp_data.h"
#include "model/solver_options.h"
#include "qp/mat_io.h"
#include "qp/qp_problem.h"
#include "scenario/input_error.h"
#include "solvers/registry.h"

namespace steplab::cli {
namespace {

struct Row {
  std::string name;
  int n = 0, m = 0;
  std::string status, backend, message;
  int iterations = 0;
  model::QpResiduals res;
  double objective = 0;
  // Wall time of the solve call in s (--repeat: median, min, max).
  double time_s = 0, time_min_s = 0, time_max_s = 0;
  bool solved = false;
  bool warm = false;       // --warm: started from the previous file's solution
  std::string rejected;    // non-empty: the problem itself is bad input (why)
  bool fell_back = false;  // pdas: answered by its interior-point fallback
};

double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t k = v.size() / 2;
  return v.size() % 2 ? v[k] : 0.5 * (v[k - 1] + v[k]);
}

// The file's QP, checked as every solver checks it (model::ValidateQpData:
// e.g. a row with l = u = +inf) so that a bad problem is bad input for all
// solvers alike, before any is run.
model::QpData ReadValidQp(const std::string& file) {
  model::QpData qp = qp::ReadQpMat(file);
  try {
    model::ValidateQpData(qp, file);
  } catch (const std::invalid_argument& e) {
    throw qp::MatFileError(e.what());
  }
  return qp;
}

// ---- --option KEY=VALUE --------------------------------------------------

// The spec of `key` for `solver` ("pdas.max_iterations" under auto: pdas's
// table; unscoped under auto: the first candidate that has it), or nullptr
// (an Ipopt pass-through option: its type is guessed from the text and
// checked by Ipopt).
const model::OptionSpec* SpecFor(const std::string& solver, const std::string& key) {
  if (solver != "auto") {
    const model::OptionTable* t = solvers::OptionTableFor(solver);
    return t ? t->Find(key) : nullptr;
  }
  const size_t dot = key.find('.');
  if (dot != std::string::npos) {
    const model::OptionTable* t = solvers::OptionTableFor(key.substr(0, dot));
    return t ? t->Find(key.substr(dot + 1)) : nullptr;
  }
  for (const std::string& c : solvers::AutoCandidates())
    if (const model::OptionTable* t = solvers::OptionTableFor(c))
      if (const model::OptionSpec* s = t->Find(key)) return s;
  return nullptr;
}

model::SolverOptions ParseOptions(const std::string& solver,
                                  const std::vector<std::string>& texts) {
  model::SolverOptions options;
  for (const std::string& text : texts) {
    const size_t eq = text.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
      throw scenario::InputError("--option '" + text + "': expected KEY=VALUE, e.g. tolerance=1e-8");
    const std::string key = text.substr(0, eq), value = text.substr(eq + 1);
    if (options.count(key) != 0)
      throw scenario::InputError("--option " + key + ": given twice, expected once");
    try {
      const model::OptionSpec* spec = SpecFor(solver, key);
      options[key] = spec ? model::ParseOptionText(*spec, value) : model::GuessOptionValue(value);
    } catch (const std::invalid_argument& e) {
      throw scenario::InputError("--option " + text + ": " + e.what() + " (--solver " + solver +
                                 ")");
    }
  }
  return options;
}

// ---- solving ---------------------------------------------------------------

// The duals of the file's rows from a layer solution of BuildProblemFromQp.
Eigen::VectorXd RowDuals(const model::QpData& qp, const model::Solution& sol) {
  Eigen::VectorXd y(qp.m());
  if (qp::HasTrailingIdentity(qp))
    y << sol.y_rows, sol.y_bounds;
  else
    y = sol.y_rows.head(qp.m());
  return y;
}

void Fill(const model::QpData& qp, const model::Solution& sol, double eps, Row* row) {
  row->status = model::ToString(sol.status);
  row->backend = sol.backend;
  row->message = sol.message;
  row->iterations = sol.iterations;
  row->fell_back = row->backend == "pdas(sparse)";
  if (sol.status == model::SolveStatus::kInvalidProblem)
    row->rejected = std::string(sol.backend) + ": " + sol.message;
  if (row->rejected.empty() && sol.x.size() == qp.n()) {
    row->res = model::ComputeQpResiduals(qp, sol.x, RowDuals(qp, sol));
    row->objective = model::QpObjective(qp, sol.x);
  }
  row->solved = model::IsSuccess(sol.status) && row->res.primal <= eps && row->res.dual <= eps &&
                row->res.gap <= eps;
}

// Whether `problem` (built from `previous`) can take `next`'s values in place.
bool SameStructure(const model::QpData& previous, const model::QpData& next) {
  auto same = [](const model::SparseMatrix& a, const model::SparseMatrix& b) {
    return a.rows() == b.rows() && a.cols() == b.cols() && a.nonZeros() == b.nonZeros() &&
           std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.outerSize() + 1,
                      b.outerIndexPtr()) &&
           std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), b.innerIndexPtr());
  };
  return previous.n() == next.n() && previous.m() == next.m() && same(previous.P, next.P) &&
         same(previous.A, next.A) &&
         qp::HasTrailingIdentity(previous) == qp::HasTrailingIdentity(next);
}

// Writes `qp`'s values into a problem made by BuildProblemFromQp from a QP of
// the same structure: its structure (and so the solver's set-up) is kept.
void UpdateInPlace(const model::QpData& qp, model::Problem* problem) {
  const int n = qp.n(), m = qp.m();
  const bool bounds = qp::HasTrailingIdentity(qp);
  const int rows = bounds ? m - n : m;
  model::QuadraticCost& cost = problem->quadratic_cost("objective");
  cost.UpdateHessian(qp.P);
  cost.SetLinear(qp.q, qp.r);
  const model::BlockId x = problem->block_id("x");
  if (bounds) problem->SetVariableBounds(x, qp.l.tail(n), qp.u.tail(n));
  if (rows > 0) {
    model::LinearConstraint& c = problem->linear_constraint("rows");
    model::SparseMatrix A = qp.A.topRows(rows);
    A.makeCompressed();
    c.UpdateCoefficients(A);
    c.SetBounds(qp.l.head(rows), qp.u.head(rows));
  }
}

struct Config {
  std::string solver;
  model::SolverOptions options;
  double eps = 1e-6;
  int repeat = 1;
  bool warm = false;
};

// One cold solve per repetition, each with a fresh solver.
Row SolveOne(const std::string& file, const model::QpData& qp, const Config& cfg) {
  Row row;
  row.name = qp::QpNameFromPath(file);
  row.n = qp.n();
  row.m = qp.m();
  std::vector<double> times;
  model::Solution sol;
  try {
    for (int k = 0; k < cfg.repeat; ++k) {
      model::Problem problem;
      qp::BuildProblemFromQp(qp, &problem);
      auto solver = solvers::MakeSolver(cfg.solver, cfg.options);
      sol = model::Solution{};
      const auto start = std::chrono::steady_clock::now();
      solver->Solve(problem, &sol);
      times.push_back(Since(start));
    }
  } catch (const std::invalid_argument& e) {  // e.g. too large for the dense solver
    row.status = std::string("rejected: ") + e.what();
    row.rejected = e.what();
    return row;
  }
  Fill(qp, sol, cfg.eps, &row);
  row.time_s = Median(times);
  row.time_min_s = *std::min_element(times.begin(), times.end());
  row.time_max_s = *std::max_element(times.begin(), times.end());
  return row;
}

// The chain, --repeat times, each run with one fresh solver.
std::vector<Row> SolveChain(const std::vector<std::string>& files,
                            const std::vector<model::QpData>& qps, const Config& cfg) {
  std::vector<Row> rows(files.size());
  std::vector<std::vector<double>> times(files.size());
  for (int k = 0; k < cfg.repeat; ++k) {
    auto solver = solvers::MakeSolver(cfg.solver, cfg.options);
    std::unique_ptr<model::Problem> problem;
    model::Solution sol;
    for (size_t i = 0; i < files.size(); ++i) {
      Row& row = rows[i];
      row.name = qp::QpNameFromPath(files[i]);
      row.n = qps[i].n();
      row.m = qps[i].m();
      row.warm = problem != nullptr && SameStructure(qps[i - 1], qps[i]);
      if (row.warm) {
        UpdateInPlace(qps[i], problem.get());
      } else {
        // New structure: the solver sets up again; a solution of another
        // size is not used as a start.
        problem = std::make_unique<model::Problem>();
        qp::BuildProblemFromQp(qps[i], problem.get());
      }
      const auto start = std::chrono::steady_clock::now();
      solver->Solve(*problem, &sol);
      times[i].push_back(Since(start));
      Fill(qps[i], sol, cfg.eps, &row);
    }
  }
  for (size_t i = 0; i < files.size(); ++i) {
    rows[i].time_s = Median(times[i]);
    rows[i].time_min_s = *std::min_element(times[i].begin(), times[i].end());
    rows[i].time_max_s = *std::max_element(times[i].begin(), times[i].end());
  }
  return rows;
}

void WriteJsonAtomically(const std::string& path, const nlohmann::json& j) {
  // A temporary next to the target, renamed when complete.
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw scenario::InputError(path + ": expected a writable file");
    out << j.dump(2) << "\n";
    out.close();
    if (!out) {
      std::filesystem::remove(tmp);
      throw scenario::InputError(path + ": expected a writable file, got a write error");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw scenario::InputError(path + ": expected a writable file, got " + ec.message());
  }
}

nlohmann::json OptionJson(const model::OptionValue& v) {
  if (std::holds_alternative<int>(v)) return std::get<int>(v);
  if (std::holds_alternative<double>(v)) return std::get<double>(v);
  return std::get<std::string>(v);
}

const char kFooter[] =
    "Options common to every back-end (--option KEY=VALUE; docs/qp-solvers.md lists all):\n"
    "  tolerance=E       absolute tolerance on primal, dual residual and gap (default: --eps)\n"
    "  max_iterations=N  the back-end's iteration limit\n"
    "  time_limit_s=S    wall-time limit per solve in seconds, 0 = none (default: --time-limit)\n"
    "  warm_start=0|1    start from the previous solution (default 1 with --warm)\n"
    "With --solver auto, KEY may be scoped to one back-end: pdas.max_iterations=50.\n"
    "Times are wall-clock seconds of the solve call (lowering and set-up included).";

void AddSolveQpCommand(CLI::App& app) {
  struct Args {
    std::vector<std::string> paths, options;
    std::string solver = "auto", json;
    double time_limit_s = 0, eps = 1e-6;
    int repeat = 1;
    bool warm = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "solve-qp", "Solve QPs in the Maros-Meszaros MAT layout and report residuals");
  cmd->add_option("path", args->paths,
                  "one or more .mat files or directories of them (with --warm: the chain, in "
                  "this order)")
      ->required();
  cmd->add_option("--solver", args->solver,
                  "sparse (interior point) | dense (Goldfarb-Idnani) | pdas (primal-dual active "
                  "set, interior-point fallback) | ipopt | auto (picks per problem; the table's "
                  "last column names the back-end that answered) (default: auto)")
      ->check(CLI::IsMember({"sparse", "dense", "pdas", "ipopt", "auto"}));
  cmd->add_option("--option", args->options,
                  "KEY=VALUE, a back-end option typed by its option table (repeatable), e.g. "
                  "--option max_iterations=50 --option pdas.pivot_delta=1e-9");
  cmd->add_option("--repeat", args->repeat,
                  "solve each problem (with --warm: the chain) N times, each with a fresh "
                  "solver; time_s is the median, time_min_s / time_max_s the extremes (s)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_flag("--warm", args->warm,
                "solve the files as a chain in the order given, one solver, each file "
                "warm-started from the previous solution (same structure: updated in place)");
  cmd->add_option("--json", args->json, "also write the results as JSON to this file");
  cmd->add_option("--time-limit", args->time_limit_s,
                  "per-solve wall-time limit in seconds (0 = none); the option time_limit_s")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--eps", args->eps,
                  "tolerance on primal, dual residual and gap (absolute) for 'ok', and the "
                  "back-end's tolerance unless --option tolerance=... is given")
      ->check(CLI::PositiveNumber);
  cmd->footer(kFooter);
  cmd->callback([args, cmd] {
    if (!std::isfinite(args->eps))
      throw scenario::InputError("--eps: expected a finite positive number, got " +
                                 std::to_string(args->eps));
    if (!std::isfinite(args->time_limit_s))
      throw scenario::InputError("--time-limit: expected a finite non-negative number, got " +
                                 std::to_string(args->time_limit_s));
    Config cfg;
    cfg.solver = args->solver;
    cfg.eps = args->eps;
    cfg.repeat = args->repeat;
    cfg.warm = args->warm;
    cfg.options = ParseOptions(args->solver, args->options);
    if (cfg.options.count("time_limit_s") != 0 && cmd->count("--time-limit") != 0)
      throw scenario::InputError(
          "--time-limit and --option time_limit_s both given, expected one of them");
    if (cfg.options.count("tolerance") == 0) cfg.options["tolerance"] = args->eps;
    if (cfg.options.count("time_limit_s") == 0) cfg.options["time_limit_s"] = args->time_limit_s;
    // A chain is warm-started as a controller does (unless told otherwise).
    if (cfg.warm && cfg.options.count("warm_start") == 0) cfg.options["warm_start"] = 1;
    try {
      solvers::MakeSolver(cfg.solver, cfg.options);  // every option checked before any work
    } catch (const std::invalid_argument& e) {
      throw scenario::InputError(std::string("--option: ") + e.what());
    }

    // Explicit files (and every file of a --warm chain) are bad input when
    // anything is wrong with them (exit 2, before any output); a directory's
    // bad file is one failed row of the table.
    struct Item {
      std::string file;
      bool from_dir;
    };
    std::vector<Item> items;
    for (const std::string& p : args->paths) {
      const bool dir = !std::filesystem::is_regular_file(p);
      for (const std::string& f : qp::ListQpFiles(p)) items.push_back({f, dir});
    }
    std::vector<model::QpData> qps(items.size());
    std::vector<bool> loaded(items.size(), false);
    for (size_t i = 0; i < items.size(); ++i)
      if (!items[i].from_dir || cfg.warm) {
        qps[i] = ReadValidQp(items[i].file);
        loaded[i] = true;
      }

    std::vector<Row> rows;
    if (cfg.warm) {
      std::vector<std::string> files;
      for (const Item& it : items) files.push_back(it.file);
      rows = SolveChain(files, qps, cfg);
      for (size_t i = 0; i < rows.size(); ++i)
        if (!rows[i].rejected.empty())
          throw scenario::InputError(items[i].file + ": expected a valid convex QP, got: " +
                                     rows[i].rejected);
    } else {
      // Explicit files first, all of them, so that a bad one stops the run
      // before any output.
      rows.resize(items.size());
      for (size_t i = 0; i < items.size(); ++i) {
        if (!loaded[i]) continue;
        rows[i] = SolveOne(items[i].file, qps[i], cfg);
        if (!rows[i].rejected.empty())
          throw scenario::InputError(items[i].file + ": expected a valid convex QP, got: " +
                                     rows[i].rejected);
      }
    }
    const bool show_range = cfg.repeat > 1;
    std::printf("%-10s %7s %7s  %-20s %5s %9s %9s %9s %16s %9s %s", "problem", "n", "m",
                "status", "iter", "primal", "dual", "gap", "objective", "time_s", "ok");
    if (show_range) std::printf(" %9s %9s", "min_s", "max_s");
    if (cfg.warm) std::printf(" %s", "start");
    if (cfg.solver == "auto") std::printf(" %s", "backend");
    std::printf("\n");
    int solved = 0;
    double total_s = 0;
    const auto print_row = [&](const Row& r) {
      solved += r.solved;
      total_s += r.time_s;
      std::printf("%-10s %7d %7d  %-20s %5d %9.2e %9.2e %9.2e %16.9e %9.3g %s", r.name.c_str(),
                  r.n, r.m, r.status.substr(0, 20).c_str(), r.iterations, r.res.primal,
                  r.res.dual, r.res.gap, r.objective, r.time_s, r.solved ? "yes" : "no");
      if (show_range) std::printf(" %9.3g %9.3g", r.time_min_s, r.time_max_s);
      if (cfg.warm) std::printf(" %s", r.warm ? "warm" : "cold");
      if (cfg.solver == "auto") std::printf(" %s", r.backend.c_str());
      std::printf("\n");
      std::fflush(stdout);
    };
    for (size_t i = 0; i < items.size(); ++i) {
      if (!loaded[i]) {
        // A directory's file: read, solve, and report it as one row.
        Row r;
        try {
          const model::QpData qp = ReadValidQp(items[i].file);
          r = SolveOne(items[i].file, qp, cfg);
          if (!r.rejected.empty())
            std::fprintf(stderr, "steplab: %s: %s\n", items[i].file.c_str(), r.rejected.c_str());
        } catch (const qp::MatFileError& e) {
          r = Row{};
          r.name = qp::QpNameFromPath(items[i].file);
          r.status = "bad_input";
          r.rejected = e.what();
          std::fprintf(stderr, "steplab: %s\n", e.what());
        }
        rows[i] = std::move(r);
      }
      print_row(rows[i]);
    }
    std::printf("total: %d / %zu solved to %.0e (%s%s), %.3g s%s\n", solved, rows.size(),
                args->eps, args->solver.c_str(), cfg.warm ? ", warm chain" : "", total_s,
                show_range ? " (sum of medians)" : "");
    if (!args->json.empty()) {
      nlohmann::json j;
      j["solver"] = args->solver;
      j["eps"] = args->eps;
      j["time_limit_s"] = args->time_limit_s;
      j["repeat"] = cfg.repeat;
      j["warm"] = cfg.warm;
      j["options"] = nlohmann::json::object();
      for (const auto& [k, v] : cfg.options) j["options"][k] = OptionJson(v);
      for (const Row& r : rows) {
        nlohmann::json p = {{"name", r.name}, {"n", r.n}, {"m", r.m}, {"status", r.status},
                            {"iterations", r.iterations}, {"primal_residual", r.res.primal},
                            {"dual_residual", r.res.dual}, {"duality_gap", r.res.gap},
                            {"objective", r.objective}, {"time_s", r.time_s},
                            {"time_min_s", r.time_min_s}, {"time_max_s", r.time_max_s},
                            {"solved", r.solved}, {"backend", r.backend},
                            {"message", r.message}};
        if (cfg.warm) p["warm"] = r.warm;
        if (!r.rejected.empty()) p["rejected"] = r.rejected;
        if (args->solver == "pdas") p["fell_back"] = r.fell_back;
        j["problems"].push_back(p);
      }
      j["total"] = {{"problems", rows.size()}, {"solved", solved}, {"time_s", total_s}};
      WriteJsonAtomically(args->json, j);
    }
  });
}

}  // namespace

STEPLAB_REGISTER_COMMAND(solve_qp, AddSolveQpCommand);

}  // namespace steplab::cli
