#include "model/solution.h"

namespace steplab::model {

const char* ToString(SolveStatus status) {
  switch (status) {
    case SolveStatus::kNotSolved: return "not_solved";
    case SolveStatus::kSolved: return "solved";
    case SolveStatus::kSolvedInaccurate: return "solved_inaccurate";
    case SolveStatus::kPrimalInfeasible: return "primal_infeasible";
    case SolveStatus::kDualInfeasible: return "dual_infeasible";
    case SolveStatus::kIterationLimit: return "iteration_limit";
    case SolveStatus::kTimeLimit: return "time_limit";
    case SolveStatus::kNumericalFailure: return "numerical_failure";
    case SolveStatus::kInvalidProblem: return "invalid_problem";
  }
  return "unknown";
}

}  // namespace steplab::model
