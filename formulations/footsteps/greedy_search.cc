#include "footsteps/greedy_search.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "footsteps/plan_metrics.h"
#include "scenario/input_error.h"

namespace steplab::footsteps {

walk::Footstep FootAtSample(const UnicycleTrajectory& trajectory, int k, walk::Foot foot,
                            double ell_m) {
  const Eigen::Vector3d& q = trajectory.pose(k);
  const double pose[3] = {q[0], q[1], q[2]};
  double f[3];
  FootFromPose(pose, foot == walk::Foot::kLeft, ell_m, f);
  walk::Footstep step;
  step.position = {f[0], f[1]};
  step.yaw_rad = f[2];
  step.foot = foot;
  step.t_impact_s = trajectory.time(k);
  return step;
}

namespace {

[[noreturn]] void NoFeasibleSample(const PlannerSettings& s, int from_step, double t_from_s,
                                   bool any_distance, bool any_angle, double nearest_m,
                                   double smallest_turn_rad) {
  std::ostringstream msg;
  msg << "planner: no sample satisfies ";
  if (!any_distance) {
    msg << "d_max = " << s.d_max_m << " m from step " << from_step << " (t = " << t_from_s
        << " s; the nearest foot with t_min <= dt <= t_max is " << nearest_m << " m away)";
  } else if (!any_angle) {
    msg << "theta_max = " << s.theta_max_rad << " rad from step " << from_step
        << " (t = " << t_from_s << " s; the smallest yaw change with t_min <= dt <= t_max is "
        << smallest_turn_rad << " rad)";
  } else {
    msg << "d_max = " << s.d_max_m << " m and theta_max = " << s.theta_max_rad
        << " rad together from step " << from_step << " (t = " << t_from_s << " s)";
  }
  throw scenario::InputError(msg.str());
}

}  // namespace

GreedyOutcome GreedySearch(const UnicycleTrajectory& traj, const PlannerSettings& s,
                           int max_new_steps, walk::FootstepPlan* plan) {
  if (plan == nullptr || plan->size() < 2) {
    throw std::invalid_argument("GreedySearch: the plan needs at least the two initial feet");
  }
  if (std::abs(traj.time(0) - plan->steps.back().t_impact_s) > 1e-9) {
    throw std::invalid_argument("GreedySearch: the trajectory must start at the anchor's time");
  }
  GreedyOutcome out;
  const double dt = traj.dt_s();
  // Sample offsets of the time window, with a tolerance for rounding.
  const int k_lo = static_cast<int>(std::ceil(s.t_min_s / dt - 1e-9));
  const int k_hi = static_cast<int>(std::floor(s.t_max_s / dt + 1e-9));
  int anchor_sample = 0;
  bool anchor_at_goal = traj.arrival_index() == 0;
  while (max_new_steps < 0 || static_cast<int>(out.samples.size()) < max_new_steps) {
    const walk::Footstep anchor = plan->steps.back();
    const walk::Foot foot = walk::Other(anchor.foot);
    int best = -1;
    double best_cost = std::numeric_limits<double>::infinity();
    bool any_distance = false, any_angle = false;
    double nearest = std::numeric_limits<double>::infinity();
    double smallest_turn = std::numeric_limits<double>::infinity();
    for (int k = anchor_sample + k_lo; k <= anchor_sample + k_hi; ++k) {
      if (k >= traj.num_samples()) {
        throw std::logic_error("GreedySearch: trajectory too short for the time window");
      }
      const walk::Footstep cand = FootAtSample(traj, k, foot, s.ell_m);
      const double dist = (cand.position - anchor.position).norm();
      const double turn = std::abs(WrapAngle(cand.yaw_rad - anchor.yaw_rad));
      nearest = std::min(nearest, dist);
      smallest_turn = std::min(smallest_turn, turn);
      const bool dist_ok = dist <= s.d_max_m;
      const bool angle_ok = turn <= s.theta_max_rad;
      any_distance |= dist_ok;
      any_angle |= angle_ok;
      if (!dist_ok || !angle_ok) continue;
      const double cost = StepCost(anchor, cand, s);
      if (cost < best_cost) {
        best_cost = cost;
        best = k;
      }
    }
    if (best < 0) {
      NoFeasibleSample(s, plan->size() - 1, anchor.t_impact_s, any_distance, any_angle, nearest,
                       smallest_turn);
    }
    walk::Footstep step = FootAtSample(traj, best, foot, s.ell_m);
    plan->steps.push_back(step);
    out.samples.push_back(best);
    const bool at_goal = best >= traj.arrival_index();
    anchor_sample = best;
    if (at_goal && anchor_at_goal) {
      out.reached_goal = true;
      break;
    }
    anchor_at_goal = at_goal;
  }
  return out;
}

}  // namespace steplab::footsteps
