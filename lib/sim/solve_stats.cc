#include "sim/solve_stats.h"

#include <algorithm>
#include <cmath>

namespace steplab::sim {

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double n = static_cast<double>(values.size());
  const long rank = std::max(1L, static_cast<long>(std::ceil(p / 100.0 * n)));
  return values[std::min<long>(rank, static_cast<long>(values.size())) - 1];
}

SolveTimeStats ComputeSolveTimeStats(const std::vector<double>& t) {
  SolveTimeStats s;
  s.count = static_cast<int>(t.size());
  if (t.empty()) return s;
  s.median_us = Percentile(t, 50);
  s.p90_us = Percentile(t, 90);
  s.p99_us = Percentile(t, 99);
  s.max_us = *std::max_element(t.begin(), t.end());
  return s;
}

}  // namespace steplab::sim
