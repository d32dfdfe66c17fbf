// steplab solve-qp FILE.mat|DIR --solver sparse|dense|ipopt [--json FILE]
//                  [--time-limit S] [--eps E]
// Solves QPs in the Maros–Meszaros MAT layout (solvers/qp/mat_io.h) and prints
// per problem the status, iterations, primal and dual residuals, duality gap
// (absolute, infinity norm, model::ComputeQpResiduals), objective and time,
// then a total line. A problem counts as solved when the status is a success
// and all three residuals are ≤ --eps (the qpbenchmark "mid accuracy" for
// 1e-6). docs/qp-solvers.md.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/command_registry.h"
#include "model/problem.h"
#include "model/qp_data.h"
#include "qp/dense_active_set_solver.h"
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
};

double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

Row SolveOne(const std::string& file, const std::string& solver, double time_limit_s,
             double eps) {
  const model::QpData qp = qp::ReadQpMat(file);
  Row row;
  row.name = qp::QpNameFromPath(file);
  row.n = qp.n();
  row.m = qp.m();
  const auto start = std::chrono::steady_clock::now();
  Eigen::VectorXd x, y;
  model::SolveStatus status = model::SolveStatus::kNotSolved;
  try {
    if (solver == "sparse" || solver == "dense") {
      qp::QpResult r;
      if (solver == "sparse") {
        qp::SparseIpmSettings s;
        s.eps_abs = eps;
        s.time_limit_s = time_limit_s;
        qp::SparseIpmSolver ipm(s);
        ipm.Setup(qp);
        ipm.Solve(qp, &r);
      } else {
        qp::DenseActiveSetSettings s;
        s.eps_abs = eps;
        s.time_limit_s = time_limit_s;
        qp::DenseActiveSetSolver gi(s);
        gi.Setup(qp);
        gi.Solve(qp, &r);
      }
      status = r.status;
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
  if (x.size() == qp.n() && y.size() == qp.m()) {
    row.res = model::ComputeQpResiduals(qp, x, y);
    row.objective = model::QpObjective(qp, x);
  }
  row.solved = model::IsSuccess(status) && row.res.primal <= eps && row.res.dual <= eps &&
               row.res.gap <= eps;
  return row;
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
  cmd->add_option("--solver", args->solver, "sparse | dense | ipopt")
      ->check(CLI::IsMember({"sparse", "dense", "ipopt"}));
  cmd->add_option("--json", args->json, "also write the results as JSON to this file");
  cmd->add_option("--time-limit", args->time_limit_s, "per-problem time limit in s (0 = none)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--eps", args->eps, "tolerance on primal, dual residual and gap (absolute)")
      ->check(CLI::PositiveNumber);
  cmd->callback([args] {
    const std::vector<std::string> files = qp::ListQpFiles(args->path);
    std::printf("%-10s %7s %7s  %-20s %5s %9s %9s %9s %16s %9s %s\n", "problem", "n", "m",
                "status", "iter", "primal", "dual", "gap", "objective", "time_s", "ok");
    std::vector<Row> rows;
    int solved = 0;
    double total_s = 0;
    for (const std::string& f : files) {
      Row r = SolveOne(f, args->solver, args->time_limit_s, args->eps);
      solved += r.solved;
      total_s += r.time_s;
      std::printf("%-10s %7d %7d  %-20s %5d %9.2e %9.2e %9.2e %16.9e %9.3f %s\n", r.name.c_str(),
                  r.n, r.m, r.status.substr(0, 20).c_str(), r.iterations, r.res.primal, r.res.dual,
                  r.res.gap, r.objective, r.time_s, r.solved ? "yes" : "no");
      std::fflush(stdout);
      rows.push_back(std::move(r));
    }
    std::printf("total: %d / %zu solved to %.0e (%s), %.2f s\n", solved, rows.size(), args->eps,
                args->solver.c_str(), total_s);
    if (!args->json.empty()) {
      nlohmann::json j;
      j["solver"] = args->solver;
      j["eps"] = args->eps;
      j["time_limit_s"] = args->time_limit_s;
      for (const Row& r : rows)
        j["problems"].push_back({{"name", r.name}, {"n", r.n}, {"m", r.m}, {"status", r.status},
                                 {"iterations", r.iterations}, {"primal_residual", r.res.primal},
                                 {"dual_residual", r.res.dual}, {"duality_gap", r.res.gap},
                                 {"objective", r.objective}, {"time_s", r.time_s},
                                 {"solved", r.solved}});
      j["total"] = {{"problems", rows.size()}, {"solved", solved}, {"time_s", total_s}};
      std::ofstream out(args->json);
      if (!out) throw scenario::InputError(args->json + ": expected a writable file");
      out << j.dump(2) << "\n";
    }
  });
}

}  // namespace

STEPLAB_REGISTER_COMMAND(solve_qp, AddSolveQpCommand);

}  // namespace steplab::cli
