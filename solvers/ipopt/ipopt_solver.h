// steplab's Ipopt back-end: solves any model::Problem (LP, QP or NLP) through
// Ipopt's TNLP interface, reading the problem's NLP view (Nlp* methods).
//
//   ipopt::IpoptSolver solver({{"tolerance", 1e-9}, {"time_limit_s", 0.5}});
//   model::Solution sol;
//   solver.Solve(problem, &sol);   // sol.status, sol.x, BlockValue(...)
//
// * Hessian: exact when problem.NlpHasExactHessian() (LP/QP always),
//   limited-memory (L-BFGS) otherwise; option hessian_approximation overrides.
// * LP/QP: Ipopt is told that the Jacobians and the Hessian are constant.
// * Options: steplab's own table (Options(), documented in docs/ipopt.md: the
//   common options tolerance, max_iterations, time_limit_s, warm_start of
//   every back-end, and Ipopt-specific ones) and any other Ipopt option by its
//   Ipopt name (tol, max_iter, max_cpu_time, mu_strategy, ...), checked
//   against Ipopt's registered options: unknown names, wrong types and
//   out-of-range values throw std::invalid_argument in the constructor, never
//   a silent no-op. A common option and the Ipopt option it sets (tolerance
//   and tol, max_iterations and max_iter) may not both be given.
// * Data: NaN/Inf values (model::FindInvalidData) give kInvalidProblem with
//   Solution::message naming the entry, before Ipopt is called.
// * ipopt.opt: NOT read. Ipopt reads ./ipopt.opt by default; steplab only
//   reads an options file when the option `option_file` names one.
// * The Ipopt application lives as long as the solver (initialised once); the
//   per-problem set-up is redone only when problem.structure_version() (or
//   the problem object) changes. Ipopt itself allocates during every solve, so
//   this back-end is not allocation-free (use the qp back-ends in a 10 ms loop).
// * Warm start: with warm_start = 1 and a `solution` sized for the problem
//   (x, y_rows, y_bounds), Ipopt starts from its primal and dual values.
#ifndef STEPLAB_IPOPT_IPOPT_SOLVER_H_
#define STEPLAB_IPOPT_IPOPT_SOLVER_H_

#include <memory>
#include <string>
#include <vector>

#include "model/solver.h"
#include "model/solver_options.h"

namespace steplab::ipopt {

class IpoptSolver : public model::Solver {
 public:
  // Throws std::invalid_argument on a bad option (see above), or when the
  // option file named by `option_file` cannot be read or is rejected by Ipopt.
  explicit IpoptSolver(const model::SolverOptions& options = {});
  ~IpoptSolver() override;
  IpoptSolver(const IpoptSolver&) = delete;
  IpoptSolver& operator=(const IpoptSolver&) = delete;

  const char* name() const override { return "ipopt"; }
  bool Supports(model::ProblemType) const override { return true; }
  model::SolveStatus Solve(model::Problem& problem, model::Solution* solution) override;

  // steplab's own options with their defaults (every other Ipopt option passes
  // through under its Ipopt name with Ipopt's default).
  static const model::OptionTable& Options();
  // Ipopt options steplab sets itself for each solve; passing them is an error
  // (use the steplab option named in the error message instead).
  static const std::vector<std::string>& ManagedIpoptOptions();
  // The options in effect: steplab's table resolved over the defaults, plus
  // the pass-through Ipopt options given.
  const model::SolverOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Ipopt's ApplicationReturnStatus (an int) -> the layer's status, and Ipopt's
// own name for it ("Solve_Succeeded", ...; static storage).
model::SolveStatus StatusFromIpopt(int application_return_status);
const char* IpoptStatusName(int application_return_status);

}  // namespace steplab::ipopt

#endif  // STEPLAB_IPOPT_IPOPT_SOLVER_H_
