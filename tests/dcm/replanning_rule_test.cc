#include "dcm/replanning_rule.h"

#include <gtest/gtest.h>

namespace steplab::dcm {
namespace {

TEST(ReplanningRule, FiresOnlyAboveAThreshold) {
  const ReplanThresholds th;  // 0.01 m, 0.01 m, 0.01 s
  const Eigen::Vector2d p(0.87, -0.1), e(0.9, -0.08);
  EXPECT_FALSE(DecideReplan(th, p, p, e, e, 2.9, 2.9).replan);
  // Each criterion alone.
  EXPECT_TRUE(DecideReplan(th, p, p + Eigen::Vector2d(0.0, 0.011), e, e, 2.9, 2.9).replan);
  EXPECT_TRUE(DecideReplan(th, p, p, e, e + Eigen::Vector2d(0.008, 0.008), 2.9, 2.9).replan);
  EXPECT_TRUE(DecideReplan(th, p, p, e, e, 2.9, 2.889).replan);
  // Below, and at the threshold: no replan.
  EXPECT_FALSE(DecideReplan(th, p, p + Eigen::Vector2d(0.006, 0.006), e,
                            e + Eigen::Vector2d(0.0, -0.0099), 2.9, 2.9099)
                   .replan);
  const ReplanDecision d = DecideReplan(th, p, p + Eigen::Vector2d(0.003, 0.004), e, e, 2.9, 2.95);
  EXPECT_NEAR(d.footstep_change_m, 0.005, 1e-15);
  EXPECT_NEAR(d.impact_change_s, 0.05, 1e-12);
  EXPECT_TRUE(d.replan);
  // Configurable thresholds.
  ReplanThresholds loose{0.1, 0.1, 0.1};
  EXPECT_FALSE(DecideReplan(loose, p, p + Eigen::Vector2d(0.05, 0), e, e, 2.9, 2.95).replan);
  ReplanThresholds zero{0, 0, 0};
  EXPECT_TRUE(DecideReplan(zero, p, p + Eigen::Vector2d(1e-9, 0), e, e, 2.9, 2.9).replan);
}

TEST(ReplanningRule, RejectsBadThresholds) {
  EXPECT_THROW(ValidateReplanThresholds({-0.01, 0.01, 0.01}), std::invalid_argument);
  EXPECT_THROW(ValidateReplanThresholds({0.01, 0.01, std::nan("")}), std::invalid_argument);
  EXPECT_NO_THROW(ValidateReplanThresholds({}));
}

}  // namespace
}  // namespace steplab::dcm
