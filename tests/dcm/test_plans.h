// Footstep plans for the DCM tests: a straight walk like the seed's Table 3
// and random plans (positions, yaws and step durations drawn at random).
#ifndef STEPLAB_TESTS_DCM_TEST_PLANS_H_
#define STEPLAB_TESTS_DCM_TEST_PLANS_H_

#include <cmath>
#include <random>

#include "walk/footstep_plan.h"

namespace steplab::dcm::testing {

// Initial feet at x = 0, y = ±ℓ/2 (left first), then `walking_steps` steps of
// `length_m` along +x lasting `duration_s` each; the walk starts at t = 0 and
// foot 1 "lands" at t = first_impact_s.
inline walk::FootstepPlan StraightPlan(int walking_steps, double length_m = 0.17,
                                       double duration_s = 0.58, double ell_m = 0.2,
                                       double first_impact_s = 0.4, double f = 0.2) {
  walk::FootstepPlan plan;
  plan.double_support_fraction = f;
  walk::Footstep s0, s1;
  s0.foot = walk::Foot::kLeft;
  s0.position = {0.0, ell_m / 2};
  s0.t_impact_s = 0.0;
  s1.foot = walk::Foot::kRight;
  s1.position = {0.0, -ell_m / 2};
  s1.t_impact_s = first_impact_s;
  plan.steps = {s0, s1};
  for (int k = 0; k < walking_steps; ++k) {
    walk::Footstep s;
    const walk::Footstep& last = plan.steps.back();
    s.foot = walk::Other(last.foot);
    s.position = {last.position.x() + length_m, s.foot == walk::Foot::kLeft ? ell_m / 2 : -ell_m / 2};
    s.t_impact_s = last.t_impact_s + duration_s;
    plan.steps.push_back(s);
  }
  return plan;
}

inline walk::FootstepPlan RandomPlan(std::mt19937& rng, int walking_steps) {
  std::uniform_real_distribution<double> len(0.0, 0.3), lat(0.15, 0.25), dur(0.3, 0.8),
      yaw(-0.3, 0.3), f(0.05, 0.3), start(0.0, 0.5);
  walk::FootstepPlan plan = StraightPlan(0, 0.0, 0.5, lat(rng), start(rng), f(rng));
  for (int k = 0; k < walking_steps; ++k) {
    walk::Footstep s;
    const walk::Footstep& last = plan.steps.back();
    s.foot = walk::Other(last.foot);
    s.yaw_rad = last.yaw_rad + yaw(rng);
    const double side = s.foot == walk::Foot::kLeft ? 1.0 : -1.0;
    const double l = len(rng), w = lat(rng);
    s.position = last.position + Eigen::Vector2d(std::cos(s.yaw_rad) * l - std::sin(s.yaw_rad) * side * w,
                                                 std::sin(s.yaw_rad) * l + std::cos(s.yaw_rad) * side * w);
    s.t_impact_s = last.t_impact_s + dur(rng);
    plan.steps.push_back(s);
  }
  return plan;
}

}  // namespace steplab::dcm::testing

#endif  // STEPLAB_TESTS_DCM_TEST_PLANS_H_
