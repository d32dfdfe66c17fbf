#include "lip/push.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace steplab::lip {
namespace {

walk::FootstepPlan Plan() {
  walk::FootstepPlan plan;
  for (int j = 0; j < 8; ++j) {
    walk::Footstep s;
    s.t_impact_s = j < 2 ? 0.0 : 0.5 * (j - 1);  // impacts 0.5, 1.0, ...
    plan.steps.push_back(s);
  }
  return plan;
}

TEST(Push, StepOffsetStartsAfterThePreviousImpact) {
  Push p;
  p.start = Push::Start::kStepOffset;
  p.step = 6;
  p.offset_s = 0.15;
  p.duration_s = 0.1;
  p.force_n = {94, 0};
  const TimedPush t = ResolvePush(p, Plan());
  EXPECT_DOUBLE_EQ(t.t_begin_s, 2.0 + 0.15);  // footstep 5 lands at 2.0
  EXPECT_DOUBLE_EQ(t.t_end_s, 2.25);
}

TEST(Push, RejectsStepsThePlanDoesNotHave) {
  Push p;
  p.start = Push::Start::kStepOffset;
  p.duration_s = 0.1;
  for (int step : {0, 1, 8, 20}) {
    p.step = step;
    EXPECT_THROW(ResolvePush(p, Plan()), std::invalid_argument) << step;
  }
  p.step = 7;
  EXPECT_NO_THROW(ResolvePush(p, Plan()));
  p.duration_s = -1;
  EXPECT_THROW(ResolvePush(p, Plan()), std::invalid_argument);
}

TEST(PushSchedule, SumsOverlappingForcesAndFindsBoundaries) {
  PushSchedule s({TimedPush{1.0, 1.1, {10, 0}}, TimedPush{1.05, 1.2, {0, -5}}});
  EXPECT_EQ(s.ForceAt(0.99), Eigen::Vector2d(0, 0));
  EXPECT_EQ(s.ForceAt(1.0), Eigen::Vector2d(10, 0));
  EXPECT_EQ(s.ForceAt(1.07), Eigen::Vector2d(10, -5));
  EXPECT_EQ(s.ForceAt(1.1), Eigen::Vector2d(0, -5));
  EXPECT_EQ(s.ForceAt(1.2), Eigen::Vector2d(0, 0));
  EXPECT_DOUBLE_EQ(s.NextBoundary(0.995, 1.005), 1.0);
  EXPECT_DOUBLE_EQ(s.NextBoundary(1.0, 1.01), 1.01);  // the start itself is not inside
  EXPECT_DOUBLE_EQ(s.NextBoundary(1.04, 1.2), 1.05);
}

}  // namespace
}  // namespace steplab::lip
