// Solves HS071 with steplab's Ipopt back-end and prints the solution.
//   example_hs071 [solver options as name=value ...]   e.g. tol=1e-10 print_level=5
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "hs071.h"
#include "model/problem.h"
#include "solvers/registry.h"

namespace {

// "name=value" -> an option: int if it parses as one, else double, else string.
void ParseOption(const std::string& arg, steplab::model::SolverOptions* options) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("option '" + arg + "': expected name=value");
  const std::string name = arg.substr(0, eq), value = arg.substr(eq + 1);
  char* end = nullptr;
  const long i = std::strtol(value.c_str(), &end, 10);
  if (!value.empty() && *end == '\0') {
    (*options)[name] = static_cast<int>(i);
    return;
  }
  const double d = std::strtod(value.c_str(), &end);
  if (!value.empty() && *end == '\0') {
    (*options)[name] = d;
    return;
  }
  (*options)[name] = value;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace steplab;
  try {
    model::SolverOptions options;
    for (int i = 1; i < argc; ++i) ParseOption(argv[i], &options);
    model::Problem problem;
    examples::hs071::AddHs071(&problem);
    auto solver = solvers::MakeSolver("ipopt", options);
    model::Solution solution;
    solver->Solve(problem, &solution);

    std::printf("HS071 (%s, %d variables, %d constraint rows) solved by %s\n",
                model::ToString(problem.type()), problem.num_variables(), problem.nlp_num_rows(),
                solver->name());
    std::printf("status      %s (%s)\n", model::ToString(solution.status), solution.solver_status);
    std::printf("iterations  %d\n", solution.iterations);
    std::printf("objective   %.10f   (reference 17.0140173)\n", solution.objective);
    const auto x = model::BlockValue(problem, solution, "x");
    for (int i = 0; i < 4; ++i) std::printf("x[%d]        %.10f\n", i, x[i]);
    std::printf("y_rows      %.6f %.6f   (product >= 25, sum of squares = 40)\n",
                solution.y_rows[0], solution.y_rows[1]);
    std::printf("residuals   primal %.2e  dual %.2e  complementarity %.2e\n",
                solution.primal_residual, solution.dual_residual, solution.duality_gap);
    std::printf("time [ms]   update %.3f  evaluation %.3f  solver %.3f  total %.3f\n",
                1e3 * solution.timing.update_s, 1e3 * solution.timing.evaluation_s,
                1e3 * solution.timing.solver_s, 1e3 * solution.timing.total_s);
    return model::IsSuccess(solution.status) ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "example_hs071: %s\n", e.what());
    return 2;
  }
}
