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
#include <vector>

#include "model/problem.h"
#include "model/solution.h"

namespace steplab::model {

// The data check every back-end runs before solving (so that NaN/Inf data
// is kInvalidProblem from every back-end, on every solve, and never throws):
// returns true, with what is wrong written into `message` (fixed storage of
// `size` bytes), when a value the solver reads is not a number it can use —
// a quadratic cost's P entry, q entry or constant that is not finite, a
// linear constraint's coefficient that is not finite, a row or variable
// bound that is NaN, a lower bound of +inf or an upper bound of -inf (no x
// meets it) or lower > upper. The first one found is named by its term (or
// block) and local index. Allocates nothing.
bool FindInvalidData(const Problem& problem, char* message, int size);

class Solver {
 public:
  virtual ~Solver() = default;
  virtual const char* name() const = 0;
  virtual bool Supports(ProblemType type) const = 0;
  // Returns solution->status. Throws std::invalid_argument if the problem's
  // type is not supported; every other failure is reported in the status.
  virtual SolveStatus Solve(Problem& problem, Solution* solution) = 0;

  // Warm-start hint before the next Solve, for a back-end that keeps a
  // factorisation across solves: the next problem continues the last one
  // shifted (an MPC horizon moved on). Row i of the lowered QP (QpData: the
  // linear rows, then one row per variable bound) continues row row_from[i]
  // of the last one (−1: new), variable j continues column_from[j] (−1: new).
  // Returns whether the back-end uses it (the dense active-set solver does;
  // by default nothing happens). May throw std::invalid_argument on maps
  // that do not fit the last problem.
  virtual bool SetWarmStartShift(const std::vector<int>& row_from,
                                 const std::vector<int>& column_from) {
    (void)row_from;
    (void)column_from;
    return false;
  }
};

}  // namespace steplab::model

#endif  // STEPLAB_MODEL_SOLVER_H_
