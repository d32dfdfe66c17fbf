#include "walk/footstep_plan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace steplab::walk {
namespace {

// Initial feet at t = 0; steps land at 1.0, 1.5, 2.5 (f = 0.2).
FootstepPlan HandBuiltPlan() {
  FootstepPlan plan;
  plan.double_support_fraction = 0.2;
  const double t[] = {0.0, 0.0, 1.0, 1.5, 2.5};
  for (int j = 0; j < 5; ++j) {
    Footstep s;
    s.foot = j % 2 == 0 ? Foot::kRight : Foot::kLeft;
    s.position = {0.2 * j, s.foot == Foot::kLeft ? 0.1 : -0.1};
    s.t_impact_s = t[j];
    plan.steps.push_back(s);
  }
  return plan;
}

TEST(PhaseAt, InitialDoubleSupportUntilFirstSingleSupport) {
  const FootstepPlan plan = HandBuiltPlan();
  // Δ_1 = 1.0: first single support starts at 0 + 0.2·1.0 = 0.2.
  SupportPhase p = PhaseAt(plan, 0.1);
  EXPECT_TRUE(p.double_support);
  EXPECT_EQ(p.from, 0);
  EXPECT_EQ(p.to, 1);
  EXPECT_DOUBLE_EQ(p.t_begin_s, 0.0);
  EXPECT_DOUBLE_EQ(p.t_end_s, 0.2);
  EXPECT_NEAR(p.lambda, 0.5, 1e-12);
}

TEST(PhaseAt, SingleSupportOfEachStanceFoot) {
  const FootstepPlan plan = HandBuiltPlan();
  SupportPhase p = PhaseAt(plan, 0.5);  // foot 1: [0.2, 0.8]
  EXPECT_FALSE(p.double_support);
  EXPECT_EQ(p.stance, 1);
  EXPECT_DOUBLE_EQ(p.t_begin_s, 0.2);
  EXPECT_DOUBLE_EQ(p.t_end_s, 0.8);
  p = PhaseAt(plan, 1.3);  // foot 2: Δ_2 = 0.5 → [1.1, 1.4]
  EXPECT_FALSE(p.double_support);
  EXPECT_EQ(p.stance, 2);
  EXPECT_NEAR(p.t_begin_s, 1.1, 1e-12);
  EXPECT_NEAR(p.t_end_s, 1.4, 1e-12);
  p = PhaseAt(plan, 2.0);  // foot 3: Δ_3 = 1.0 → [1.7, 2.3]
  EXPECT_FALSE(p.double_support);
  EXPECT_EQ(p.stance, 3);
}

TEST(PhaseAt, DoubleSupportAroundImpactUsesBothDurations) {
  const FootstepPlan plan = HandBuiltPlan();
  // Impact 2 at 1.0: [1.0 − 0.2·1.0, 1.0 + 0.2·0.5] = [0.8, 1.1].
  SupportPhase p = PhaseAt(plan, 0.95);
  EXPECT_TRUE(p.double_support);
  EXPECT_EQ(p.from, 1);
  EXPECT_EQ(p.to, 2);
  EXPECT_NEAR(p.t_begin_s, 0.8, 1e-12);
  EXPECT_NEAR(p.t_end_s, 1.1, 1e-12);
  EXPECT_NEAR(p.lambda, 0.5, 1e-12);
  // Boundaries are half-open: the phase starts at its t_begin.
  EXPECT_TRUE(PhaseAt(plan, 0.8).double_support);
  EXPECT_FALSE(PhaseAt(plan, 1.1).double_support);
}

TEST(PhaseAt, FinalDoubleSupportNeverEnds) {
  const FootstepPlan plan = HandBuiltPlan();
  for (double t : {2.3, 2.5, 3.0, 100.0}) {
    SupportPhase p = PhaseAt(plan, t);
    EXPECT_TRUE(p.double_support) << t;
    EXPECT_EQ(p.from, 3);
    EXPECT_EQ(p.to, 4);
    EXPECT_NEAR(p.t_begin_s, 2.3, 1e-12);
    EXPECT_TRUE(std::isinf(p.t_end_s));
    EXPECT_EQ(p.lambda, 0.0);
  }
}

TEST(PhaseAt, TwoFeetOnlyIsDoubleSupportForever) {
  FootstepPlan plan = HandBuiltPlan();
  plan.steps.resize(2);
  SupportPhase p = PhaseAt(plan, 5.0);
  EXPECT_TRUE(p.double_support);
  EXPECT_EQ(p.from, 0);
  EXPECT_EQ(p.to, 1);
  plan.steps.resize(1);
  EXPECT_THROW(PhaseAt(plan, 0.0), std::invalid_argument);
}

TEST(LastLandedStep, CountsImpacts) {
  const FootstepPlan plan = HandBuiltPlan();
  EXPECT_EQ(LastLandedStep(plan, -1.0), 1);
  EXPECT_EQ(LastLandedStep(plan, 0.99), 1);
  EXPECT_EQ(LastLandedStep(plan, 1.0), 2);
  EXPECT_EQ(LastLandedStep(plan, 1.7), 3);
  EXPECT_EQ(LastLandedStep(plan, 10.0), 4);
}

}  // namespace
}  // namespace steplab::walk
