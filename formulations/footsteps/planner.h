// The footstep planner: unicycle trajectory → greedy search → (optionally)
// offline timing optimisation with Ceres or Ipopt, and replanning from any
// footstep. Seed §2.1.1, [UNICYCLE]; docs/footstep-planning.md.
//
//   FootstepPlanner planner(DefaultPlannerSettings(walk::RobotPreset("hrp4_seed")));
//   WalkRequest walk;  walk.goal = {1.7, 0};  walk.num_steps = 10;
//   PlanResult greedy = planner.Plan(walk, TimingMethod::kGreedy);
//   PlanResult ceres = planner.Plan(walk, TimingMethod::kCeres);
#ifndef STEPLAB_FOOTSTEPS_PLANNER_H_
#define STEPLAB_FOOTSTEPS_PLANNER_H_

#include <string>

#include "footsteps/plan_metrics.h"
#include "footsteps/planner_settings.h"
#include "footsteps/unicycle_trajectory.h"
#include "footsteps/walk_request.h"
#include "walk/footstep_plan.h"

namespace steplab::footsteps {

struct PlanResult {
  walk::FootstepPlan plan;
  TimingMethod method = TimingMethod::kGreedy;
  // Steps before this index were given (the initial feet, or the steps kept
  // when replanning); cost and violation are over the steps from it on.
  int first_planned = 2;
  double cost = 0;                // φ = Σ K_t/Δt² + K_x‖Δx‖² over the planned steps
  double greedy_cost = 0;         // the greedy plan's φ (the optimizers' start)
  ConstraintViolation violation;  // largest, per kind, over the planned steps
  double solve_time_s = 0;        // greedy search or optimizer wall time
  int iterations = 0;             // optimizer iterations (0 for greedy)
  bool reached_goal = false;      // the last two feet stand side by side at the goal
  // "greedy", or the optimizer's status, with " (restored)" if the optimum was
  // pulled back to the feasible set towards the greedy start, or
  // " (kept greedy)" if the optimizer did not improve on the greedy plan.
  std::string status;
};

class FootstepPlanner {
 public:
  // Validates the settings (scenario::InputError).
  explicit FootstepPlanner(const PlannerSettings& settings);
  const PlannerSettings& settings() const { return settings_; }

  // The walk from its start in double support: steps[0] the first swing
  // foot's initial placement, steps[1] the stance foot's, both at t_start.
  PlanResult Plan(const WalkRequest& walk) { return Plan(walk, settings_.timing); }
  PlanResult Plan(const WalkRequest& walk, TimingMethod method);

  // Keeps steps[0..last_kept] of `current` unchanged (executed, or adapted by
  // a step adapter: its position, yaw and time are used as given) and plans
  // the rest to the walk's goal from a unicycle restarted at the pose of step
  // last_kept's foot frame (position ∓ R(yaw)(0, ℓ/2)) at its impact time.
  // With walk.num_steps > 0 the plan keeps 2 + num_steps steps in all.
  // Throws std::invalid_argument if last_kept is not in [1, size − 1].
  PlanResult Replan(const walk::FootstepPlan& current, int last_kept, const WalkRequest& walk,
                    TimingMethod method = TimingMethod::kGreedy);

  // The unicycle trajectory of the last Plan/Replan call.
  const UnicycleTrajectory& trajectory() const { return trajectory_; }

 private:
  PlanResult PlanFrom(walk::FootstepPlan base, const Eigen::Vector2d& start, double start_yaw,
                      const WalkRequest& walk, TimingMethod method);

  PlannerSettings settings_;
  UnicycleTrajectory trajectory_;
};

}  // namespace steplab::footsteps

#endif  // STEPLAB_FOOTSTEPS_PLANNER_H_
