#include "lip/push.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace steplab::lip {

TimedPush ResolvePush(const Push& push, const walk::FootstepPlan& plan) {
  if (!(std::isfinite(push.duration_s) && push.duration_s >= 0.0)) {
    throw std::invalid_argument("push: duration must be finite and >= 0");
  }
  if (!push.force_n.allFinite()) throw std::invalid_argument("push: force must be finite");
  TimedPush timed;
  if (push.start == Push::Start::kAbsolute) {
    if (!std::isfinite(push.t_start_s)) throw std::invalid_argument("push: start not finite");
    timed.t_begin_s = push.t_start_s;
  } else {
    if (push.step < 2 || push.step >= plan.size()) {
      throw std::invalid_argument("push: step " + std::to_string(push.step) +
                                  " is not a step of the plan (expected 2.." +
                                  std::to_string(plan.size() - 1) + ")");
    }
    if (!std::isfinite(push.offset_s)) throw std::invalid_argument("push: offset not finite");
    timed.t_begin_s = plan.steps[push.step - 1].t_impact_s + push.offset_s;
  }
  timed.t_end_s = timed.t_begin_s + push.duration_s;
  timed.force_n = push.force_n;
  return timed;
}

PushSchedule::PushSchedule(const std::vector<Push>& pushes, const walk::FootstepPlan& plan) {
  pushes_.reserve(pushes.size());
  for (const Push& p : pushes) pushes_.push_back(ResolvePush(p, plan));
}

PushSchedule::PushSchedule(std::vector<TimedPush> pushes) : pushes_(std::move(pushes)) {}

Eigen::Vector2d PushSchedule::ForceAt(double t_s) const {
  Eigen::Vector2d f = Eigen::Vector2d::Zero();
  for (const TimedPush& p : pushes_) {
    if (t_s >= p.t_begin_s && t_s < p.t_end_s) f += p.force_n;
  }
  return f;
}

double PushSchedule::NextBoundary(double t0_s, double t1_s) const {
  double next = t1_s;
  for (const TimedPush& p : pushes_) {
    if (p.t_begin_s > t0_s && p.t_begin_s < next) next = p.t_begin_s;
    if (p.t_end_s > t0_s && p.t_end_s < next) next = p.t_end_s;
  }
  return next;
}

}  // namespace steplab::lip
