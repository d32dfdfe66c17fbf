// steplab solve-qp FILE.mat|DIR --solver sparse|dense|pdas|ipopt [--json FILE]
//                  [--time-limit S] [--eps E]
// Solves QPs in the Maros–Meszaros MAT layout (solvers/qp/mat_io.h) and prints
// per problem the status, iterations, primal and dual residuals, duality gap
// (absolute, infinity norm, model::ComputeQpResiduals), objective and time,
// then a total line. A problem counts as solved when the status is a success
// and all three residuals are ≤ --eps (the qpbenchmark "mid accuracy" for
// 1e-6). docs/qp-solvers.md.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/command_registry.h"
#include "model/problem.h"
#include "model/qp_data.h"
#include "qp/dense_active_set_solver.h"
#include "qp/primal_dual_active_set_solver.h"
#include "qp/mat_io.h"
#include "qp/qp_problem.h"
#include "qp/sparse_ipm_solver.h"
#include "scenario/input_error.h"
#include "solvers/registry.h"

namespace steplab::cli {
namespace {

struct Row {
  std::string name;
  int n = 0, m = 0;
  std::string status;
  int iterations = 0;
  model::QpResiduals res;
  double objective = 0, time_s = 0;
  bool solved = false;
  std::string rejected;  // non-empty: the problem itself is bad input (why)
  bool fell_back = false;  // pdas: answered by its interior-point fallback
};

double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// One of steplab's own solvers, set up for qp and run once at tolerance eps.
template <class Solver, class Settings>
Solver SolveNative(const model::QpData& qp, double eps, double time_limit_s, qp::QpResult* r) {
  Settings settings;
  settings.eps_abs = eps;
  settings.time_limit_s = time_limit_s;
  Solver solver(settings);
  solver.Setup(qp);
  solver.Solve(qp, r);
  return solver;
}

Row SolveOne(const std::string& file, const model::QpData& qp, const std::string& solver,
             double time_limit_s, double eps) {
  Row row;
  row.name = qp::QpNameFromPath(file);
  row.n = qp.n();
  row.m = qp.m();
  const auto start = std::chrono::steady_clock::now();
  Eigen::VectorXd x, y;
  model::SolveStatus status = model::SolveStatus::kNotSolved;
  try {
    if (solver == "sparse" || solver == "dense" || solver == "pdas") {
      qp::QpResult r;
      if (solver == "pdas") {
        row.fell_back =
            SolveNative<qp::PrimalDualActiveSetSolver, qp::PdasSettings>(qp, eps, time_limit_s, &r)
                .fell_back();
      } else if (solver == "sparse") {
        SolveNative<qp::SparseIpmSolver, qp::SparseIpmSettings>(qp, eps, time_limit_s, &r);
      } else {
        SolveNative<qp::DenseActiveSetSolver, qp::DenseActiveSetSettings>(qp, eps, time_limit_s, &r);
      }
      status = r.status;
      if (status == model::SolveStatus::kInvalidProblem)
        row.rejected = r.message.empty() ? std::string(r.detail) : r.message;
      row.iterations = r.iterations;
      x = r.x;
      y = r.y;
    } else {
      model::Problem problem;
      qp::BuildProblemFromQp(qp, &problem);
      auto backend = solvers::MakeSolver(
          solver, {{"tol", eps}, {"max_cpu_time", time_limit_s > 0 ? time_limit_s : 1e6}});
      model::Solution sol;
      status = backend->Solve(problem, &sol);
      if (status == model::SolveStatus::kInvalidProblem)
        row.rejected = "rejected by " + solver + " as an invalid problem";
      row.iterations = sol.iterations;
      x = sol.x;
      y.resize(qp.m());
      if (qp::HasTrailingIdentity(qp)) {
        y << sol.y_rows, sol.y_bounds;
      } else {
        y = sol.y_rows.head(qp.m());
      }
    }
  } catch (const std::invalid_argument& e) {  // e.g. too large for the dense solver
    row.status = std::string("rejected: ") + e.what();
    row.time_s = Since(start);
    return row;
  }
  row.time_s = Since(start);
  row.status = model::ToString(status);
  if (row.rejected.empty() && x.size() == qp.n() && y.size() == qp.m()) {
    row.res = model::ComputeQpResiduals(qp, x, y);
    row.objective = model::QpObjective(qp, x);
  }
  row.solved = model::IsSuccess(status) && row.res.primal <= eps && row.res.dual <= eps &&
               row.res.gap <= eps;
  return row;
}

// The file's QP, checked as every solver checks it (model::ValidateQpData:
// e.g. a row with l = u = +inf) so that a bad problem is bad input for all
// solvers alike, before any is run.
model::QpData ReadValidQp(const std::string& file) {
  model::QpData qp = qp::ReadQpMat(file);
  try {
    model::ValidateQpData(qp, file);
  } catch (const std::invalid_argument& e) {
    throw scenario::InputError(e.what());
  }
  return qp;
}

void AddSolveQpCommand(CLI::App& app) {
  struct Args {
    std::string path, solver = "sparse", json;
    double time_limit_s = 0, eps = 1e-6;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "solve-qp", "Solve QPs in the Maros-Meszaros MAT layout and report residuals");
  cmd->add_option("path", args->path, "a .mat file or a directory of them")->required();
  cmd->add_option("--solver", args->solver,
                  "sparse (interior point) | dense (Goldfarb-Idnani) | pdas (primal-dual active "
                  "set, interior-point fallback) | ipopt (default: sparse)")
      ->check(CLI::IsMember({"sparse", "dense", "pdas", "ipopt"}));
  cmd->add_option("--json", args->json, "also write the results as JSON to this file");
  cmd->add_option("--time-limit", args->time_limit_s, "per-problem time limit in s (0 = none)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--eps", args->eps, "tolerance on primal, dual residual and gap (absolute)")
      ->check(CLI::PositiveNumber);
  cmd->callback([args] {
    if (!std::isfinite(args->eps))
      throw scenario::InputError("--eps: expected a finite positive number, got " +
                                 std::to_string(args->eps));
    if (!std::isfinite(args->time_limit_s))
      throw scenario::InputError("--time-limit: expected a finite non-negative number, got " +
                                 std::to_string(args->time_limit_s));
    const bool single_file = std::filesystem::is_regular_file(args->path);
    const std::vector<std::string> files = qp::ListQpFiles(args->path);
    std::vector<Row> rows;
    if (single_file) {
      // One file: anything wrong with it is bad input (exit 2 via InputError),
      // detected before any output is written.
      const model::QpData qp = ReadValidQp(files.front());
      Row r = SolveOne(files.front(), qp, args->solver, args->time_limit_s, args->eps);
      if (!r.rejected.empty())
        throw scenario::InputError(files.front() + ": expected a valid convex QP, got: " +
                                   r.rejected);
      rows.push_back(std::move(r));
    }
    std::printf("%-10s %7s %7s  %-20s %5s %9s %9s %9s %16s %9s %s\n", "problem", "n", "m",
                "status", "iter", "primal", "dual", "gap", "objective", "time_s", "ok");
    int solved = 0;
    double total_s = 0;
    const auto print_row = [&](const Row& r) {
      solved += r.solved;
      total_s += r.time_s;
      std::printf("%-10s %7d %7d  %-20s %5d %9.2e %9.2e %9.2e %16.9e %9.3f %s\n", r.name.c_str(),
                  r.n, r.m, r.status.substr(0, 20).c_str(), r.iterations, r.res.primal, r.res.dual,
                  r.res.gap, r.objective, r.time_s, r.solved ? "yes" : "no");
      std::fflush(stdout);
    };
    if (single_file) {
      print_row(rows.front());
    } else {
      // A directory: a bad problem is one failed row of the table.
      for (const std::string& f : files) {
        Row r;
        try {
          const model::QpData qp = ReadValidQp(f);
          r = SolveOne(f, qp, args->solver, args->time_limit_s, args->eps);
          if (!r.rejected.empty()) std::fprintf(stderr, "steplab: %s: %s\n", f.c_str(), r.rejected.c_str());
        } catch (const scenario::InputError& e) {
          r = Row{};
          r.name = qp::QpNameFromPath(f);
          r.status = "bad_input";
          r.rejected = e.what();
          std::fprintf(stderr, "steplab: %s\n", e.what());
        }
        print_row(r);
        rows.push_back(std::move(r));
      }
    }
    std::printf("total: %d / %zu solved to %.0e (%s), %.2f s\n", solved, rows.size(), args->eps,
                args->solver.c_str(), total_s);
    if (!args->json.empty()) {
      nlohmann::json j;
      j["solver"] = args->solver;
      j["eps"] = args->eps;
      j["time_limit_s"] = args->time_limit_s;
      for (const Row& r : rows) {
        nlohmann::json p = {{"name", r.name}, {"n", r.n}, {"m", r.m}, {"status", r.status},
                            {"iterations", r.iterations}, {"primal_residual", r.res.primal},
                            {"dual_residual", r.res.dual}, {"duality_gap", r.res.gap},
                            {"objective", r.objective}, {"time_s", r.time_s},
                            {"solved", r.solved}};
        if (!r.rejected.empty()) p["rejected"] = r.rejected;
        if (args->solver == "pdas") p["fell_back"] = r.fell_back;
        j["problems"].push_back(p);
      }
      j["total"] = {{"problems", rows.size()}, {"solved", solved}, {"time_s", total_s}};
      // Atomically: a temporary next to the target, renamed when complete.
      const std::string tmp = args->json + ".tmp";
      {
        std::ofstream out(tmp);
        if (!out) throw scenario::InputError(args->json + ": expected a writable file");
        out << j.dump(2) << "\n";
        out.close();
        if (!out) {
          std::filesystem::remove(tmp);
          throw scenario::InputError(args->json + ": expected a writable file, got a write error");
        }
      }
      std::error_code ec;
      std::filesystem::rename(tmp, args->json, ec);
      if (ec) {
        std::filesystem::remove(tmp, ec);
        throw scenario::InputError(args->json + ": expected a writable file, got " + ec.message());
      }
    }
  });
}

}  // namespace

STEPLAB_REGISTER_COMMAND(solve_qp, AddSolveQpCommand);

}  // namespace steplab::cli
