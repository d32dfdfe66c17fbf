// The swing foot of the closed loop (docs/plant-and-scenarios.md, "Swing
// foot"): a point in the plane that can only go where walk/swing_reach.h says
// it can, so that a footstep lands where a foot could actually be.
//
// Phases follow walk/footstep_plan.h. The single support of stance foot j is
// [t_j + fΔ_j, t_{j+1} − fΔ_j]; the swing foot is footstep j−1's foot. It
// lifts off AT REST from where footstep j−1 landed at the first tick of that
// single support and lands, as footstep j+1, at the first tick at which
// PhaseAt(plan, t) is no longer the single support of j (a controller may
// move that time, even to now).
//
// During the swing, every control tick, the foot tracks the controller's
// current target plan.steps[j+1].position time-optimally, per axis of the
// stance foot's frame (x along the stance yaw): each axis is a double
// integrator with |v| ≤ V, |a| ≤ A (walk::SwingLimits), driven by the
// bang–coast–bang control that brings it to rest on the target as early as
// possible, then holds it there. The target is constant over a tick; the
// motion is evaluated in closed form over 1 ms sub-steps (exact per
// sub-step, no chatter: a sub-step that would pass the arrival snaps onto the
// target at rest).
//
// At touch-down the foot is at `foot`; it counts as having reached the
// target when |foot − target| ≤ kReachedTolerance_m (then foot := target).
// What the footstep's landed position is depends on the plant mode and is
// decided by the caller (sim/simulation.cc): where the foot is (physical) or
// on the target (ideal, the seed's teleporting foot).
#ifndef STEPLAB_SIM_SWING_FOOT_H_
#define STEPLAB_SIM_SWING_FOOT_H_

#include <Eigen/Dense>
#include <vector>

#include "control/controller.h"
#include "walk/footstep_plan.h"
#include "walk/support_polygon.h"
#include "walk/swing_reach.h"

namespace steplab::sim {

// A landing within this distance of the target counts as reached [m].
constexpr double kReachedTolerance_m = 1e-3;
// Longest sub-step of the swing-foot integration [s].
constexpr double kSwingSubStep_s = 1e-3;

// One axis, one step of h seconds of the time-optimal motion from (x, v)
// to rest at `target` with |v| ≤ V, |a| ≤ A (v is first clamped to ±V).
// Exact for a constant target; lands on (target, 0) when it arrives within h.
void TimeOptimalAxisStep(double target_m, double h_s, const walk::SwingLimits& limits, double* x_m,
                         double* v_mps);

// A footstep that landed during the run.
struct LandedFootstep {
  int index = -1;                                       // plan index (≥ 2)
  Eigen::Vector2d commanded = Eigen::Vector2d::Zero();  // target at touch-down [m]
  Eigen::Vector2d foot = Eigen::Vector2d::Zero();       // swing foot at touch-down [m]
  Eigen::Vector2d landed = Eigen::Vector2d::Zero();     // where the footstep is [m]
  bool reached = false;  // |foot − commanded| ≤ kReachedTolerance_m
  double t_lift_off_s = 0, t_touch_down_s = 0, swing_duration_s = 0;
  // max over the stance-frame axes of walk::RestToRestPeakSpeed(|commanded −
  // lift-off position| − kReachedTolerance_m, swing duration, A): the smallest peak speed any
  // rest-to-rest motion to the target needs [m/s] (a lower bound; +inf when
  // even bang–bang at A cannot make it).
  double needed_speed_mps = 0;

  double landing_error_m() const { return (foot - commanded).norm(); }
};

class SwingFootModel {
 public:
  // Preallocates for plans of up to `max_footsteps` footsteps. Throws
  // std::invalid_argument for non-positive or non-finite limits.
  SwingFootModel(const walk::SwingLimits& limits, int max_footsteps);

  // Sets the landed positions of the two initial feet; no swing.
  void Reset(const walk::FootstepPlan& plan);

  // At tick time t, with the controller's current plan: a swing whose
  // single support is over touches down (returns true and fills *landing,
  // with landed = foot when teleport is false, else = commanded); then a
  // single support that has begun lifts its swing foot off. Idempotent for
  // one t and plan. No heap allocation once `plan` fits the capacity.
  bool Update(const walk::FootstepPlan& plan, double t_s, bool teleport, LandedFootstep* landing);

  // Moves the swing foot over dt toward the current target of `plan`.
  void Advance(const walk::FootstepPlan& plan, double dt_s);

  const SwingFootState& state() const { return state_; }
  // Footstep `index` as the robot stands on it: the landed position if it
  // landed (or is an initial foot), else the plan's.
  walk::Footstep Effective(const walk::FootstepPlan& plan, int index) const;
  // True when footstep `index` landed during the run or is an initial foot.
  bool HasLanded(int index) const;

 private:
  Eigen::Matrix2d StanceRotation(const walk::FootstepPlan& plan) const;

  walk::SwingLimits limits_;
  SwingFootState state_;
  int stance_ = -1;            // stance foot of the active swing
  int last_swung_stance_ = 0;  // single supports already swung (stance ≤ this)
  double t_lift_off_s_ = 0;
  Eigen::Vector2d lift_off_ = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> landed_;    // per plan index
  std::vector<unsigned char> has_landed_;  // per plan index
};

// The support polygon of `phase` with every landed footstep where it landed.
walk::ConvexPolygon LandedSupportPolygon(const walk::FootstepPlan& plan,
                                         const walk::SupportPhase& phase,
                                         const SwingFootModel& swing, double d_x_m, double d_y_m);

}  // namespace steplab::sim

#endif  // STEPLAB_SIM_SWING_FOOT_H_
