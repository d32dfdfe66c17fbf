// The offline footstep-timing problem: for a fixed number of steps, choose all
// impact times t_1..t_M of the free steps jointly (the anchor, the last given
// step, has time t_0) on the same cost and constraints as the greedy search:
//
//   min  Σ_j K_t/Δt_j² + K_x‖p_j − p_{j−1}‖²           (seed Eq. 2, summed)
//   s.t. t_min ≤ Δt_j ≤ t_max,  ‖p_j − p_{j−1}‖ ≤ d_max,  |θ_j − θ_{j−1}| ≤ θ_max
//        closed walks: t_{M−1} ≥ t_arrival (the last two feet stand at the goal)
//
// with p_j, θ_j the foot of seed Eq. 1 on the Hermite-interpolated unicycle
// trajectory at t_j (unicycle_trajectory.h): a C¹ function of t_j. Written
// once here, templated on the scalar, and used by both formulations (Ceres
// autodiff; Ipopt via dual numbers for the modelling layer's derivatives).
#ifndef STEPLAB_FOOTSTEPS_TIMING_PROBLEM_H_
#define STEPLAB_FOOTSTEPS_TIMING_PROBLEM_H_

#include <ceres/jet.h>

#include <string>
#include <vector>

#include "footsteps/plan_metrics.h"
#include "footsteps/planner_settings.h"
#include "footsteps/unicycle_trajectory.h"
#include "walk/footstep_plan.h"

namespace steplab::footsteps {

inline double ScalarValue(double x) { return x; }
template <typename T, int N>
double ScalarValue(const ceres::Jet<T, N>& x) {
  return ScalarValue(x.a);
}

struct TimingProblem {
  const UnicycleTrajectory* trajectory = nullptr;  // starts at the anchor's time
  PlannerSettings settings;
  walk::Footstep anchor;         // the last given step
  std::vector<walk::Foot> feet;  // foot of each free step, in order
  bool closed = false;           // the walk closes at the goal
  double arrival_time_s = 0;     // the unicycle's arrival (closed walks)

  int num_free() const { return static_cast<int>(feet.size()); }

  // Foot j (free index) landing at time t: (x, y, yaw).
  template <typename T>
  void Foot(int j, const T& t_s, T foot_out[3]) const {
    T pose[3];
    trajectory->Interpolate(trajectory->IntervalIndex(ScalarValue(t_s)), t_s, pose);
    FootFromPose(pose, feet[j] == walk::Foot::kLeft, settings.ell_m, foot_out);
  }

  // Δt, Δx (2) and Δθ of free step j landing at t_j after its predecessor at
  // t_prev (the anchor's time for j = 0; then t_prev is ignored).
  template <typename T>
  void StepQuantities(int j, const T& t_prev, const T& t_j, T* dt, T dx[2], T* dtheta) const {
    T prev[3], cur[3];
    T tp = t_prev;
    if (j == 0) {
      tp = T(anchor.t_impact_s);
      prev[0] = T(anchor.position.x());
      prev[1] = T(anchor.position.y());
      prev[2] = T(anchor.yaw_rad);
    } else {
      Foot(j - 1, t_prev, prev);
    }
    Foot(j, t_j, cur);
    *dt = t_j - tp;
    dx[0] = cur[0] - prev[0];
    dx[1] = cur[1] - prev[1];
    *dtheta = cur[2] - prev[2];
  }

  // φ of free step j.
  template <typename T>
  T StepCost(int j, const T& t_prev, const T& t_j) const {
    T dt, dx[2], dth;
    StepQuantities(j, t_prev, t_j, &dt, dx, &dth);
    return T(settings.k_t) / (dt * dt) + T(settings.k_x) * (dx[0] * dx[0] + dx[1] * dx[1]);
  }

  // Impact times of free steps → the whole plan (kept steps from `base`, whose
  // last step is the anchor).
  walk::FootstepPlan ToPlan(const walk::FootstepPlan& base,
                            const std::vector<double>& impact_times_s) const;
  // Total cost and the violations of the constraints above.
  double Cost(const std::vector<double>& impact_times_s) const;
  ConstraintViolation Violation(const std::vector<double>& impact_times_s) const;
};

// Checks the problem is well formed (trajectory set, at least one free step,
// times sized) and throws std::invalid_argument otherwise.
void CheckTimingProblem(const TimingProblem& problem, const std::vector<double>& times_s);

// What an optimizer returns (impact times of the free steps).
struct TimingSolution {
  std::vector<double> impact_times_s;
  int iterations = 0;
  double solve_time_s = 0;
  std::string status;  // the solver's own
  bool converged = false;
};

}  // namespace steplab::footsteps

#endif  // STEPLAB_FOOTSTEPS_TIMING_PROBLEM_H_
