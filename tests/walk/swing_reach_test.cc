// The swing-foot reach model against closed forms and a brute-force search
// over a wider family of motions than the one it is built from.
#include "walk/swing_reach.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "walk/robot.h"

namespace steplab::walk {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const SwingLimits kLimits{3.0, 20.0};

TEST(SwingLimitsOf, AreTheRobots) {
  RobotParams robot = RobotPreset("hrp4_seed");
  robot.max_swing_speed_mps = 2.5;
  robot.max_swing_acceleration_mps2 = 12.0;
  const SwingLimits l = SwingLimitsOf(robot);
  EXPECT_EQ(l.max_speed_mps, 2.5);
  EXPECT_EQ(l.max_acceleration_mps2, 12.0);
}

// From rest: hi = Aτ²/4 while the peak Aτ/2 stays below V, else Vτ − V²/A.
TEST(ReachAtRest, FromRestMatchesTheClosedForm) {
  const double V = kLimits.max_speed_mps, A = kLimits.max_acceleration_mps2;
  for (double tau : {0.0, 0.05, 0.2, 0.3, 0.35, 0.5, 1.0}) {
    const double hi = A * tau / 2 <= V ? A * tau * tau / 4 : V * tau - V * V / A;
    const ReachInterval r = ReachAtRest(0.0, tau, kLimits);
    EXPECT_TRUE(r.can_stop);
    EXPECT_NEAR(r.hi_m, hi, 1e-14) << tau;
    EXPECT_NEAR(r.lo_m, -hi, 1e-14) << tau;
  }
}

// Brute force: accelerate at any a1 ∈ [−A, A] for up to t1 (until |v| = V),
// coast, brake at A to rest exactly at τ (a superset of bang–coast–bang):
// every such motion ends within [lo, hi], and the best come within 1 mm.
TEST(ReachAtRest, BoundsEveryThreePhaseMotionAndIsAttained) {
  const double V = kLimits.max_speed_mps, A = kLimits.max_acceleration_mps2;
  for (double v0 : {-2.9, -1.0, 0.0, 0.5, 2.0, 3.0}) {
    for (double tau : {0.16, 0.25, 0.4, 0.7}) {
      const ReachInterval r = ReachAtRest(v0, tau, kLimits);
      ASSERT_TRUE(r.can_stop);
      double best_hi = -kInf, best_lo = kInf;
      const int n = 400;
      for (int i = 0; i <= n; ++i) {
        const double a1 = -A + 2.0 * A * i / n;
        for (int k = 0; k <= n; ++k) {
          // Accelerating for t1 at most, and only until |v| = V.
          const double t1 = tau * k / n;
          const double v1 = std::clamp(v0 + a1 * t1, -V, V);
          const double t_accel = a1 == 0.0 ? t1 : std::min(t1, std::abs((v1 - v0) / a1));
          const double t_brake = std::abs(v1) / A;
          const double t_coast = tau - t_accel - t_brake;
          if (t_coast < 0) continue;
          const double x =
              v0 * t_accel + 0.5 * a1 * t_accel * t_accel + v1 * t_coast + 0.5 * v1 * t_brake;
          EXPECT_LE(x, r.hi_m + 1e-12) << v0 << " " << tau;
          EXPECT_GE(x, r.lo_m - 1e-12) << v0 << " " << tau;
          best_hi = std::max(best_hi, x);
          best_lo = std::min(best_lo, x);
        }
      }
      EXPECT_NEAR(best_hi, r.hi_m, 1e-3) << v0 << " " << tau;
      EXPECT_NEAR(best_lo, r.lo_m, 1e-3) << v0 << " " << tau;
    }
  }
}

TEST(ReachAtRest, TooFastToStopCollapsesToTheStoppingPoint) {
  const ReachInterval r = ReachAtRest(2.0, 0.05, kLimits);  // A·τ = 1 < 2
  EXPECT_FALSE(r.can_stop);
  EXPECT_NEAR(r.lo_m, 0.1, 1e-15);  // v²/(2A)
  EXPECT_EQ(r.lo_m, r.hi_m);
  const ReachBox b = ReachAtRest(Eigen::Vector2d(0.0, -2.0), 0.05, kLimits);
  EXPECT_FALSE(b.can_stop);
  EXPECT_NEAR(b.lo_m.y(), -0.1, 1e-15);
  EXPECT_NEAR(b.lo_m.x(), -20.0 * 0.05 * 0.05 / 4, 1e-15);  // x starts at rest: A·τ²/4
  EXPECT_EQ(b.hi_m.x(), -b.lo_m.x());
}

// From rest: 2·sqrt(d/A) while d ≤ V²/A, else d/V + V/A.
TEST(TimeToRest, FromRestMatchesTheClosedForm) {
  const double V = kLimits.max_speed_mps, A = kLimits.max_acceleration_mps2;
  EXPECT_EQ(TimeToRest(0.0, 0.0, kLimits), 0.0);
  for (double d : {0.01, 0.2, 0.45, 0.7, 2.0}) {
    const double t = d <= V * V / A ? 2 * std::sqrt(d / A) : d / V + V / A;
    EXPECT_NEAR(TimeToRest(d, 0.0, kLimits), t, 1e-10) << d;
    EXPECT_NEAR(TimeToRest(-d, 0.0, kLimits), t, 1e-10) << d;
  }
}

// Moving away from the target: brake to rest (v0/A, v0²/2A further away),
// then the from-rest time to cover the rest.
TEST(TimeToRest, MovingAwayBrakesFirst) {
  const double A = kLimits.max_acceleration_mps2;
  const double v0 = -2.0, d = 0.3;
  const double back = v0 * v0 / (2 * A);
  const double expected = -v0 / A + TimeToRest(d + back, 0.0, kLimits);
  EXPECT_NEAR(TimeToRest(d, v0, kLimits), expected, 1e-10);
  // The 2-D time is the slower axis.
  EXPECT_NEAR(TimeToRest(Eigen::Vector2d(d, 0.01), Eigen::Vector2d(v0, 0.0), kLimits), expected,
              1e-10);
}

// The reach interval and the time to rest are inverse: at τ = TimeToRest(hi(τ)).
TEST(TimeToRest, InvertsReachAtRest) {
  for (double v0 : {-1.5, 0.0, 1.0}) {
    for (double tau : {0.2, 0.35, 0.6}) {
      const ReachInterval r = ReachAtRest(v0, tau, kLimits);
      EXPECT_NEAR(TimeToRest(r.hi_m, v0, kLimits), tau, 1e-9) << v0 << " " << tau;
      EXPECT_NEAR(TimeToRest(r.lo_m, v0, kLimits), tau, 1e-9) << v0 << " " << tau;
    }
  }
}

// The peak v of a rest-to-rest trapezoid covers d = vT − v²/A; the smallest
// such v is the needed speed, and with exactly that speed limit the time to
// rest is T.
TEST(RestToRestPeakSpeed, ClosedFormAndConsistency) {
  const double A = 20.0;
  EXPECT_EQ(RestToRestPeakSpeed(0.0, 0.3, A), 0.0);
  for (double d : {0.05, 0.2, 0.35, -0.35}) {
    const double T = 0.35;
    const double v = RestToRestPeakSpeed(d, T, A);
    ASSERT_TRUE(std::isfinite(v)) << d;
    EXPECT_NEAR(v * T - v * v / A, std::abs(d), 1e-13) << d;
    EXPECT_LE(v, A * T / 2 + 1e-13);
    EXPECT_NEAR(TimeToRest(d, 0.0, SwingLimits{v, A}), T, 1e-9) << d;
    // A lower speed limit cannot make it in T.
    EXPECT_GT(TimeToRest(d, 0.0, SwingLimits{0.99 * v, A}), T) << d;
  }
  // Bang–bang at A covers at most A·T²/4, at the peak A·T/2; beyond it no
  // speed suffices.
  EXPECT_NEAR(RestToRestPeakSpeed(A * 0.09 / 4 * (1 - 1e-12), 0.3, A), A * 0.3 / 2, 1e-4);
  EXPECT_EQ(RestToRestPeakSpeed(A * 0.09 / 4 + 1e-6, 0.3, A), kInf);
  EXPECT_EQ(RestToRestPeakSpeed(0.1, 0.0, A), kInf);
}

}  // namespace
}  // namespace steplab::walk
