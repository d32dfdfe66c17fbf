// Order statistics of per-tick solve times (nearest-rank percentiles).
#ifndef STEPLAB_SIM_SOLVE_STATS_H_
#define STEPLAB_SIM_SOLVE_STATS_H_

#include <vector>

namespace steplab::sim {

struct SolveTimeStats {
  int count = 0;  // solves the statistics are over
  double median_us = 0, p90_us = 0, p99_us = 0, max_us = 0;
};

// The nearest-rank p-th percentile (p in [0, 100]) of `values`; 0 if empty.
double Percentile(std::vector<double> values, double p);
SolveTimeStats ComputeSolveTimeStats(const std::vector<double>& solve_times_us);

}  // namespace steplab::sim

#endif  // STEPLAB_SIM_SOLVE_STATS_H_
