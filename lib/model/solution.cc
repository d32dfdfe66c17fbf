#include "model/solution.h"

#include <cstdarg>
#include <cstdio>
#include <cstring>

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

void FormatText(char* buffer, int size, const char* format, ...) {
  if (size <= 0) return;
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, static_cast<size_t>(size), format, args);
  va_end(args);
}

void AppendText(char* buffer, int size, const char* format, ...) {
  if (size <= 0) return;
  const int used = static_cast<int>(strnlen(buffer, static_cast<size_t>(size)));
  if (used >= size - 1) return;
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer + used, static_cast<size_t>(size - used), format, args);
  va_end(args);
}

}  // namespace steplab::model
