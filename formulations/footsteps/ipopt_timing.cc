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
  // Limits tightened by 1e-9 and Ipopt's bound relaxation off, so that the
  // optimum meets the true limits (the planner checks at 1e-9).
  BuildTimingNlp(&problem, initial_times, &nlp, /*margin=*/1e-9);
  ipopt::IpoptSolver solver({{"tol", 1e-10},
                             {"bound_relax_factor", 0.0},
                             {"honor_original_bounds", std::string("yes")},
                             {"constr_viol_tol", 1e-10}});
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
