// Back-ends by name, so that formulations, the CLI and benchmarks choose a
// solver from a string (a scenario file, a command-line flag):
//
//   auto solver = solvers::MakeSolver("ipopt", {{"tolerance", 1e-9}});
//   solver->Solve(problem, &solution);
//
// Names: "ipopt" (solvers/ipopt, any problem); "sparse", "dense" and "pdas"
// (steplab's own QP solvers, solvers/qp, LP/QP only; present when steplab::qp
// is built);
// "auto" picks per problem at Solve time, in this order:
//   LP/QP with n ≤ 60 variables -> dense;
//   QP (not LP) whose linear rows, besides the variable bounds, number at
//     most 10 % of n (mostly bounds: the IS-MPC offset formulation) -> pdas;
//   n ≤ 1000 with dense linear rows (at least 20 % of rows × n structural
//     entries: a condensed MPC) -> dense;
//   other LP/QP -> sparse; NLP -> ipopt
// (without the qp solvers, "auto" always uses ipopt). Solution::selection
// says which rule fired for each back-end and what answered.
//
// Options. Every back-end takes the common options (model/solver_options.h:
// tolerance, max_iterations, time_limit_s, warm_start) under one name and
// type, plus its own. "auto" makes every back-end it may pick in MakeSolver,
// each with the unscoped options and its own scoped ones ("pdas.max_iterations"
// goes to pdas only and wins there over "max_iterations"), so that a typo,
// a wrong type, a value out of range, or an unscoped option some back-end does
// not know throws std::invalid_argument from MakeSolver, never mid-loop.
#ifndef STEPLAB_SOLVERS_REGISTRY_H_
#define STEPLAB_SOLVERS_REGISTRY_H_

#include <memory>
#include <string>
#include <vector>

#include "model/solver.h"
#include "model/solver_options.h"

namespace steplab::solvers {

// Largest LP/QP (number of variables) that "auto" gives to the dense solver.
inline constexpr int kAutoDenseMaxVariables = 60;
// Larger LP/QPs still go to the dense solver when their linear rows are dense:
// up to this many variables, with at least this structural density of A.
inline constexpr int kAutoDenseRowsMaxVariables = 1000;
inline constexpr double kAutoDenseRowsMinDensity = 0.2;
// QPs with at most this many linear rows per variable (bounds aside) go to
// pdas: the primal-dual active-set method pays one sparse factorisation per
// iteration and few iterations when most constraints are bounds (it falls
// back to the interior point when it does not converge; docs/qp-solvers.md).
inline constexpr double kAutoPdasMaxRowsPerVariable = 0.1;

// Throws std::invalid_argument for an unknown name (the message lists the
// known names) and for any bad option (every back-end checks its options in
// its constructor; "auto" makes all its candidates here).
std::unique_ptr<model::Solver> MakeSolver(const std::string& name,
                                          const model::SolverOptions& options = {});

// The option table of a concrete back-end ("ipopt", "sparse", "dense",
// "pdas"; nullptr for "auto" and unknown names): names, types, defaults.
const model::OptionTable* OptionTableFor(const std::string& name);

// The back-ends "auto" may pick, in the order its rule considers them.
std::vector<std::string> AutoCandidates();

// The known names, "auto" last.
std::vector<std::string> SolverNames();

// The back-end "auto" uses for `problem` ("dense", "pdas", "sparse" or "ipopt").
const char* AutoSolverName(const model::Problem& problem);

}  // namespace steplab::solvers

#endif  // STEPLAB_SOLVERS_REGISTRY_H_
