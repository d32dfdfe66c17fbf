#include "sim/plan_comparison.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace steplab::sim {

PlanChange ComparePlans(const walk::FootstepPlan& nominal, const walk::FootstepPlan& executed,
                        double tol_m, double tol_s) {
  PlanChange c;
  const int common = std::min(nominal.size(), executed.size());
  for (int j = 0; j < common; ++j) {
    const double dp = (executed.steps[j].position - nominal.steps[j].position).norm();
    const double dt = std::abs(executed.steps[j].t_impact_s - nominal.steps[j].t_impact_s);
    c.max_step_change_m = std::max(c.max_step_change_m, dp);
    c.max_timing_change_s = std::max(c.max_timing_change_s, dt);
    if (dp > tol_m || dt > tol_s) ++c.steps_adapted;
  }
  c.steps_adapted += std::abs(nominal.size() - executed.size());
  return c;
}

}  // namespace steplab::sim
