// steplab's QP solvers behind the layer's solver interface (model/solver.h),
// by name in solvers/registry.h:
//
//   "sparse"  SparseIpmSolver (sparse_ipm_solver.h), any size of LP/QP
//   "dense"   DenseActiveSetSolver (dense_active_set_solver.h), small LP/QP
//   "pdas"    PrimalDualActiveSetSolver (primal_dual_active_set_solver.h),
//             QPs that are mostly variable bounds with a sparse P; falls back
//             to SparseIpmSolver when it cannot finish (Solution::backend is
//             then "pdas(sparse)")
//
// Each adapter lowers the problem (Problem::LowerToQp), sets up its workspace
// on the first solve and again only when problem.structure_version() changes,
// and splits the duals into y_rows (the linear rows) and y_bounds (the n
// variable bounds, the last n rows of the lowered A). Options are checked
// against the tables below (docs/qp-solvers.md lists them) when the solver is
// made; unknown names or wrong types throw std::invalid_argument. A rejected
// problem (non-convex P, NaN/Inf data: model::FindInvalidData, on every solve,
// the first of a structure included) returns kInvalidProblem, with the reason
// in Solution::message and LastMessage(). Solution::message says why every
// solve stopped ("converged after 9 iterations", "iteration limit reached
// (max_iterations = 50)", "fell back to sparse after: ...").
#ifndef STEPLAB_QP_QP_SOLVERS_H_
#define STEPLAB_QP_QP_SOLVERS_H_

#include <memory>
#include <string>
#include <vector>

#include "model/solver.h"
#include "model/solver_options.h"

namespace steplab::qp {

const model::OptionTable& SparseSolverOptions();
const model::OptionTable& DenseSolverOptions();
const model::OptionTable& PdasSolverOptions();

std::unique_ptr<model::Solver> MakeSparseSolver(const model::SolverOptions& options = {});
std::unique_ptr<model::Solver> MakeDenseSolver(const model::SolverOptions& options = {});
std::unique_ptr<model::Solver> MakePdasSolver(const model::SolverOptions& options = {});

// For a solver made by MakePdasSolver: the solves that fell back to the
// sparse interior-point solver since it was made (0 for other solvers).
long PdasFallbacks(const model::Solver& solver);

// The reason the last solve rejected its problem ("" otherwise), for a
// solver made by MakeSparseSolver / MakeDenseSolver / MakePdasSolver.
const std::string& LastMessage(const model::Solver& solver);

}  // namespace steplab::qp

#endif  // STEPLAB_QP_QP_SOLVERS_H_
