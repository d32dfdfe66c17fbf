// The DCM three-layer controller with the step adapter (seed §2; [DCM],
// [ADAPT]; formulations.md §3), as a sim::Controller. Every control tick:
//
//  1. In single support of foot k (1 ≤ k ≤ N−2), if the adapter is enabled:
//     solve the step adapter QP (step_adapter.h) with the measured DCM and, as
//     r₁, the VRP the simplified model control commands now on the current
//     reference (in single support the reference VRP is the foot centre, so
//     r₁ differs from it by K(ξ − ξ_ref) only), against the nominal next step, ξ^eos and impact
//     time taken when this single support began. If the solution moves the next footstep or its
//     ξ^eos by more than 0.01 m or its impact by more than 0.01 s with respect to the current plan
//     (replanning_rule.h), replan: footstep k+1 and its impact become the adapter's, the later
//     footsteps are replanned from it (the footstep planner, or shifted by the same displacement
//     and time change: DcmSettings::later_steps), and the DCM reference is regenerated from step k
//     with ξ_k^eos = r_T + γ_T (dcm_reference.h). With swing_reach, a planned step the swing foot
//     cannot make by its touch-down (StepAdapter::ReachShortfall) is replanned whatever the
//     thresholds.
//  2. VRP command from the reference, r = ξ_ref − ξ̇_ref/ω + K(ξ − ξ_ref)
//     (simplified_model_control.h; by default with the feedforward's exact
//     zero-order-hold equivalent over the control period), held constant
//     over the tick.
//  3. VRP feasibility monitor: signed distance of the commanded VRP to the
//     support polygon of the (possibly new) plan at t (vrp_monitor.h). The
//     controller never saturates the VRP itself; in physical plant mode the
//     plant projects it onto the support polygon (sim/plant.h).
//
// The adapter sees the measured swing foot (PlantState::swing, when it is
// active and lands as footstep k+1) or, without one, footstep k−1 as the
// lift-off point (step_adapter.h, "Swing reach"). Executed footsteps that
// landed elsewhere than planned replace the plan's (OnFootstepLanded).
//
// User terms (the same hook as IS-MPC's, ismpc_controller.h): terms added to
// step_adapter()->problem() after construction, over the adapter's blocks
// (StepAdapter::step_block() etc., stance frame), have their values set by
// the tick hook (SetTickHook) every tick the adapter is solved, between
// steplab's Update and the solve; adapter_tick() tells it which support
// foot and which landing footstep the tick's QP is about.
//
// Solver failures: the solve's status goes into the command (and the log);
// the fallback is to keep the current plan (the last accepted adapter
// solution, or the nominal plan if none) and the current reference, i.e. no
// replanning this tick; command.fallback is set. A planner failure when
// replanning the later steps falls back to shifting them (counted in stats).
//
// Allocation: the per-tick path allocates nothing except inside the solver
// (Ipopt allocates per solve; the native QP back-ends do not) and when a
// replan calls the footstep planner (an event, not every tick).
#ifndef STEPLAB_DCM_DCM_CONTROLLER_H_
#define STEPLAB_DCM_DCM_CONTROLLER_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dcm/dcm_reference.h"
#include "dcm/dcm_settings.h"
#include "dcm/simplified_model_control.h"
#include "dcm/step_adapter.h"
#include "dcm/vrp_monitor.h"
#include "model/solver.h"
#include "control/controller.h"
#include "walk/footstep_plan.h"
#include "walk/robot.h"

namespace steplab::dcm {

// Replans the footsteps after `last_kept` (kept as given) of `plan`, e.g.
// footsteps::FootstepPlanner::Replan towards the walk's goal.
using LaterStepsPlanner =
    std::function<walk::FootstepPlan(const walk::FootstepPlan& plan, int last_kept)>;

struct DcmControllerStats {
  int ticks = 0;
  int adapter_solves = 0;
  int adapter_failures = 0;          // solves whose status was not a success
  int replans = 0;                   // ticks where the replanning rule fired
  int window_empty_ticks = 0;        // T_lo > T_hi: T = T_lo, beyond T_max (step_adapter.h)
  int reach_raised_ticks = 0;        // the swing reach raised the earliest touch-down
  int reach_override_ticks = 0;      // the reach box and the kinematic region were disjoint
  int reach_unresolved_ticks = 0;    // touch-down still earlier than the swing needs
  double max_reach_shortfall_s = 0;  // largest such shortfall
  int reach_forced_replans = 0;      // replans because the plan's step was out of reach
  int footsteps_relocated = 0;       // OnFootstepLanded calls that moved a footstep
  int planner_failures = 0;          // later steps shifted because the planner threw
  double max_dcm_error_m = 0;        // max ‖ξ − ξ_ref‖ at the start of a tick
  double sum_sq_dcm_error = 0;       // for the RMS
  double max_solve_time_s = 0;
  double rms_dcm_error_m() const;
};

// The step adapter's tick, for a tick hook (world frame unless said).
struct StepAdapterTick {
  double t_s = 0;         // now
  int stance_step = -1;   // k: plan().steps[k] is the support foot
  int landing_step = -1;  // k + 1: the footstep the QP places (r_T)
  walk::Footstep stance;  // the support foot: centre [m], yaw [rad], side, impact [s]
  walk::Foot landing_foot = walk::Foot::kLeft;  // the side of footstep k + 1
};

class DcmController : public sim::Controller {
 public:
  // Called every tick the step adapter QP is solved (single support of a
  // foot k with 1 ≤ k ≤ N−2, adapter enabled), after steplab wrote the
  // tick's values into the QP and before the solve, with this controller
  // (adapter_tick(), step_adapter()'s blocks and stance frame) and the QP,
  // step_adapter()->problem(), to update the values of terms the user added
  // to it. Once per tick: the swing reach's re-solves keep what it wrote.
  using TickHook = std::function<void(const DcmController&, model::Problem&)>;

  // Throws std::invalid_argument for a plan with fewer than 3 footsteps,
  // invalid settings, a null solver, or later_steps = planner without a
  // planner function.
  DcmController(const walk::RobotParams& robot, const walk::FootstepPlan& nominal,
                const DcmSettings& settings, std::unique_ptr<model::Solver> solver,
                LaterStepsPlanner planner = {}, double control_period_s = 0.01);

  std::string name() const override { return "dcm"; }
  std::vector<std::string> LogColumns() const override;
  void Step(const sim::PlantState& state, sim::ControlCommand* command,
            double* log_values) override;
  const walk::FootstepPlan& plan() const override { return plan_; }
  // The executed footstep: footstep `step` of plan() is moved to `position`
  // (a landing somewhere other than planned), the later footsteps follow the
  // later_steps policy (replanned from it, or shifted by the same
  // displacement), and the DCM reference is regenerated from it with the
  // recursion (from step N−2 when it is the last footstep). A landing at the
  // planned position changes nothing. Throws std::invalid_argument for a
  // step outside [0, N) or a non-finite position.
  void OnFootstepLanded(int step, const Eigen::Vector2d& position) override;

  const walk::FootstepPlan& nominal_plan() const { return nominal_; }
  const DcmReference& reference() const { return reference_; }
  const VrpMonitor& vrp_monitor() const { return monitor_; }
  const DcmControllerStats& stats() const { return stats_; }
  const DcmSettings& settings() const { return settings_; }
  // The adapter (null when disabled).
  const StepAdapter* step_adapter() const { return adapter_.get(); }
  StepAdapter* step_adapter() { return adapter_.get(); }  // e.g. to add user terms to its QP
  // Throws std::invalid_argument when the adapter is disabled (adapt_steps
  // false: there is no QP to hook). An empty hook removes it.
  void SetTickHook(TickHook hook);
  // The tick of the last adapter solve (stance_step −1 before the first).
  const StepAdapterTick& adapter_tick() const { return adapter_tick_; }
  // The adapter's input of that tick (world frame, step_adapter.h).
  const StepAdapterInput& adapter_input() const { return adapter_input_; }

 private:
  // The nominal values of the single support of `stance`, taken when it began.
  struct Snapshot {
    int stance = -1;
    Eigen::Vector2d next_step = Eigen::Vector2d::Zero();
    Eigen::Vector2d dcm_eos = Eigen::Vector2d::Zero();
    double next_impact_s = 0;
  };
  void ApplyAdaptation(int stance, const StepAdapterResult& result);
  // Footstep `last_kept` + 1 onwards after footstep last_kept moved by dp and
  // its impact by dt: the planner, or shift them (kShift, no planner, or the
  // planner failed).
  void FollowLaterSteps(int last_kept, const Eigen::Vector2d& dp, double dt);

  walk::RobotParams robot_;
  DcmSettings settings_;
  double omega_;
  walk::FootstepPlan nominal_, plan_;
  DcmReference reference_;
  SimplifiedModelControl control_;
  double period_s_;
  std::unique_ptr<StepAdapter> adapter_;
  LaterStepsPlanner planner_;
  TickHook hook_;
  StepAdapterTick adapter_tick_;
  StepAdapterInput adapter_input_;
  VrpMonitor monitor_;
  Snapshot snapshot_;
  DcmControllerStats stats_;
};

}  // namespace steplab::dcm

#endif  // STEPLAB_DCM_DCM_CONTROLLER_H_
