#include "dcm/dcm_controller.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>

#include "walk/support_polygon.h"

namespace steplab::dcm {
namespace {

// Log columns, in order (docs/dcm-controller.md describes them).
enum LogColumn {
  kDcmRefX,
  kDcmRefY,
  kVrpRefX,
  kVrpRefY,
  kDcmErrorM,
  kVrpOutsideM,
  kStance,
  kAdapterSolved,
  kAdapterStepX,
  kAdapterStepY,
  kAdapterDcmEosX,
  kAdapterDcmEosY,
  kAdaptedImpactT,
  kAdapterSigma,
  kReplanned,
  kNumLogColumns
};

const char* const kLogColumnNames[kNumLogColumns] = {
    "dcm_ref_x",     "dcm_ref_y", "vrp_ref_x",        "vrp_ref_y",      "dcm_error_m",
    "vrp_outside_m", "stance",    "adapter_solved",   "adapter_step_x", "adapter_step_y",
    "dcm_eos_x",     "dcm_eos_y", "adapted_impact_t", "adapter_sigma",  "replanned"};

// A touch-down this much earlier than the swing foot needs counts as one it
// cannot make [s].
constexpr double kReachTolerance_s = 1e-6;

bool Finite(const StepAdapterResult& r) {
  return r.next_step.allFinite() && r.dcm_eos.allFinite() && std::isfinite(r.next_impact_s) &&
         std::isfinite(r.sigma) && r.sigma > 0.0;
}

}  // namespace

double DcmControllerStats::rms_dcm_error_m() const {
  return ticks > 0 ? std::sqrt(sum_sq_dcm_error / ticks) : 0.0;
}

DcmController::DcmController(const walk::RobotParams& robot, const walk::FootstepPlan& nominal,
                             const DcmSettings& settings, std::unique_ptr<model::Solver> solver,
                             LaterStepsPlanner planner, double control_period_s)
    : robot_(robot),
      settings_(settings),
      omega_(robot.eta()),
      nominal_(nominal),
      plan_(nominal),
      reference_(robot.eta()),
      control_(robot.eta(), settings.gain, settings.feedforward, control_period_s),
      period_s_(control_period_s),
      planner_(std::move(planner)),
      monitor_(control_period_s) {
  if (nominal.size() < 3) {
    throw std::invalid_argument("DcmController: the plan needs at least 3 footsteps (one step)");
  }
  ValidateDcmSettings(settings, "DcmController");
  if (settings.adapt_steps) {
    adapter_ = std::make_unique<StepAdapter>(omega_, settings.adapter, std::move(solver));
    if (settings.later_steps == LaterSteps::kPlanner && !planner_) {
      throw std::invalid_argument("DcmController: later_steps = planner needs a LaterStepsPlanner");
    }
  }
  reference_.Generate(plan_);
  // Room for replanned plans up to twice as long, so Regenerate seldom grows.
  plan_.steps.reserve(2 * plan_.steps.size());
}

void DcmController::SetTickHook(TickHook hook) {
  if (!adapter_) {
    throw std::invalid_argument(
        "DcmController::SetTickHook: the step adapter is disabled (step_adapter.enabled: false)");
  }
  hook_ = std::move(hook);
}

std::vector<std::string> DcmController::LogColumns() const {
  return std::vector<std::string>(kLogColumnNames, kLogColumnNames + kNumLogColumns);
}

void DcmController::FollowLaterSteps(int last_kept, const Eigen::Vector2d& dp, double dt) {
  bool shift = settings_.later_steps == LaterSteps::kShift || !planner_;
  if (!shift) {
    try {
      walk::FootstepPlan replanned = planner_(plan_, last_kept);
      if (replanned.size() < last_kept + 1) throw std::runtime_error("replanned plan too short");
      plan_.steps.assign(replanned.steps.begin(), replanned.steps.end());
    } catch (const std::exception&) {
      ++stats_.planner_failures;
      shift = true;
    }
  }
  if (shift) {
    for (int j = last_kept + 1; j < plan_.size(); ++j) {
      plan_.steps[j].position += dp;
      plan_.steps[j].t_impact_s += dt;
    }
  }
}

void DcmController::ApplyAdaptation(int k, const StepAdapterResult& res) {
  walk::Footstep& next = plan_.steps[k + 1];
  const Eigen::Vector2d dp = res.next_step - next.position;
  const double dt = res.next_impact_s - next.t_impact_s;
  next.position = res.next_step;
  next.t_impact_s = res.next_impact_s;
  FollowLaterSteps(k + 1, dp, dt);
  reference_.Regenerate(plan_, k, res.dcm_eos);
  ++stats_.replans;
}

void DcmController::OnFootstepLanded(int step, const Eigen::Vector2d& position) {
  if (step < 0 || step >= plan_.size() || !position.allFinite()) {
    throw std::invalid_argument("DcmController::OnFootstepLanded: step " + std::to_string(step) +
                                " outside the plan or a non-finite position");
  }
  walk::Footstep& landed = plan_.steps[step];
  const Eigen::Vector2d dp = position - landed.position;
  if (dp.isZero(0.0)) return;
  landed.position = position;
  FollowLaterSteps(step, dp, 0.0);
  if (plan_.size() >= 3) {
    reference_.Regenerate(plan_, std::clamp(step, 1, plan_.size() - 2));
  }
  if (snapshot_.stance >= step) snapshot_.stance = -1;  // retake its nominal values
  ++stats_.footsteps_relocated;
}

void DcmController::Step(const sim::PlantState& state, sim::ControlCommand* command, double* log) {
  const double t = state.t_s;
  command->status = model::SolveStatus::kNotSolved;
  command->solver_status = "";
  command->solve_time_us = 0;
  command->fallback = false;
  bool solved = false, replanned = false;

  walk::SupportPhase phase = walk::PhaseAt(plan_, t);
  if (adapter_ && !phase.double_support) {
    const int k = phase.stance;
    if (snapshot_.stance != k) {
      snapshot_.stance = k;
      snapshot_.next_step = plan_.steps[k + 1].position;
      snapshot_.dcm_eos = reference_.xi_eos(k);
      snapshot_.next_impact_s = plan_.steps[k + 1].t_impact_s;
    }
    StepAdapterInput& in = adapter_input_;
    in.stance = plan_.steps[k];
    in.t_s = t;
    in.double_support_fraction = plan_.double_support_fraction;
    // r₁: the VRP the simplified model control commands now, on the
    // reference before this tick's adaptation.
    const DcmSample before = reference_.Evaluate(t);
    in.current_vrp =
        control_.Vrp(state.dcm, before.xi, before.xi_dot, reference_.Evaluate(t + period_s_).xi);
    in.end_of_ss_zmp = plan_.steps[k].position;
    in.dcm = state.dcm;
    in.next_step_nominal = snapshot_.next_step;
    in.dcm_eos_nominal = snapshot_.dcm_eos;
    in.next_impact_nominal_s = snapshot_.next_impact_s;
    const sim::SwingFootState& swing = state.swing;
    in.swing_measured = swing.active && swing.target_step == k + 1;
    in.swing_position = in.swing_measured ? swing.position : plan_.steps[k - 1].position;
    in.swing_velocity = in.swing_measured ? swing.velocity : Eigen::Vector2d::Zero();
    adapter_tick_.t_s = t;
    adapter_tick_.stance_step = k;
    adapter_tick_.landing_step = k + 1;
    adapter_tick_.stance = plan_.steps[k];
    adapter_tick_.landing_foot = plan_.steps[k + 1].foot;
    adapter_->Update(in);
    if (hook_) hook_(*this, adapter_->problem());
    const StepAdapterResult& res = adapter_->SolveUpdated();
    ++stats_.adapter_solves;
    if (res.window_empty) ++stats_.window_empty_ticks;
    if (res.reach_raised_timing) ++stats_.reach_raised_ticks;
    if (res.reach_overrides_kinematic) ++stats_.reach_override_ticks;
    if (res.reach_shortfall_s > kReachTolerance_s) ++stats_.reach_unresolved_ticks;
    stats_.max_reach_shortfall_s = std::max(stats_.max_reach_shortfall_s, res.reach_shortfall_s);
    if (res.solve_time_s > stats_.max_solve_time_s) stats_.max_solve_time_s = res.solve_time_s;
    command->status = res.status;
    command->solver_status = res.solver_status;
    command->solve_time_us = 1e6 * res.solve_time_s;
    if (model::IsSuccess(res.status) && Finite(res)) {
      solved = true;
      ReplanDecision d = DecideReplan(settings_.replan, plan_.steps[k + 1].position, res.next_step,
                                      reference_.xi_eos(k), res.dcm_eos,
                                      plan_.steps[k + 1].t_impact_s, res.next_impact_s);
      // The seed's rule knows no swing foot: a planned step the foot cannot
      // make by its touch-down is replaced, however small the change.
      if (!d.replan &&
          adapter_->ReachShortfall(plan_.steps[k + 1].position, plan_.steps[k + 1].t_impact_s) >
              kReachTolerance_s) {
        d.replan = true;
        ++stats_.reach_forced_replans;
      }
      if (d.replan) {
        ApplyAdaptation(k, res);
        replanned = true;
        phase = walk::PhaseAt(plan_, t);
      }
    } else {
      ++stats_.adapter_failures;
      command->fallback = true;  // keep the current plan and reference
    }
  }

  const DcmSample ref = reference_.Evaluate(t);
  const Eigen::Vector2d vrp =
      control_.Vrp(state.dcm, ref.xi, ref.xi_dot, reference_.Evaluate(t + period_s_).xi);
  command->zmp = vrp;
  command->zmp_velocity.setZero();

  const walk::ConvexPolygon support =
      walk::SupportPolygonOf(plan_, phase, robot_.d_zx_m, robot_.d_zy_m);
  const double outside = monitor_.Record(t, vrp, support);
  const double error = (state.dcm - ref.xi).norm();
  ++stats_.ticks;
  stats_.max_dcm_error_m = std::max(stats_.max_dcm_error_m, error);
  stats_.sum_sq_dcm_error += error * error;

  log[kDcmRefX] = ref.xi.x();
  log[kDcmRefY] = ref.xi.y();
  log[kVrpRefX] = ref.vrp.x();
  log[kVrpRefY] = ref.vrp.y();
  log[kDcmErrorM] = error;
  log[kVrpOutsideM] = outside;
  log[kStance] = phase.double_support ? -1.0 : phase.stance;
  log[kAdapterSolved] = solved ? 1.0 : 0.0;
  if (solved) {
    const StepAdapterResult& res = adapter_->result();
    log[kAdapterStepX] = res.next_step.x();
    log[kAdapterStepY] = res.next_step.y();
    log[kAdapterDcmEosX] = res.dcm_eos.x();
    log[kAdapterDcmEosY] = res.dcm_eos.y();
    log[kAdaptedImpactT] = res.next_impact_s;
    log[kAdapterSigma] = res.sigma;
  } else {
    // No solution this tick: the plan's next footstep (the next to land).
    const int next = std::min(walk::LastLandedStep(plan_, t) + 1, plan_.size() - 1);
    log[kAdapterStepX] = plan_.steps[next].position.x();
    log[kAdapterStepY] = plan_.steps[next].position.y();
    const Eigen::Vector2d& eos = reference_.xi_eos(std::max(next - 1, 1));
    log[kAdapterDcmEosX] = eos.x();
    log[kAdapterDcmEosY] = eos.y();
    log[kAdaptedImpactT] = plan_.steps[next].t_impact_s;
    log[kAdapterSigma] = 0.0;
  }
  log[kReplanned] = replanned ? 1.0 : 0.0;
}

}  // namespace steplab::dcm
