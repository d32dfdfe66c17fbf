#include "dcm/dcm_reference.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_plans.h"

namespace steplab::dcm {
namespace {

constexpr double kOmega = 3.6165;  // sqrt(9.81 / 0.75)

double Impact(const walk::FootstepPlan& p, int j) { return p.steps[j].t_impact_s; }

// Every boundary between consecutive phases: position and velocity agree.
void ExpectC1(const DcmReference& ref) {
  for (int i = 1; i < ref.num_phases(); ++i) {
    const double t = ref.phase(i).t_begin_s;
    ASSERT_DOUBLE_EQ(ref.phase(i - 1).t_end_s, t) << "phases " << i - 1 << ", " << i;
    const DcmSample a = ref.EvaluatePhase(i - 1, t), b = ref.EvaluatePhase(i, t);
    EXPECT_LT((a.xi - b.xi).norm(), 1e-9) << "ξ jumps at phase " << i << " (t = " << t << ")";
    EXPECT_LT((a.xi_dot - b.xi_dot).norm(), 1e-9)
        << "ξ̇ jumps at phase " << i << " (t = " << t << ")";
    EXPECT_LT((a.vrp - b.vrp).norm(), 1e-9) << "VRP jumps at phase " << i;
  }
}

TEST(DcmReference, RejectsBadInput) {
  EXPECT_THROW(DcmReference(0.0), std::invalid_argument);
  EXPECT_THROW(DcmReference(std::nan("")), std::invalid_argument);
  DcmReference ref(kOmega);
  walk::FootstepPlan one;
  one.steps.resize(1);
  EXPECT_THROW(ref.Generate(one), std::invalid_argument);
  walk::FootstepPlan p = testing::StraightPlan(4);
  p.steps[3].t_impact_s = p.steps[2].t_impact_s;
  EXPECT_THROW(ref.Generate(p), std::invalid_argument);
  p = testing::StraightPlan(4);
  p.double_support_fraction = 0.5;
  EXPECT_THROW(ref.Generate(p), std::invalid_argument);
  EXPECT_THROW(ref.Evaluate(0.0), std::logic_error);
  p = testing::StraightPlan(4);
  EXPECT_THROW(ref.Regenerate(p, 2), std::logic_error);
  ref.Generate(p);
  EXPECT_THROW(ref.Regenerate(p, 0), std::invalid_argument);
  EXPECT_THROW(ref.Regenerate(p, p.size() - 1), std::invalid_argument);
}

TEST(DcmReference, PhasesFollowThePlanConvention) {
  const walk::FootstepPlan plan = testing::StraightPlan(6);
  DcmReference ref(kOmega);
  ref.Generate(plan);
  const int n = plan.size();
  // hold, initial DS, (N−2) SS, (N−3) DS, final DS, rest.
  ASSERT_EQ(ref.num_phases(), 2 * n - 1);
  for (double t = 0.0; t < Impact(plan, n - 1) + 1.0; t += 0.005) {
    const walk::SupportPhase s = walk::PhaseAt(plan, t);
    const DcmPhase& p = ref.phase(ref.PhaseIndexAt(t));
    if (!s.double_support) {
      ASSERT_EQ(p.kind, DcmPhase::Kind::kExponential) << "t = " << t;
      EXPECT_EQ(p.step, s.stance);
    } else {
      EXPECT_NE(p.kind, DcmPhase::Kind::kExponential) << "t = " << t;
    }
  }
}

TEST(DcmReference, IsC1AtEveryPhaseBoundaryOnRandomPlans) {
  std::mt19937 rng(7);
  DcmReference ref(kOmega);
  for (int trial = 0; trial < 50; ++trial) {
    const walk::FootstepPlan plan = testing::RandomPlan(rng, 1 + trial % 9);
    ref.Generate(plan);
    ExpectC1(ref);
    if (HasFailure()) return;
  }
}

TEST(DcmReference, MeetsItsEndOfStepValues) {
  std::mt19937 rng(11);
  DcmReference ref(kOmega);
  for (int trial = 0; trial < 20; ++trial) {
    const walk::FootstepPlan plan = testing::RandomPlan(rng, 2 + trial % 8);
    ref.Generate(plan);
    const int n = plan.size();
    // The last step's end-of-step DCM is its ZMP.
    EXPECT_LT((ref.xi_eos(n - 2) - plan.steps[n - 1].position).norm(), 1e-12);
    for (int j = 1; j <= n - 2; ++j) {
      // Step j's exponential reaches ξ_j^eos at impact j+1 ...
      EXPECT_LT((ref.ExponentialOf(j, Impact(plan, j + 1)).xi - ref.xi_eos(j)).norm(), 1e-12);
      // ... and starts from ξ_{j−1}^eos at impact j (seed Eq. 5).
      if (j >= 2) {
        const Eigen::Vector2d& r = plan.steps[j].position;
        const Eigen::Vector2d expected =
            r + std::exp(-kOmega * (Impact(plan, j + 1) - Impact(plan, j))) * (ref.xi_eos(j) - r);
        EXPECT_LT((ref.xi_eos(j - 1) - expected).norm(), 1e-12);
        EXPECT_LT((ref.ExponentialOf(j, Impact(plan, j)).xi - ref.xi_eos(j - 1)).norm(), 1e-12);
      }
      // In single support the reference is the exponential, its VRP the foot centre.
      const walk::SupportPhase ss = walk::PhaseAt(plan, 0.5 * (Impact(plan, j) + Impact(plan, j + 1)));
      ASSERT_FALSE(ss.double_support);
      const double t_mid = 0.5 * (ss.t_begin_s + ss.t_end_s);
      EXPECT_LT((ref.Evaluate(t_mid).vrp - plan.steps[j].position).norm(), 1e-12);
      EXPECT_LT((ref.Evaluate(t_mid).xi - ref.ExponentialOf(j, t_mid).xi).norm(), 1e-15);
    }
    // At rest on the last foot after the final double support, and before the start.
    const DcmSample end = ref.Evaluate(Impact(plan, n - 1) + 10.0);
    EXPECT_LT((end.xi - plan.steps[n - 1].position).norm(), 1e-15);
    EXPECT_EQ(end.xi_dot.norm(), 0.0);
    const DcmSample before = ref.Evaluate(Impact(plan, 0) - 1.0);
    EXPECT_LT((before.xi - 0.5 * (plan.steps[0].position + plan.steps[1].position)).norm(), 1e-15);
  }
}

TEST(DcmReference, VelocityIsTheDerivativeOfPosition) {
  const walk::FootstepPlan plan = testing::StraightPlan(5);
  DcmReference ref(kOmega);
  ref.Generate(plan);
  const double h = 1e-6;
  for (double t = 0.001; t < Impact(plan, plan.size() - 1) + 0.5; t += 0.0137) {
    const Eigen::Vector2d fd = (ref.Evaluate(t + h).xi - ref.Evaluate(t - h).xi) / (2 * h);
    EXPECT_LT((fd - ref.Evaluate(t).xi_dot).norm(), 1e-6) << "t = " << t;
  }
}

TEST(DcmReference, RegeneratesFromAStepWithAGivenEndOfStepDcm) {
  walk::FootstepPlan plan = testing::StraightPlan(7);
  DcmReference ref(kOmega);
  ref.Generate(plan);
  const Eigen::Vector2d kept = ref.xi_eos(2);
  // Step 4 moves and lands later; later steps follow; step 3 ends elsewhere.
  const int from = 3;
  for (int j = from + 1; j < plan.size(); ++j) {
    plan.steps[j].position += Eigen::Vector2d(0.05, -0.02);
    plan.steps[j].t_impact_s += 0.03;
  }
  const Eigen::Vector2d eos(0.7, 0.01);
  ref.Regenerate(plan, from, eos);
  ExpectC1(ref);
  EXPECT_EQ(ref.xi_eos(2), kept);  // the past is kept
  EXPECT_LT((ref.xi_eos(from) - eos).norm(), 1e-15);
  EXPECT_LT((ref.ExponentialOf(from, Impact(plan, from + 1)).xi - eos).norm(), 1e-12);
  // Later steps follow the recursion of the new plan.
  DcmReference fresh(kOmega);
  fresh.Generate(plan);
  for (int j = from + 1; j < plan.size(); ++j) {
    EXPECT_LT((ref.xi_eos(j) - fresh.xi_eos(j)).norm(), 1e-15) << j;
  }
  // Without an override the recursion applies from `from` on; a longer plan is fine.
  walk::Footstep extra = plan.steps.back();
  extra.position.x() += 0.17;
  extra.foot = walk::Other(extra.foot);
  extra.position.y() = -extra.position.y();
  extra.t_impact_s += 0.58;
  plan.steps.push_back(extra);
  ref.Regenerate(plan, from);
  ExpectC1(ref);
  fresh.Generate(plan);
  for (int j = from; j < plan.size(); ++j) EXPECT_LT((ref.xi_eos(j) - fresh.xi_eos(j)).norm(), 1e-15);
}

TEST(DcmReference, HandlesDegeneratePlans) {
  DcmReference ref(kOmega);
  // Two feet only: standing still at the start point.
  walk::FootstepPlan two = testing::StraightPlan(0);
  ref.Generate(two, Eigen::Vector2d(0.01, 0.02));
  EXPECT_EQ(ref.Evaluate(3.0).xi, Eigen::Vector2d(0.01, 0.02));
  // No double support (f = 0): still continuous in position.
  walk::FootstepPlan p = testing::StraightPlan(5, 0.17, 0.58, 0.2, 0.4, 0.0);
  ref.Generate(p);
  for (int i = 1; i < ref.num_phases(); ++i) {
    const double t = ref.phase(i).t_begin_s;
    if (i == 1) continue;  // hold → first step: the DCM jumps without an initial DS
    EXPECT_LT((ref.EvaluatePhase(i - 1, t).xi - ref.EvaluatePhase(i, t).xi).norm(), 1e-9) << i;
  }
}

}  // namespace
}  // namespace steplab::dcm
