#include "ismpc/ismpc_controller.h"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace steplab::ismpc {
namespace {

const walk::FootstepPlan& CheckedPlan(const walk::FootstepPlan& plan) {
  if (plan.size() < 2) throw std::invalid_argument("IsmpcController: the plan needs >= 2 steps");
  return plan;
}

const IsmpcSettings& Checked(const IsmpcSettings& s) {
  ValidateIsmpcSettings(s, "controller.ismpc");
  return s;
}

IsmpcProblemConfig ProblemConfig(const IsmpcSettings& s, const walk::RobotParams& robot,
                                 const walk::FootstepPlan& plan) {
  IsmpcProblemConfig c;
  c.control_samples = s.control_samples();
  c.max_footsteps = MaxAdaptableFootsteps(s.horizon_s, robot.t_min_s, plan);
  c.delta_s = s.sampling_s;
  c.beta = s.beta;
  c.formulation = s.formulation;
  c.robot = robot;
  return c;
}

enum Column {
  kXuX, kXuY, kXuMinX, kXuMaxX, kXuMinY, kXuMaxY, kRegionInside, kTimingShift, kTimingStep,
  kNextImpact, kNextFootX, kNextFootY, kAdaptable, kIterations, kReachTau, kNumColumns
};

// The world-axis bounding box of a region given in a frame's axes.
FeasibilityRegion RegionInWorld(const FeasibilityRegion& local, const SupportFrame& frame) {
  const Eigen::Vector2d centre = frame.PointToWorld(0.5 * (local.min + local.max));
  const Eigen::Vector2d h = 0.5 * (local.max - local.min);
  const double c = std::abs(frame.cos), s = std::abs(frame.sin);
  const Eigen::Vector2d half(c * h.x() + s * h.y(), s * h.x() + c * h.y());
  FeasibilityRegion world;
  world.min = centre - half;
  world.max = centre + half;
  return world;
}

}  // namespace

IsmpcController::IsmpcController(const IsmpcSettings& settings, const walk::RobotParams& robot,
                                 const walk::FootstepPlan& nominal,
                                 std::unique_ptr<model::Solver> solver)
    : settings_(Checked(settings)),
      robot_(robot),
      nominal_(CheckedPlan(nominal)),
      plan_(nominal),
      local_nominal_(nominal_),
      local_plan_(nominal_),
      solver_(std::move(solver)),
      layout_(settings_.control_samples(), settings_.preview_samples(),
              MaxAdaptableFootsteps(settings_.horizon_s, robot.t_min_s, nominal),
              settings_.sampling_s, robot.d_zx_m, robot.d_zy_m),
      stability_(MakeTail(settings_.tail, settings_.residual), settings_.control_samples(),
                 robot.eta(), settings_.sampling_s),
      qp_(ProblemConfig(settings_, robot, nominal)) {
  if (!solver_) throw std::invalid_argument("IsmpcController: null solver");
  if (!solver_->Supports(model::ProblemType::kQP)) {
    throw std::invalid_argument(std::string("IsmpcController: solver '") + solver_->name() +
                                "' does not solve QPs");
  }
  timing_.t_min_s = robot.t_min_s;
  timing_.t_max_s = robot.t_max_s;
  timing_.margin_m = settings_.timing_margin_m;
  timing_.eta = robot.eta();
  timing_.delta_s = settings_.sampling_s;
  timing_.d_zx_m = robot.d_zx_m;
  timing_.d_zy_m = robot.d_zy_m;
  swing_limits_ = walk::SwingLimitsOf(robot);
  const int C = settings_.control_samples();
  ux_ = Eigen::VectorXd::Zero(C);
  uy_ = Eigen::VectorXd::Zero(C);
  guess_x_ = Eigen::VectorXd::Zero(C);
  guess_y_ = Eigen::VectorXd::Zero(C);
  tail_context_.layout = &layout_;
  tail_context_.plan = &local_plan_;
  tail_context_.eta = robot.eta();
  tick_.layout = &layout_;
  tick_.plan = &local_plan_;
  tick_.nominal = &local_nominal_;
  tick_.stability = &stability_;
}

void IsmpcController::RestrictZmpRegion(double margin_x_m, double margin_y_m) {
  const double mx = margin_x_m, my = margin_y_m;
  if (!(std::isfinite(mx) && mx >= 0 && 2 * mx < robot_.d_zx_m && std::isfinite(my) && my >= 0 &&
        2 * my < robot_.d_zy_m)) {
    throw std::invalid_argument(
        "IsmpcController::RestrictZmpRegion: margins (" + std::to_string(mx) + ", " +
        std::to_string(my) + ") m, expected 0 <= margin < d_z/2 = (" +
        std::to_string(0.5 * robot_.d_zx_m) + ", " + std::to_string(0.5 * robot_.d_zy_m) + ") m");
  }
  zmp_margin_ = {mx, my};
  layout_.SetZmpBox(robot_.d_zx_m - 2 * mx, robot_.d_zy_m - 2 * my);
  timing_.d_zx_m = layout_.d_zx_m();
  timing_.d_zy_m = layout_.d_zy_m();
}

void IsmpcController::OnFootstepLanded(int step, const Eigen::Vector2d& position) {
  if (step < 0 || step >= plan_.size()) {
    throw std::out_of_range("IsmpcController::OnFootstepLanded: step " + std::to_string(step) +
                            " is not in the plan (" + std::to_string(plan_.size()) + " steps)");
  }
  plan_.steps[step].position = position;
  // In the tick's frame; if the support foot moved, the next tick's frame moves with it.
  local_plan_.steps[step].position = frame_.PointToLocal(position);
}

std::vector<std::string> IsmpcController::LogColumns() const {
  return {"xu_x",        "xu_y",          "xu_min_x",        "xu_max_x",
          "xu_min_y",    "xu_max_y",      "xu_inside",       "timing_shift_s",
          "timing_step", "next_impact_s", "next_footstep_x", "next_footstep_y",
          "adaptable_footsteps", "qp_iterations", "reach_tau_s"};
}

void IsmpcController::UpdateFrame(double t_s) {
  const SupportFrame frame = SupportFrame::Of(plan_.steps[SupportFrame::SupportFoot(plan_, t_s)]);
  if (have_frame_ && frame == frame_) return;
  if (have_frame_) {  // the warm start follows: the last solution and its ZMP velocities
    const FrameChange change = FrameChange::Between(frame_, frame);
    ChangeSolutionFrame(qp_, change, &solution_);
    if (change.rotates()) {
      for (int i = 0; i < ux_.size(); ++i) {
        const Eigen::Vector2d u = change.Vector({ux_[i], uy_[i]});
        ux_[i] = u.x();
        uy_[i] = u.y();
      }
    }
  }
  frame_ = frame;
  have_frame_ = true;
  PlanToLocal(frame_, plan_, &local_plan_);
  PlanToLocal(frame_, nominal_, &local_nominal_);
}

void IsmpcController::PrepareTick() {
  layout_.Update(local_plan_, local_state_.t_s);
  tail_context_.zmp = local_state_.zmp;
  stability_.Update(tail_context_, local_state_.dcm);
  region_ = ComputeFeasibilityRegion(layout_, local_plan_, stability_, local_state_.zmp);
}

void IsmpcController::ApplyTiming(const TimingDecision& decision) {
  ApplyStepTiming(decision, &plan_);
  ApplyStepTiming(decision, &local_plan_);
}

void IsmpcController::Step(const sim::PlantState& state, sim::ControlCommand* command,
                           double* log_values) {
  state_ = state;
  // The QP's initial ZMP (IsmpcSettings::zmp_state; kAuto is kMeasured here).
  if (settings_.zmp_state == ZmpState::kCommanded && have_command_) state_.zmp = commanded_zmp_end_;
  UpdateFrame(state.t_s);
  local_state_ = StateToLocal(frame_, state_);
  const sim::PlantState& local = local_state_;
  const Eigen::Vector2d x_u = local.dcm;
  PrepareTick();
  const bool inside = region_.Contains(x_u);
  if (!inside) ++num_region_exits_;

  // [TIMING]: shorten the current step if x_u left (or nears) the region.
  TimingDecision timing;
  if (settings_.timing_adaptation) {
    const int next = walk::PhaseAt(local_plan_, state.t_s).stance + 1;  // single support only
    const double earliest =
        settings_.swing_reach
            ? EarliestReachableImpact(local_plan_, next, local.swing, state.t_s, swing_limits_)
            : -std::numeric_limits<double>::infinity();
    timing = DecideStepTiming(timing_, local_plan_, state.t_s, x_u, region_, earliest);
    if (timing.change) {
      ApplyTiming(timing);
      ++num_timing_changes_;
      PrepareTick();
    }
  }
  // A touch-down the swing foot can no longer make (it cannot be at rest on
  // the target by then, e.g. because the target moved on after an earlier
  // timing change) is postponed to the earliest one it can make: the later
  // impacts shift with it. [TIMING] only shortens steps; this only lengthens
  // them, and only as far as the swing foot needs (docs/ismpc.md).
  double postponed_s = 0.0;
  if (settings_.swing_reach) {
    const walk::SupportPhase phase = walk::PhaseAt(local_plan_, state.t_s);
    const int next = phase.stance + 1;
    if (!phase.double_support && next < local_plan_.size()) {
      const double earliest =
          EarliestReachableImpact(local_plan_, next, local.swing, state.t_s, swing_limits_);
      const double current = local_plan_.steps[next].t_impact_s;
      if (std::isfinite(earliest) && earliest > current + timing_.min_change_s) {
        TimingDecision later;
        later.change = true;
        later.step = next;
        later.new_impact_s = earliest;
        later.shift_s = earliest - current;
        later.reach_limited = true;
        ApplyTiming(later);
        postponed_s = later.shift_s;
        ++num_reach_postponements_;
        PrepareTick();
      }
    }
  }

  // The QP.
  tick_.zmp = local.zmp;
  tick_.com = local.com;
  tick_.com_velocity = local.com_velocity;
  reach_ = settings_.swing_reach
               ? FirstStepReach(layout_, local_plan_, local.swing, state.t_s, swing_limits_)
               : StepReach();
  tick_.reach = reach_;
  qp_.Update(tick_);
  const int C = settings_.control_samples();
  if (have_previous_) {  // warm start: the previous solution shifted by one sample
    for (int i = 0; i < C; ++i) {
      const int src = std::min(i + 1, C - 1);
      guess_x_[i] = ux_[src];
      guess_y_[i] = uy_[src];
    }
  }
  qp_.SetInitialGuess(tick_, guess_x_, guess_y_);
  if (previous_first_adaptable_ >= 0 && solution_.status != model::SolveStatus::kNotSolved) {
    const int slot_shift = layout_.first_adaptable() - previous_first_adaptable_;
    ShiftSolutionBySample(qp_, slot_shift, &solution_);
    // The maps depend only on the structure and the slot shift (0 on most ticks).
    const std::uint64_t version = qp_.problem().structure_version();
    if (slot_shift != shift_maps_slot_shift_ || version != shift_maps_version_) {
      SampleShiftMaps(qp_, slot_shift, &shift_rows_, &shift_columns_);
      shift_maps_slot_shift_ = slot_shift;
      shift_maps_version_ = version;
    }
    solver_->SetWarmStartShift(shift_rows_, shift_columns_);  // a hint; used by the dense solver
  }
  previous_first_adaptable_ = layout_.first_adaptable();
  if (hook_) {
    hook_(*this, qp_.problem());
    qp_.SyncUserTerms();  // the hook may have set parameters
  }
  const auto t0 = std::chrono::steady_clock::now();
  model::SolveStatus status = solver_->Solve(qp_.problem(), &solution_);
  if (!model::IsSuccess(status) && tick_.reach.active) {
    // No reachable footstep satisfies the constraints: the paper's QP
    // instead (the plant lands the footstep where the swing foot can be).
    tick_.reach = StepReach();
    qp_.Update(tick_);
    status = solver_->Solve(qp_.problem(), &solution_);
    ++num_reach_releases_;
  }
  const double solve_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  ++num_solves_;

  command->zmp = state_.zmp;
  command->status = status;
  command->solver_status = solution_.solver_status;
  command->solve_time_us = solve_us;
  command->fallback = false;
  const IsmpcBlocks& b = qp_.blocks();
  if (model::IsSuccess(status)) {
    const model::Problem& p = qp_.problem();
    qp_.ZmpVelocities(solution_, tick_, &ux_, &uy_);
    const int fx = p.block(b.footstep_x).offset, fy = p.block(b.footstep_y).offset;
    for (int s = 0; s < layout_.num_adaptable(); ++s) {
      const int j = layout_.first_adaptable() + s;
      local_plan_.steps[j].position = {solution_.x[fx + s], solution_.x[fy + s]};
      plan_.steps[j].position = frame_.PointToWorld(local_plan_.steps[j].position);
    }
    have_previous_ = true;
    previous_age_ = 0;
    command->zmp_velocity = frame_.VectorToWorld({ux_[0], uy_[0]});
  } else {
    ++num_failures_;
    ++num_fallbacks_;
    command->fallback = true;
    if (have_previous_ && previous_age_ + 1 < C) {
      ++previous_age_;
      command->zmp_velocity = frame_.VectorToWorld({ux_[previous_age_], uy_[previous_age_]});
    } else {
      const Eigen::Vector2d target = SupportCentre(local_plan_, layout_.sample(1));
      command->zmp_velocity =
          frame_.VectorToWorld((target - local.zmp) / settings_.sampling_s);
    }
  }

  commanded_zmp_end_ = command->zmp + settings_.sampling_s * command->zmp_velocity;
  have_command_ = true;

  if (log_values) {
    double* v = log_values;
    const FeasibilityRegion world = RegionInWorld(region_, frame_);
    v[kXuX] = state.dcm.x();
    v[kXuY] = state.dcm.y();
    v[kXuMinX] = world.min.x();
    v[kXuMaxX] = world.max.x();
    v[kXuMinY] = world.min.y();
    v[kXuMaxY] = world.max.y();
    v[kRegionInside] = inside ? 1.0 : 0.0;
    v[kTimingShift] = (timing.change ? timing.shift_s : 0.0) + postponed_s;
    v[kTimingStep] = timing.change ? timing.step : -1;
    const int next = layout_.first_adaptable();
    const bool has_next = next < plan_.size();
    v[kNextImpact] = has_next ? plan_.steps[next].t_impact_s : std::nan("");
    v[kNextFootX] = has_next ? plan_.steps[next].position.x() : std::nan("");
    v[kNextFootY] = has_next ? plan_.steps[next].position.y() : std::nan("");
    v[kAdaptable] = layout_.num_adaptable();
    v[kIterations] = solution_.iterations;
    v[kReachTau] = reach_.active ? reach_.tau_s : std::nan("");
  }
}

}  // namespace steplab::ismpc
