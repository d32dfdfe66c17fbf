// Back-ends by name, so that formulations, the CLI and benchmarks choose a
// solver from a string (a scenario file, a command-line flag):
//
//   auto solver = solvers::MakeSolver("ipopt", {{"tol", 1e-9}});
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
// (without the qp solvers, "auto" always uses ipopt). "auto" passes its
// options to the back-end it picks, which checks them (so options meant for
// one back-end may be rejected by another; use a concrete name then).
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
// known names) and whatever the back-end throws for bad options.
std::unique_ptr<model::Solver> MakeSolver(const std::string& name,
                                          const model::SolverOptions& options = {});

// The known names, "auto" last.
std::vector<std::string> SolverNames();

// The back-end "auto" uses for `problem` ("dense", "pdas", "sparse" or "ipopt").
const char* AutoSolverName(const model::Problem& problem);

}  // namespace steplab::solvers

#endif  // STEPLAB_SOLVERS_REGISTRY_H_
