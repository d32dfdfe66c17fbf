// The hand-checkable case of the IS-MPC tests: δ = 0.1 s, C = 3, one
// adaptable footstep. Plan (f = 0.15): feet 0 (L, (0, 0.1)) and 1 (R,
// (0, −0.1)) at t = 0, foot 2 (L, (0.2, 0.1)) lands at 1.0 s, foot 3 (R,
// (0.4, −0.1)) at 2.0 s. At t_k = 0.8 s the robot is in single support on
// foot 1 ([0.15, 0.85] s); samples 1..3 (0.9, 1.0, 1.1 s) fall in the double
// support 1 → 2 ([0.85, 1.15] s) with λ = 0, 0.5, 1 (grid-aligned).
#ifndef STEPLAB_TESTS_ISMPC_SMALL_CASE_H_
#define STEPLAB_TESTS_ISMPC_SMALL_CASE_H_

#include "walk/footstep_plan.h"
#include "walk/robot.h"

namespace steplab::ismpc::testing {

inline walk::FootstepPlan SmallPlan() {
  walk::FootstepPlan plan;
  plan.double_support_fraction = 0.15;
  auto add = [&](double x, double y, walk::Foot foot, double t) {
    walk::Footstep s;
    s.position = {x, y};
    s.foot = foot;
    s.t_impact_s = t;
    plan.steps.push_back(s);
  };
  add(0.0, 0.1, walk::Foot::kLeft, 0.0);
  add(0.0, -0.1, walk::Foot::kRight, 0.0);
  add(0.2, 0.1, walk::Foot::kLeft, 1.0);
  add(0.4, -0.1, walk::Foot::kRight, 2.0);
  return plan;
}

constexpr double kSmallDelta = 0.1;
constexpr double kSmallTk = 0.8;

}  // namespace steplab::ismpc::testing

#endif  // STEPLAB_TESTS_ISMPC_SMALL_CASE_H_
