#include "model/solution.h"

#include <algorithm>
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

void AppendString(char* buffer, int size, const char* text) {
  if (size <= 0) return;
  int used = static_cast<int>(strnlen(buffer, static_cast<size_t>(size)));
  while (used < size - 1 && *text != '\0') buffer[used++] = *text++;
  buffer[std::min(used, size - 1)] = '\0';
}

void AppendInt(char* buffer, int size, long value) {
  char digits[24];
  int n = 0;
  unsigned long v = value < 0 ? 0ul - static_cast<unsigned long>(value)
                              : static_cast<unsigned long>(value);
  do {
    digits[n++] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v != 0);
  char text[26];
  int t = 0;
  if (value < 0) text[t++] = '-';
  while (n > 0) text[t++] = digits[--n];
  text[t] = '\0';
  AppendString(buffer, size, text);
}

}  // namespace steplab::model
