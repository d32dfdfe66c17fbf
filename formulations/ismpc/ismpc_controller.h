// The IS-MPC gait generator as a closed-loop controller (sim/controller.h):
// every control tick, from the measured CoM, CoM velocity and ZMP,
//   1. the horizon layout at t_k from the current plan (horizon.h),
//   2. the tail and the stability constraint (stability_constraint.h),
//   3. the feasibility region x_u^m, x_u^M (feasibility_region.h, logged),
//   4. step timing adaptation [TIMING] if x_u is outside it or within the
//      margin (step_timing_adaptation.h; then 1–3 again),
//   5. the QP values (ismpc_problem.h), the user hook, the solve,
//   6. the command: the ZMP now and the first ZMP velocity ẋ_z^k (the plant
//      integrates the exact LIP with it); the adapted footsteps go into plan().
//
// Fallback when the solve fails (status logged, command.fallback = true):
// the previous successful solution's next velocity (shifted by the number of
// ticks since it), while it lasts; without one, the velocity that brings the
// ZMP to the centre of the next sample's support box in one tick. Never a
// silent zero input. Footsteps and timings keep their last values.
#ifndef STEPLAB_ISMPC_ISMPC_CONTROLLER_H_
#define STEPLAB_ISMPC_ISMPC_CONTROLLER_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ismpc/feasibility_region.h"
#include "ismpc/horizon.h"
#include "ismpc/ismpc_problem.h"
#include "ismpc/ismpc_settings.h"
#include "ismpc/stability_constraint.h"
#include "ismpc/step_timing_adaptation.h"
#include "model/solver.h"
#include "sim/controller.h"
#include "walk/footstep_plan.h"
#include "walk/robot.h"

namespace steplab::ismpc {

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

  // ---- for users and tests ------------------------------------------------
  IsmpcProblem& qp() { return qp_; }
  const IsmpcProblem& qp() const { return qp_; }
  void SetTickHook(TickHook hook) { hook_ = std::move(hook); }
  const IsmpcSettings& settings() const { return settings_; }
  const walk::FootstepPlan& nominal() const { return nominal_; }
  const HorizonLayout& layout() const { return layout_; }
  const StabilityConstraint& stability() const { return stability_; }
  const FeasibilityRegion& region() const { return region_; }
  const model::Solution& solution() const { return solution_; }
  const sim::PlantState& state() const { return state_; }  // of the current tick
  model::Solver& solver() { return *solver_; }

  // Counters over the run.
  int num_solves() const { return num_solves_; }
  int num_failures() const { return num_failures_; }
  int num_fallbacks() const { return num_fallbacks_; }
  int num_timing_changes() const { return num_timing_changes_; }
  int num_region_exits() const { return num_region_exits_; }  // ticks with x_u outside

 private:
  void PrepareTick(const sim::PlantState& state);

  IsmpcSettings settings_;
  walk::RobotParams robot_;
  walk::FootstepPlan nominal_, plan_;
  std::unique_ptr<model::Solver> solver_;
  HorizonLayout layout_;
  StabilityConstraint stability_;
  IsmpcProblem qp_;
  StepTimingSettings timing_;
  TickHook hook_;

  sim::PlantState state_;
  FeasibilityRegion region_;
  TailContext tail_context_;
  IsmpcTick tick_;
  model::Solution solution_;
  Eigen::VectorXd ux_, uy_;          // last successful solution
  Eigen::VectorXd guess_x_, guess_y_;
  bool have_previous_ = false;
  int previous_age_ = 0;             // ticks since the last successful solve

  int num_solves_ = 0, num_failures_ = 0, num_fallbacks_ = 0;
  int num_timing_changes_ = 0, num_region_exits_ = 0;
};

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_ISMPC_CONTROLLER_H_
