// The IS-MPC gait generator as a closed-loop controller (sim/controller.h):
// every control tick, from the measured CoM, CoM velocity and ZMP, all in
// the frame of the current support foot (support_frame.h: the plan, the
// nominal plan and the state are expressed in it, the result mapped back),
//   1. the horizon layout at t_k from the current plan (horizon.h),
//   2. the tail and the stability constraint (stability_constraint.h),
//   3. the feasibility region x_u^m, x_u^M (feasibility_region.h, logged),
//   4. step timing adaptation [TIMING] if x_u is outside it or within the
//      margin (step_timing_adaptation.h; then 1–3 again), no shorter than the
//      swing foot needs (swing_reach, step_reach.h),
//   5. the swing foot's reach of the first adaptable footstep (swing_reach,
//      step_reach.h), the QP values (ismpc_problem.h), the user hook, the
//      solve; if it fails with the reach, the solve again without it (the
//      paper's QP; the plant lands the footstep where the swing foot can be),
//   6. the command: the ZMP now and the first ZMP velocity ẋ_z^k (the plant
//      integrates the exact LIP with it); the adapted footsteps go into plan().
//
//   7. (every tick first) the frame: when the support foot changes (or moves:
//      OnFootstepLanded), the plans are expressed in the new one and the
//      warm start (the last solution, its duals, its ZMP velocities) is
//      re-expressed in it (ChangeSolutionFrame).
//
// Fallback when the solve fails (status logged, command.fallback = true):
// the previous successful solution's next velocity (shifted by the number of
// ticks since it), while it lasts; without one, the velocity that brings the
// ZMP to the centre of the next sample's support box in one tick. Never a
// silent zero input. Footsteps and timings keep their last values.
#ifndef STEPLAB_ISMPC_ISMPC_CONTROLLER_H_
#define STEPLAB_ISMPC_ISMPC_CONTROLLER_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ismpc/feasibility_region.h"
#include "ismpc/horizon.h"
#include "ismpc/ismpc_problem.h"
#include "ismpc/ismpc_settings.h"
#include "ismpc/stability_constraint.h"
#include "ismpc/step_reach.h"
#include "ismpc/step_timing_adaptation.h"
#include "ismpc/support_frame.h"
#include "model/solver.h"
#include "control/controller.h"
#include "walk/footstep_plan.h"
#include "walk/robot.h"
#include "walk/swing_reach.h"

namespace steplab::ismpc {

// The warm start across ticks (ShiftSolutionBySample, ChangeSolutionFrame,
// SampleShiftMaps) is the formulation's (ismpc_formulation.h; the free
// functions over an IsmpcProblem are in ismpc_problem.h).

class IsmpcController : public sim::Controller {
 public:
  // Called every tick after the IS-MPC values are written and before the
  // solve, to update terms a user added to qp().problem().
  using TickHook = std::function<void(const IsmpcController&, model::Problem&)>;

  // Throws scenario::InputError for bad settings and std::invalid_argument
  // for a null solver, a plan with fewer than 2 steps, or a solver that
  // cannot solve QPs.
  IsmpcController(const IsmpcSettings& settings, const walk::RobotParams& robot,
                  const walk::FootstepPlan& nominal, std::unique_ptr<model::Solver> solver);

  std::string name() const override { return "ismpc"; }
  std::vector<std::string> LogColumns() const override;
  void Step(const sim::PlantState& state, sim::ControlCommand* command,
            double* log_values) override;
  const walk::FootstepPlan& plan() const override { return plan_; }
  // The footstep landed where the plant put it: plan() has it there from now
  // on (the kinematic rows, the support boxes, the tails and the region use
  // it). Throws std::out_of_range for a step not in the plan.
  void OnFootstepLanded(int step, const Eigen::Vector2d& position) override;

  // ---- for users and tests ------------------------------------------------
  // plan(), nominal() and state() are in the world; the tick's objects below
  // (qp(), solution(), layout(), stability(), region(), reach()) are in the
  // tick's support frame frame(), as are local_plan() and local_state().
  const SupportFrame& frame() const { return frame_; }
  const walk::FootstepPlan& local_plan() const { return local_plan_; }
  const sim::PlantState& local_state() const { return local_state_; }
  IsmpcProblem& qp() { return qp_; }
  const IsmpcProblem& qp() const { return qp_; }
  void SetTickHook(TickHook hook) { hook_ = std::move(hook); }
  // A ZMP margin [m] on each side of the foot's ZMP box, along the foot's x
  // and y: the box the QP, the feasibility region and the step timing
  // adaptation use becomes d_z − 2·margin from the next tick on (also the
  // double-support boxes built from it); the plant's foot is unchanged. The
  // way to restrict the ZMP that the stability theory covers (docs/ismpc.md).
  // Between ticks, any time. Throws std::invalid_argument unless
  // 0 ≤ margin < d_z/2 per axis.
  void RestrictZmpRegion(double margin_x_m, double margin_y_m);
  // The margins given, and the resulting box [m] (d_zx, d_zy).
  Eigen::Vector2d zmp_margin() const { return zmp_margin_; }
  Eigen::Vector2d zmp_box() const { return {layout_.d_zx_m(), layout_.d_zy_m()}; }
  const StepTimingSettings& timing_settings() const { return timing_; }

  // Formulation-independent extension (ismpc_problem.h, user_constraint.h):
  // constraints over quantities and parameters, re-synced every tick
  // without a hook. Set-up only (they add structure).
  Parameter& AddParameter(const std::string& name, double value) {
    return qp_.AddParameter(name, value);
  }
  UserConstraint& AddLinearConstraint(const std::string& name, const std::vector<Row>& rows,
                                      Bound lower, Bound upper,
                                      const UserConstraintOptions& options = {}) {
    return qp_.AddLinearConstraint(name, rows, std::move(lower), std::move(upper), options);
  }
  // Called before each solve after the first with the shift maps; none by default.
  const IsmpcSettings& settings() const { return settings_; }
  const walk::FootstepPlan& nominal() const { return nominal_; }
  const HorizonLayout& layout() const { return layout_; }
  const StabilityConstraint& stability() const { return stability_; }
  // The region in the support frame's axes (the log has its world-axis
  // bounding box, the same for a support yaw of 0).
  const FeasibilityRegion& region() const { return region_; }
  // The reach box of the first adaptable footstep this tick (inactive with
  // swing_reach off). Also when the QP was solved again without it.
  const StepReach& reach() const { return reach_; }
  const model::Solution& solution() const { return solution_; }
  const sim::PlantState& state() const { return state_; }  // of the current tick, world
  model::Solver& solver() { return *solver_; }

  // Counters over the run.
  int num_solves() const { return num_solves_; }
  int num_failures() const { return num_failures_; }
  int num_fallbacks() const { return num_fallbacks_; }
  int num_timing_changes() const { return num_timing_changes_; }
  int num_region_exits() const { return num_region_exits_; }  // ticks with x_u outside
  // Ticks that postponed a touch-down the swing foot could no longer make.
  int num_reach_postponements() const { return num_reach_postponements_; }
  // Ticks whose QP with slot 0's reach failed and was solved again without it.
  int num_reach_releases() const { return num_reach_releases_; }

 private:
  // The tick's support frame; on a change, the plans and the warm start follow.
  void UpdateFrame(double t_s);
  void PrepareTick();
  void ApplyTiming(const TimingDecision& decision);  // to plan_ and local_plan_

  IsmpcSettings settings_;
  walk::RobotParams robot_;
  walk::FootstepPlan nominal_, plan_;
  // The support frame of the tick and the plans in it (same sizes as the
  // world ones: no allocation). local_plan_ follows plan_ (footsteps,
  // landings, timings) and is rewritten from it when the frame changes.
  SupportFrame frame_;
  bool have_frame_ = false;
  walk::FootstepPlan local_nominal_, local_plan_;
  sim::PlantState local_state_;
  std::unique_ptr<model::Solver> solver_;
  HorizonLayout layout_;
  StabilityConstraint stability_;
  IsmpcProblem qp_;
  StepTimingSettings timing_;
  walk::SwingLimits swing_limits_;
  TickHook hook_;
  Eigen::Vector2d zmp_margin_ = Eigen::Vector2d::Zero();  // RestrictZmpRegion [m]
  std::vector<int> shift_rows_, shift_columns_;
  // The structure version (never 0) and slot shift shift_rows_/shift_columns_ were made for.
  std::uint64_t shift_maps_version_ = 0;
  int shift_maps_slot_shift_ = 0;

  sim::PlantState state_;
  FeasibilityRegion region_;
  TailContext tail_context_;
  IsmpcTick tick_;
  StepReach reach_;  // this tick's, also when released (tick_.reach then inactive)
  model::Solution solution_;
  Eigen::VectorXd ux_, uy_;  // last successful solution, in frame_
  Eigen::VectorXd guess_x_, guess_y_;
  bool have_previous_ = false;
  // End of the last command's ZMP segment (IsmpcSettings::zmp_state) [m, world].
  Eigen::Vector2d commanded_zmp_end_ = Eigen::Vector2d::Zero();
  bool have_command_ = false;
  int previous_first_adaptable_ = -1;  // the layout's, at the last solve
  int previous_age_ = 0;               // ticks since the last successful solve

  int num_solves_ = 0, num_failures_ = 0, num_fallbacks_ = 0;
  int num_timing_changes_ = 0, num_region_exits_ = 0, num_reach_releases_ = 0;
  int num_reach_postponements_ = 0;
};

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_ISMPC_CONTROLLER_H_
