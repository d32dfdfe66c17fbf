// External pushes on the CoM: a constant horizontal force over an interval.
// The start is either an absolute time or "step k plus an offset": offset_s
// after footstep k−1 of the nominal plan lands, i.e. during the swing that
// ends with footstep k (the seed's pushes: step 6, offset 0.15 s, 0.10 s).
// Plan indices follow walk/footstep_plan.h: steps[0], steps[1] are the
// initial feet, so k ≥ 2 and footstep k must exist.
#ifndef STEPLAB_LIP_PUSH_H_
#define STEPLAB_LIP_PUSH_H_

#include <Eigen/Dense>
#include <vector>

#include "walk/footstep_plan.h"

namespace steplab::lip {

struct Push {
  enum class Start { kAbsolute, kStepOffset };
  Start start = Start::kAbsolute;
  double t_start_s = 0.0;  // kAbsolute
  int step = 2;            // kStepOffset: the footstep whose swing is pushed
  double offset_s = 0.0;   // kStepOffset: after footstep step−1 lands
  double duration_s = 0.0;
  Eigen::Vector2d force_n = Eigen::Vector2d::Zero();  // [N], world frame
};

// A push with its start resolved to absolute time: force on [t_begin, t_end).
struct TimedPush {
  double t_begin_s = 0.0;
  double t_end_s = 0.0;
  Eigen::Vector2d force_n = Eigen::Vector2d::Zero();
};

// Resolves the start against `plan`. Throws std::invalid_argument when the
// push names a footstep the plan does not have, or durations are invalid.
TimedPush ResolvePush(const Push& push, const walk::FootstepPlan& plan);

// All pushes of a run, resolved once; the sum of forces acting at time t.
class PushSchedule {
 public:
  PushSchedule() = default;
  PushSchedule(const std::vector<Push>& pushes, const walk::FootstepPlan& plan);
  explicit PushSchedule(std::vector<TimedPush> pushes);

  // Total force over [t, t') when no push starts or ends inside it.
  Eigen::Vector2d ForceAt(double t_s) const;
  // The first push boundary strictly inside (t0, t1), or t1 if none: the
  // plant splits a tick there so that the force is constant per piece.
  double NextBoundary(double t0_s, double t1_s) const;
  const std::vector<TimedPush>& pushes() const { return pushes_; }

 private:
  std::vector<TimedPush> pushes_;
};

}  // namespace steplab::lip

#endif  // STEPLAB_LIP_PUSH_H_
