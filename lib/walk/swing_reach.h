// Where a swing foot can be at rest by a given time: the reach model both
// controllers and the plant share (docs/plant-and-scenarios.md, "Swing foot").
//
// The swing foot is a point moving in the plane of the stance foot's frame
// (x along the stance foot's yaw, y to its left), each axis an independent
// double integrator with |v| ≤ max_speed_mps and |a| ≤ max_acceleration_mps2
// (RobotParams::max_swing_speed_mps, max_swing_acceleration_mps2). It lifts
// off at rest at the start of single support and must be at rest where it
// lands, at the end of single support (walk/footstep_plan.h).
//
// Per axis, from velocity v0 with time τ left, the positions it can be at
// rest at form an interval [lo(τ), hi(τ)] around its current position:
// hi(τ) is bang–coast–bang (accelerate at A to the peak speed
// v_p = min(V, (Aτ + v0)/2), coast, brake at A to rest), lo(τ) = −hi(τ) for
// −v0. Both grow monotonically with τ. When |v0| > Aτ it cannot stop in
// time: the interval collapses to its stopping point (can_stop = false).
#ifndef STEPLAB_WALK_SWING_REACH_H_
#define STEPLAB_WALK_SWING_REACH_H_

#include <Eigen/Dense>

#include "walk/robot.h"

namespace steplab::walk {

struct SwingLimits {
  double max_speed_mps = 3.0;          // V, per axis of the stance frame
  double max_acceleration_mps2 = 20.0;  // A, per axis of the stance frame
};
// The robot's limits (RobotParams::max_swing_*).
SwingLimits SwingLimitsOf(const RobotParams& robot);

// One axis: offsets from the current position [m] where the foot can be at
// rest after tau_s seconds, from velocity v0_mps (clamped to ±V).
struct ReachInterval {
  double lo_m = 0, hi_m = 0;
  bool can_stop = true;
};
ReachInterval ReachAtRest(double v0_mps, double tau_s, const SwingLimits& limits);

// Both axes, in the frame's coordinates (velocity expressed in that frame).
struct ReachBox {
  Eigen::Vector2d lo_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d hi_m = Eigen::Vector2d::Zero();
  bool can_stop = true;
};
ReachBox ReachAtRest(const Eigen::Vector2d& v0_mps, double tau_s, const SwingLimits& limits);

// The shortest time [s] after which the foot can be at rest at offset d_m
// from velocity v0_mps, per axis; the 2-D one is the larger of the two axes
// (frame coordinates). 0 when already there at rest.
double TimeToRest(double d_m, double v0_mps, const SwingLimits& limits);
double TimeToRest(const Eigen::Vector2d& d_m, const Eigen::Vector2d& v0_mps,
                  const SwingLimits& limits);

// The smallest peak speed [m/s] of a rest-to-rest motion over |d_m| in
// duration_s with |a| ≤ max_acceleration_mps2 (no speed limit): +inf when
// A·T² < 4|d|, 0 for d = 0. The "needed swing speed" of an executed step.
double RestToRestPeakSpeed(double d_m, double duration_s, double max_acceleration_mps2);

}  // namespace steplab::walk

#endif  // STEPLAB_WALK_SWING_REACH_H_
