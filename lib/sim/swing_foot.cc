#include "sim/swing_foot.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace steplab::sim {
namespace {

// Closer than this to the target and slower than kSnapSpeed: at rest on it.
constexpr double kSnapDistance_m = 1e-12;
constexpr double kSnapSpeed_mps = 1e-12;

Eigen::Matrix2d Rotation(double yaw_rad) {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

}  // namespace

void TimeOptimalAxisStep(double target, double h, const walk::SwingLimits& limits, double* x,
                         double* v) {
  const double V = limits.max_speed_mps, A = limits.max_acceleration_mps2;
  const double v0 = std::clamp(*v, -V, V);
  const double e = target - *x;
  if (std::abs(e) <= kSnapDistance_m && std::abs(v0) <= kSnapSpeed_mps) {
    *x = target;
    *v = 0.0;
    return;
  }
  // Which way to accelerate first: towards the target from where braking
  // now would stop the foot (on that switching curve: keep going, brake).
  const double overshoot = e - v0 * std::abs(v0) / (2.0 * A);
  const double sigma = overshoot > 0 ? 1.0 : overshoot < 0 ? -1.0 : (v0 >= 0 ? 1.0 : -1.0);
  // Mirrored so that the first phase accelerates at +A: from vm to the peak
  // vp, coast at vp (when vp = V), brake at −A to rest after em.
  const double em = sigma * e, vm = sigma * v0;
  double vp = std::sqrt(std::max(0.0, A * em + 0.5 * vm * vm));
  double t_coast = 0.0;
  if (vp > V) {
    vp = V;
    t_coast = std::max(0.0, (em - (2.0 * V * V - vm * vm) / (2.0 * A)) / V);
  }
  const double t_accel = std::max(0.0, (vp - vm) / A);
  const double t_brake = vp / A;
  if (t_accel + t_coast + t_brake <= h) {  // arrives within the step: at rest on it
    *x = target;
    *v = 0.0;
    return;
  }
  double p, w;  // mirrored displacement and velocity after h
  double tau = h;
  if (tau <= t_accel) {
    p = vm * tau + 0.5 * A * tau * tau;
    w = vm + A * tau;
  } else {
    const double p_accel = vm * t_accel + 0.5 * A * t_accel * t_accel;
    tau -= t_accel;
    if (tau <= t_coast) {
      p = p_accel + vp * tau;
      w = vp;
    } else {
      tau -= t_coast;
      p = p_accel + vp * t_coast + vp * tau - 0.5 * A * tau * tau;
      w = vp - A * tau;
    }
  }
  *x += sigma * p;
  *v = sigma * w;
}

SwingFootModel::SwingFootModel(const walk::SwingLimits& limits, int max_footsteps)
    : limits_(limits) {
  const auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  if (!positive(limits.max_speed_mps) || !positive(limits.max_acceleration_mps2)) {
    throw std::invalid_argument("SwingFootModel: the swing limits must be positive and finite (" +
                                std::to_string(limits.max_speed_mps) + " m/s, " +
                                std::to_string(limits.max_acceleration_mps2) + " m/s²)");
  }
  landed_.assign(std::max(2, max_footsteps), Eigen::Vector2d::Zero());
  has_landed_.assign(landed_.size(), 0);
}

void SwingFootModel::Reset(const walk::FootstepPlan& plan) {
  if (plan.size() < 2) throw std::invalid_argument("SwingFootModel: the plan needs 2 footsteps");
  if (plan.size() > static_cast<int>(landed_.size())) {
    landed_.resize(plan.size());
    has_landed_.resize(plan.size());
  }
  std::fill(has_landed_.begin(), has_landed_.end(), 0);
  for (int i = 0; i < 2; ++i) {
    landed_[i] = plan.steps[i].position;
    has_landed_[i] = 1;
  }
  state_ = SwingFootState();
  stance_ = -1;
  last_swung_stance_ = 0;
}

bool SwingFootModel::HasLanded(int index) const {
  return index >= 0 && index < static_cast<int>(has_landed_.size()) && has_landed_[index];
}

walk::Footstep SwingFootModel::Effective(const walk::FootstepPlan& plan, int index) const {
  walk::Footstep s = plan.steps[index];
  if (HasLanded(index)) s.position = landed_[index];
  return s;
}

Eigen::Matrix2d SwingFootModel::StanceRotation(const walk::FootstepPlan& plan) const {
  return Rotation(plan.steps[stance_].yaw_rad);
}

bool SwingFootModel::Update(const walk::FootstepPlan& plan, double t_s, bool teleport,
                            LandedFootstep* landing) {
  if (plan.size() > static_cast<int>(landed_.size())) {  // a plan that grew: rare
    landed_.resize(plan.size(), Eigen::Vector2d::Zero());
    has_landed_.resize(plan.size(), 0);
  }
  const walk::SupportPhase phase = walk::PhaseAt(plan, t_s);
  bool touched_down = false;
  if (state_.active && (phase.double_support || phase.stance != stance_) &&
      t_s <= t_lift_off_s_) {
    // The single support ended on the tick it began (a controller moved its
    // times within the tick): the foot never left the ground. No landing;
    // it lifts off when that single support begins again.
    state_ = SwingFootState();
    last_swung_stance_ = stance_ - 1;
    stance_ = -1;
  }
  if (state_.active && (phase.double_support || phase.stance != stance_)) {
    const int k = state_.target_step;
    if (k < plan.size()) {
      LandedFootstep& l = *landing;
      l = LandedFootstep();
      l.index = k;
      l.commanded = plan.steps[k].position;
      l.foot = state_.position;
      l.reached = (l.foot - l.commanded).norm() <= kReachedTolerance_m;
      l.landed = (teleport || l.reached) ? l.commanded : l.foot;
      l.t_lift_off_s = t_lift_off_s_;
      l.t_touch_down_s = t_s;
      l.swing_duration_s = t_s - t_lift_off_s_;
      // The landing tolerance that counts a target as reached also applies
      // here (per axis), so that a target reached within it never reads as
      // needing an infinite speed: controllers put the target on the reach
      // boundary, and the tick-quantised lift-off leaves the foot a little
      // less time than their continuous-time reach assumed.
      const Eigen::Vector2d d = StanceRotation(plan).transpose() * (l.commanded - lift_off_);
      const double a = limits_.max_acceleration_mps2;
      auto needed = [&](double di) {
        return walk::RestToRestPeakSpeed(std::max(0.0, std::abs(di) - kReachedTolerance_m),
                                         l.swing_duration_s, a);
      };
      l.needed_speed_mps = std::max(needed(d.x()), needed(d.y()));
      landed_[k] = l.landed;
      has_landed_[k] = 1;
      touched_down = true;
    }
    state_ = SwingFootState();
    stance_ = -1;
  }
  if (!state_.active && !phase.double_support && phase.stance > last_swung_stance_ &&
      phase.stance + 1 < plan.size()) {
    stance_ = last_swung_stance_ = phase.stance;
    lift_off_ = Effective(plan, stance_ - 1).position;
    t_lift_off_s_ = t_s;
    state_.active = true;
    state_.target_step = stance_ + 1;
    state_.position = lift_off_;
    state_.velocity.setZero();
  }
  return touched_down;
}

void SwingFootModel::Advance(const walk::FootstepPlan& plan, double dt_s) {
  if (!state_.active || !(dt_s > 0.0) || state_.target_step >= plan.size()) return;
  const Eigen::Matrix2d r = StanceRotation(plan);
  // In the stance frame, relative to the target (exactly on it once there).
  const Eigen::Vector2d& target = plan.steps[state_.target_step].position;
  Eigen::Vector2d q = r.transpose() * (state_.position - target);
  Eigen::Vector2d w = r.transpose() * state_.velocity;
  const int n = std::max(1, static_cast<int>(std::ceil(dt_s / kSwingSubStep_s - 1e-9)));
  const double h = dt_s / n;
  for (int i = 0; i < n; ++i) {
    for (int axis = 0; axis < 2; ++axis) {
      TimeOptimalAxisStep(0.0, h, limits_, &q[axis], &w[axis]);
    }
  }
  state_.position = target + r * q;
  state_.velocity = r * w;
}

walk::ConvexPolygon LandedSupportPolygon(const walk::FootstepPlan& plan,
                                         const walk::SupportPhase& phase,
                                         const SwingFootModel& swing, double d_x_m, double d_y_m) {
  if (phase.double_support) {
    return walk::HullOfFeet(swing.Effective(plan, phase.from), swing.Effective(plan, phase.to),
                            d_x_m, d_y_m);
  }
  return walk::FootRectangle(swing.Effective(plan, phase.stance), d_x_m, d_y_m);
}

}  // namespace steplab::sim
