#include "footsteps/timing_problem.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace steplab::footsteps {

void CheckTimingProblem(const TimingProblem& p, const std::vector<double>& times) {
  if (p.trajectory == nullptr) throw std::invalid_argument("TimingProblem: no trajectory");
  if (p.num_free() < 1) throw std::invalid_argument("TimingProblem: no free step");
  if (static_cast<int>(times.size()) != p.num_free()) {
    throw std::invalid_argument("TimingProblem: " + std::to_string(times.size()) +
                                " impact times for " + std::to_string(p.num_free()) +
                                " free steps");
  }
}

walk::FootstepPlan TimingProblem::ToPlan(const walk::FootstepPlan& base,
                                         const std::vector<double>& times) const {
  CheckTimingProblem(*this, times);
  walk::FootstepPlan plan = base;
  for (int j = 0; j < num_free(); ++j) {
    double f[3];
    Foot(j, times[j], f);
    walk::Footstep step;
    step.position = {f[0], f[1]};
    step.yaw_rad = f[2];
    step.foot = feet[j];
    step.t_impact_s = times[j];
    plan.steps.push_back(step);
  }
  return plan;
}

double TimingProblem::Cost(const std::vector<double>& times) const {
  CheckTimingProblem(*this, times);
  double cost = 0;
  for (int j = 0; j < num_free(); ++j) cost += StepCost(j, j > 0 ? times[j - 1] : 0.0, times[j]);
  return cost;
}

ConstraintViolation TimingProblem::Violation(const std::vector<double>& times) const {
  CheckTimingProblem(*this, times);
  ConstraintViolation v;
  const PlannerSettings& s = settings;
  for (int j = 0; j < num_free(); ++j) {
    double dt, dx[2], dth;
    StepQuantities(j, j > 0 ? times[j - 1] : 0.0, times[j], &dt, dx, &dth);
    v.duration_s = std::max({v.duration_s, s.t_min_s - dt, dt - s.t_max_s});
    v.distance_m = std::max(v.distance_m, std::hypot(dx[0], dx[1]) - s.d_max_m);
    v.angle_rad = std::max(v.angle_rad, std::abs(dth) - s.theta_max_rad);
  }
  if (closed) {
    const int j = std::max(0, num_free() - 2);
    v.arrival_s = std::max(0.0, arrival_time_s - times[j]);
  }
  return v;
}

}  // namespace steplab::footsteps
