#include "footsteps/ipopt_timing.h"

#include <chrono>

#include "footsteps/timing_nlp.h"
#include "ipopt/ipopt_solver.h"
#include "model/problem.h"

namespace steplab::footsteps {

TimingSolution OptimizeTimingIpopt(const TimingProblem& problem,
                                   const std::vector<double>& initial_times) {
  const auto start = std::chrono::steady_clock::now();
  model::Problem nlp;
  BuildTimingNlp(&problem, initial_times, &nlp);
  ipopt::IpoptSolver solver({{"tol", 1e-10}});
  model::Solution solution;
  solver.Solve(nlp, &solution);
  TimingSolution out;
  out.status = solution.solver_status;
  out.iterations = solution.iterations;
  out.converged = model::IsSuccess(solution.status);
  if (solution.x.size() == problem.num_free()) {
    out.impact_times_s.assign(solution.x.data(), solution.x.data() + solution.x.size());
  } else {
    out.impact_times_s = initial_times;
  }
  out.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace steplab::footsteps
