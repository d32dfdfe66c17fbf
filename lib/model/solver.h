// The interface every back-end implements (Ipopt, steplab's sparse and dense
// QP solvers). Structure is set up once, values are re-read every solve:
//
//   auto solver = solvers::MakeSolver("ipopt", options);   // solvers/registry.h
//   model::Solution sol;
//   for (each tick) { update problem values; solver->Solve(problem, &sol); }
//
// A solver sets up its workspace on the first Solve and again only when
// problem.structure_version() has changed. The `solution` argument is both
// the warm start (its x / y_rows / y_bounds, when sized for the problem and
// the back-end's warm_start option is on) and the output.
#ifndef STEPLAB_MODEL_SOLVER_H_
#define STEPLAB_MODEL_SOLVER_H_

#include <string>

#include "model/problem.h"
#include "model/solution.h"

namespace steplab::model {

class Solver {
 public:
  virtual ~Solver() = default;
  virtual const char* name() const = 0;
  virtual bool Supports(ProblemType type) const = 0;
  // Returns solution->status. Throws std::invalid_argument if the problem's
  // type is not supported; every other failure is reported in the status.
  virtual SolveStatus Solve(Problem& problem, Solution* solution) = 0;
};

}  // namespace steplab::model

#endif  // STEPLAB_MODEL_SOLVER_H_
