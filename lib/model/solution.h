// What a solver returns: status, primal and dual values, objective,
// iterations and a time split. Reused across solves (vectors keep their
// capacity), so a real-time loop allocates nothing after the first solve.
#ifndef STEPLAB_MODEL_SOLUTION_H_
#define STEPLAB_MODEL_SOLUTION_H_

#include <Eigen/Dense>
#include <string>

namespace steplab::model {

enum class SolveStatus {
  kNotSolved,          // no solve has run yet
  kSolved,             // converged to the requested tolerances
  kSolvedInaccurate,   // converged to the solver's "acceptable" tolerances
  kPrimalInfeasible,   // the constraints cannot be met
  kDualInfeasible,     // the objective is unbounded below
  kIterationLimit,
  kTimeLimit,
  kNumericalFailure,
  kInvalidProblem,     // rejected before solving (non-convex P, NaN, ...)
};

const char* ToString(SolveStatus status);

// printf into a fixed buffer of `size` bytes (cut to fit; no allocation for
// the %s, %d, %g conversions steplab uses). Append adds to what is there.
void FormatText(char* buffer, int size, const char* format, ...)
    __attribute__((format(printf, 3, 4)));
void AppendText(char* buffer, int size, const char* format, ...)
    __attribute__((format(printf, 3, 4)));
// The same for one string and one integer, without printf's parsing: the
// messages every solve writes (a few tens of ns instead of a few hundred).
void AppendString(char* buffer, int size, const char* text);
void AppendInt(char* buffer, int size, long value);
inline bool IsSuccess(SolveStatus s) {
  return s == SolveStatus::kSolved || s == SolveStatus::kSolvedInaccurate;
}

struct SolveTiming {
  double update_s = 0;      // refreshing the lowered problem from new values
  double evaluation_s = 0;  // evaluating functions and derivatives
  double solver_s = 0;      // inside the solver proper
  double total_s = 0;
};

// Capacities of the texts a Solution carries (bytes, with the final '\0';
// longer texts are cut).
inline constexpr int kSolutionMessageSize = 192;
inline constexpr int kSolutionSelectionSize = 384;

struct Solution {
  SolveStatus status = SolveStatus::kNotSolved;
  // The back-end's own status name (e.g. "Solve_Succeeded"); static storage.
  const char* solver_status = "";
  // The concrete back-end that produced it ("ipopt", "sparse", "dense"; the
  // one "auto" picked); static storage, "" until a solve.
  const char* backend = "";
  // Why the solve stopped, one line in the back-end's words, e.g.
  // "iteration limit reached (max_iterations = 200)", Ipopt's status text,
  // or for invalid_problem what is wrong ("linear constraint 'sum': upper
  // bound 0 is nan"). Fixed storage: setting it never allocates.
  char message[kSolutionMessageSize] = "";
  // "auto" only ("" otherwise): why each back-end was chosen or passed over
  // and what answered, e.g. "dense: no (n = 338 > 60); pdas: chosen (20
  // linear rows <= 0.1 n = 33.8) -> pdas: solved". Fixed storage.
  char selection[kSolutionSelectionSize] = "";
  Eigen::VectorXd x;         // primal values, problem layout (use BlockValue)
  // Duals. Sign convention: y > 0 when the upper side is active, y < 0 when
  // the lower side is; stationarity reads ∇f + Jᵀ y_rows + y_bounds = 0.
  Eigen::VectorXd y_rows;    // one per constraint row (linear rows first)
  Eigen::VectorXd y_bounds;  // one per variable
  double objective = 0;
  int iterations = 0;
  // Residuals of the returned point, absolute, infinity norm.
  double primal_residual = 0, dual_residual = 0, duality_gap = 0;
  SolveTiming timing;
};

}  // namespace steplab::model

#endif  // STEPLAB_MODEL_SOLUTION_H_
