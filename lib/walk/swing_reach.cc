#include "walk/swing_reach.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace steplab::walk {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Largest displacement at which the foot is at rest after tau, from v0
// (|v0| ≤ V, |v0| ≤ A·tau): bang (to v_p), coast, bang (to rest).
double MaxDisplacement(double v0, double tau, double V, double A) {
  const double vp = std::min(V, 0.5 * (A * tau + v0));
  const double t_coast = std::max(0.0, tau - (2.0 * vp - v0) / A);
  return (vp * vp - v0 * v0) / (2.0 * A) + vp * t_coast + vp * vp / (2.0 * A);
}

}  // namespace

SwingLimits SwingLimitsOf(const RobotParams& robot) {
  return {robot.max_swing_speed_mps, robot.max_swing_acceleration_mps2};
}

ReachInterval ReachAtRest(double v0, double tau, const SwingLimits& limits) {
  const double V = limits.max_speed_mps, A = limits.max_acceleration_mps2;
  v0 = std::clamp(v0, -V, V);
  tau = std::max(0.0, tau);
  ReachInterval r;
  if (std::abs(v0) > A * tau) {  // cannot stop in time: its stopping point
    r.can_stop = false;
    r.lo_m = r.hi_m = std::copysign(v0 * v0 / (2.0 * A), v0);
    return r;
  }
  r.hi_m = MaxDisplacement(v0, tau, V, A);
  r.lo_m = -MaxDisplacement(-v0, tau, V, A);
  return r;
}

ReachBox ReachAtRest(const Eigen::Vector2d& v0, double tau, const SwingLimits& limits) {
  const ReachInterval x = ReachAtRest(v0.x(), tau, limits);
  const ReachInterval y = ReachAtRest(v0.y(), tau, limits);
  ReachBox b;
  b.lo_m = {x.lo_m, y.lo_m};
  b.hi_m = {x.hi_m, y.hi_m};
  b.can_stop = x.can_stop && y.can_stop;
  return b;
}

double TimeToRest(double d, double v0, const SwingLimits& limits) {
  const double V = limits.max_speed_mps, A = limits.max_acceleration_mps2;
  v0 = std::clamp(v0, -V, V);
  auto inside = [&](double tau) {
    const ReachInterval r = ReachAtRest(v0, tau, limits);
    return r.can_stop && r.lo_m <= d && d <= r.hi_m;
  };
  if (inside(0.0)) return 0.0;
  // An upper bound: stop, then cover the rest at the speed limit.
  double hi = std::abs(v0) / A + 2.0 * V / A + (std::abs(d) + v0 * v0 / (2.0 * A)) / V + 1.0;
  double lo = 0.0;
  if (!inside(hi)) return kInf;  // not for finite limits; guards NaN input
  for (int i = 0; i < 80 && hi - lo > 1e-12 * std::max(1.0, hi); ++i) {
    const double mid = 0.5 * (lo + hi);
    (inside(mid) ? hi : lo) = mid;
  }
  return hi;
}

double TimeToRest(const Eigen::Vector2d& d, const Eigen::Vector2d& v0, const SwingLimits& limits) {
  return std::max(TimeToRest(d.x(), v0.x(), limits), TimeToRest(d.y(), v0.y(), limits));
}

double RestToRestPeakSpeed(double d, double T, double A) {
  d = std::abs(d);
  if (d == 0.0) return 0.0;
  double disc = A * A * T * T - 4.0 * A * d;
  // A distance on the bang-bang boundary (A·T² = 4d) up to rounding.
  if (disc < 0.0 && disc > -1e-12 * A * A * T * T) disc = 0.0;
  if (!(T > 0.0) || disc < 0.0) return kInf;
  return 0.5 * (A * T - std::sqrt(disc));
}

}  // namespace steplab::walk
