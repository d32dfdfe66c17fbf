#include "ismpc/horizon.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace steplab::ismpc {
namespace {

// Grid points of step d at or after / at or before t (tolerant to rounding).
double GridCeil(double t, double d) { return d * std::ceil(t / d - 1e-6); }
double GridFloor(double t, double d) { return d * std::floor(t / d + 1e-6); }

double WrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// The grid points of a double support that its samples' λ and interior
// test use, computed once per phase: the first at or after its start, the
// last at or before its end (the final double support: the end of its ramp
// over one ordinary double support) and the end of the interior.
struct PhaseGrid {
  double first = 0, last = 0, interior_end = 0;
};

PhaseGrid GridOf(const walk::FootstepPlan& plan, const walk::SupportPhase& phase, double d) {
  PhaseGrid g;
  if (!phase.double_support) return g;
  g.first = GridCeil(phase.t_begin_s, d);
  if (std::isinf(phase.t_end_s)) {
    const int n = plan.size();
    const double f = plan.double_support_fraction;
    const double dur =
        n == 2 ? 0.0 : 2.0 * f * (plan.steps[n - 1].t_impact_s - plan.steps[n - 2].t_impact_s);
    g.last = GridFloor(phase.t_begin_s + dur, d);
    g.interior_end = phase.t_end_s;
  } else {
    g.last = GridFloor(phase.t_end_s, d);
    g.interior_end = g.last - 1e-9;
  }
  return g;
}

// λ ∈ [0, 1] from the first grid point of the phase to the last one.
double GridLambda(double t, const PhaseGrid& g) {
  if (g.last <= g.first) return t >= g.first - 1e-9 ? 1.0 : 0.0;
  return std::clamp((t - g.first) / (g.last - g.first), 0.0, 1.0);
}

// WrapAngle(yaw_b − yaw_a) of the last pair asked for: the samples of one
// double support share their feet, and the trigonometry is most of a sample's cost.
class YawDifference {
 public:
  double operator()(double yaw_a, double yaw_b) {
    if (!(yaw_a == yaw_a_ && yaw_b == yaw_b_)) {
      yaw_a_ = yaw_a;
      yaw_b_ = yaw_b;
      wrapped_ = WrapAngle(yaw_b - yaw_a);
    }
    return wrapped_;
  }

 private:
  double yaw_a_ = std::nan(""), yaw_b_ = std::nan(""), wrapped_ = 0.0;
};

// SupportAt for t_s in `phase` (walk::PhaseAt at t_s; its lambda is not
// used), with the phase's grid points.
SampleSupport SupportInPhase(const walk::FootstepPlan& plan, const walk::SupportPhase& phase,
                             const PhaseGrid& grid, double t_s, double d_x_m, double d_y_m,
                             YawDifference* yaw_difference) {
  SampleSupport s;
  s.half_extent = {0.5 * d_x_m, 0.5 * d_y_m};
  if (!phase.double_support) {
    s.foot_a = s.foot_b = phase.stance;
    s.weight_a = 1.0;
    s.weight_b = 0.0;
    s.yaw_rad = plan.steps[phase.stance].yaw_rad;
    return s;
  }
  s.double_support = true;
  s.foot_a = phase.from;
  s.foot_b = phase.to;
  // Strictly between the first and the last grid point (final: after the first).
  s.interior = t_s > grid.first + 1e-9 && t_s < grid.interior_end;
  const bool final_ds = std::isinf(phase.t_end_s);
  if (final_ds && plan.size() == 2) {  // standing on the two initial feet for ever
    s.weight_a = s.weight_b = 0.5;
  } else if (final_ds) {
    s.weight_b = 0.5 * GridLambda(t_s, grid);
    s.weight_a = 1.0 - s.weight_b;
  } else if (phase.from == 0) {  // initial double support: midpoint → foot 1
    const double lambda = GridLambda(t_s, grid);
    s.weight_a = 0.5 * (1.0 - lambda);
    s.weight_b = 0.5 * (1.0 + lambda);
  } else {
    const double lambda = GridLambda(t_s, grid);
    s.weight_a = 1.0 - lambda;
    s.weight_b = lambda;
  }
  const double yaw_a = plan.steps[s.foot_a].yaw_rad, yaw_b = plan.steps[s.foot_b].yaw_rad;
  s.yaw_rad = yaw_a + s.weight_b * (*yaw_difference)(yaw_a, yaw_b);
  return s;
}

}  // namespace

SampleSupport SupportAt(const walk::FootstepPlan& plan, double t_s, double delta_s,
                        double d_x_m, double d_y_m) {
  YawDifference yaw_difference;
  const walk::SupportPhase phase = walk::PhaseAt(plan, t_s);
  return SupportInPhase(plan, phase, GridOf(plan, phase, delta_s), t_s, d_x_m, d_y_m,
                        &yaw_difference);
}

Eigen::Vector2d SupportCentre(const walk::FootstepPlan& plan, const SampleSupport& s) {
  return s.weight_a * plan.steps[s.foot_a].position + s.weight_b * plan.steps[s.foot_b].position;
}

void HorizonLayout::SetZmpBox(double d_zx_m, double d_zy_m) {
  if (!(std::isfinite(d_zx_m) && d_zx_m > 0 && std::isfinite(d_zy_m) && d_zy_m > 0)) {
    throw std::invalid_argument("HorizonLayout::SetZmpBox: need finite d_zx, d_zy > 0, got " +
                                std::to_string(d_zx_m) + ", " + std::to_string(d_zy_m));
  }
  d_zx_ = d_zx_m;
  d_zy_ = d_zy_m;
}

HorizonLayout::HorizonLayout(int control_samples, int preview_samples, int max_adaptable,
                             double delta_s, double d_zx_m, double d_zy_m)
    : C_(control_samples),
      P_(preview_samples),
      max_adaptable_(max_adaptable),
      delta_(delta_s),
      d_zx_(d_zx_m),
      d_zy_(d_zy_m) {
  if (C_ < 1 || P_ < C_ || max_adaptable_ < 1 || !(delta_s > 0)) {
    throw std::invalid_argument(
        "HorizonLayout: need C >= 1, P >= C, max_adaptable >= 1 and delta > 0");
  }
  samples_.resize(P_ + 1);
}

// The samples' times increase, so the phase of sample i is still the one of
// an earlier sample while t < its end (PhaseAt returns the first phase in
// plan order whose end exceeds t): PhaseAt runs once per phase, not per sample.
void HorizonLayout::Update(const walk::FootstepPlan& plan, double t_k_s) {
  t_k_ = t_k_s;
  walk::SupportPhase phase;
  PhaseGrid grid;
  YawDifference yaw_difference;
  for (int i = 0; i <= P_; ++i) {
    const double t = t_k_s + i * delta_;
    if (i == 0 || !(t < phase.t_end_s)) {
      phase = walk::PhaseAt(plan, t);
      grid = GridOf(plan, phase, delta_);
    }
    samples_[i] = SupportInPhase(plan, phase, grid, t, d_zx_, d_zy_, &yaw_difference);
  }
  last_fixed_ = std::max(samples_[0].foot_a, samples_[0].foot_b);
  // Double supports on two data feet: the largest centred box in their hull
  // (the same for every sample of the pair: computed once per pair).
  int pair_a = -1, pair_b = -1;
  bool widen = false;
  double pair_yaw = 0;
  Eigen::Vector2d half_extent = Eigen::Vector2d::Zero();
  for (int i = 1; i <= P_; ++i) {
    SampleSupport& s = samples_[i];
    if (!s.double_support || !s.interior || s.foot_b > last_fixed_) continue;
    if (s.foot_a != pair_a || s.foot_b != pair_b) {
      pair_a = s.foot_a;
      pair_b = s.foot_b;
      widen = WidenedBox(plan.steps[s.foot_a], plan.steps[s.foot_b], &half_extent);
      pair_yaw = plan.steps[s.foot_a].yaw_rad;
    }
    if (!widen) continue;
    s.weight_a = s.weight_b = 0.5;
    s.yaw_rad = pair_yaw;
    s.half_extent = half_extent;
  }
  int last_in_horizon = last_fixed_;
  for (int i = 1; i <= C_; ++i) last_in_horizon = std::max(last_in_horizon, samples_[i].foot_b);
  num_adaptable_ = std::clamp(last_in_horizon - last_fixed_, 0, max_adaptable_);
}

bool HorizonLayout::WidenedBox(const walk::Footstep& a, const walk::Footstep& b,
                               Eigen::Vector2d* half_extent) const {
  if (std::abs(WrapAngle(b.yaw_rad - a.yaw_rad)) > 1e-9) return false;
  const double c = std::cos(a.yaw_rad), sn = std::sin(a.yaw_rad);
  const Eigen::Vector2d d = b.position - a.position;
  const Eigen::Vector2d local(c * d.x() + sn * d.y(), -sn * d.x() + c * d.y());
  const double ex = d_zx_ - std::abs(local.x()), ey = d_zy_ - std::abs(local.y());
  // Offset mostly along y: box (d_x − |Δx|) × (d_y + |Δy|); along x: the converse.
  Eigen::Vector2d extent;
  if (std::abs(local.y()) >= std::abs(local.x()) && ex >= 0.5 * d_zx_) {
    extent = {ex, d_zy_ + std::abs(local.y())};
  } else if (std::abs(local.x()) > std::abs(local.y()) && ey >= 0.5 * d_zy_) {
    extent = {d_zx_ + std::abs(local.x()), ey};
  } else {
    return false;
  }
  *half_extent = 0.5 * extent;
  return true;
}

int HorizonLayout::slot(int j) const {
  const int s = j - first_adaptable();
  return (s >= 0 && s < num_adaptable_) ? s : -1;
}

int MaxAdaptableFootsteps(double horizon_s, double t_min_s, const walk::FootstepPlan& plan) {
  if (!(t_min_s > 0)) throw std::invalid_argument("MaxAdaptableFootsteps: t_min must be > 0");
  const int bound = static_cast<int>(std::floor(horizon_s / t_min_s + 1e-9)) + 2;
  return std::max(1, std::min(bound, plan.size() - 2));
}

}  // namespace steplab::ismpc
