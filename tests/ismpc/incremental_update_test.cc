// IsmpcProblem::Update writes in place only the entries that can have
// changed since its last call, and HorizonLayout::Update finds each phase
// once for many samples (ismpc_problem.h, horizon.h). Both must give exactly
// what a from-scratch computation gives: the lowered QP of a problem that
// saw many other ticks before equals, bit for bit, the one of a fresh problem
// updated once with the same tick, in every formulation, for straight,
// rotated and turning plans, with adapted footsteps, a shortened step, a
// changing swing foot (slot 0's reach, step_reach.h) and ticks out of order;
// every layout sample equals SupportAt at its time.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "ismpc/horizon.h"
#include "ismpc/ismpc_problem.h"
#include "ismpc/step_reach.h"
#include "model/problem.h"
#include "seed_tick.h"
#include "walk/swing_reach.h"

namespace steplab::ismpc {
namespace {

using testing::SeedTick;

// 0: the seed plan; 1: rotated by 0.7 rad about the origin; 2: feet turned
// by ±0.2 rad (the box yaw changes across every double support).
walk::FootstepPlan Variant(walk::FootstepPlan plan, int variant) {
  if (variant == 1) {
    const Eigen::Rotation2Dd R(0.7);
    for (walk::Footstep& s : plan.steps) {
      s.position = R * s.position;
      s.yaw_rad += 0.7;
    }
  } else if (variant == 2) {
    for (int j = 0; j < plan.size(); ++j) plan.steps[j].yaw_rad += (j % 2 == 0 ? 0.2 : -0.2);
  }
  return plan;
}

// The tick's plan: footsteps moved as the solver would adapt them and, late
// in the walk, the later steps 50 ms earlier (step timing adaptation).
void SetTick(SeedTick* t, const walk::FootstepPlan& base, int tick) {
  t->plan = base;
  for (int j = 2; j < t->plan.size(); ++j) {
    t->plan.steps[j].position +=
        Eigen::Vector2d(0.01 * std::sin(0.1 * tick + j), 0.005 * std::cos(0.07 * tick));
    if (tick > 300 && j >= 6) t->plan.steps[j].t_impact_s -= 0.05;
  }
  const double t_k = 0.01 * tick;
  t->At(t_k, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  const Eigen::Vector2d zmp = SupportCentre(t->plan, t->layout.sample(0)) +
                              Eigen::Vector2d(0.01 * std::sin(0.2 * tick), 0.0);
  t->At(t_k, zmp, zmp + Eigen::Vector2d(0.03 * std::sin(0.05 * tick), 0.01));
  // The swing foot: measured in most single supports (moving), absent in
  // some (from rest at lift-off), in double support none; every fifth tick
  // swing_reach is off.
  sim::SwingFootState swing;
  const int j = t->layout.first_adaptable();
  if (!t->layout.sample(0).double_support && tick % 3 != 0 && j >= 2 && j < t->plan.size()) {
    swing.active = true;
    swing.target_step = j;
    swing.position = t->plan.steps[j - 2].position +
                     Eigen::Vector2d(0.2 * std::sin(0.03 * tick) + 0.1, 0.01 * std::cos(tick));
    swing.velocity = Eigen::Vector2d(1.5 * std::cos(0.11 * tick), 0.2 * std::sin(0.3 * tick));
  }
  t->reach = tick % 5 == 0
                 ? StepReach()
                 : FirstStepReach(t->layout, t->plan, swing, t_k, walk::SwingLimitsOf(t->robot));
}

// Exact equality of two value arrays (−0 equals +0).
bool Same(const double* a, const double* b, long n) {
  for (long i = 0; i < n; ++i)
    if (!(a[i] == b[i])) return false;
  return true;
}

void ExpectSameQp(model::Problem& kept, model::Problem& fresh, const std::string& what) {
  const model::QpData& a = kept.LowerToQp();
  const model::QpData& b = fresh.LowerToQp();
  ASSERT_EQ(a.P.nonZeros(), b.P.nonZeros()) << what;
  ASSERT_EQ(a.A.nonZeros(), b.A.nonZeros()) << what;
  EXPECT_TRUE(Same(a.P.valuePtr(), b.P.valuePtr(), a.P.nonZeros())) << what << ": P";
  EXPECT_TRUE(Same(a.A.valuePtr(), b.A.valuePtr(), a.A.nonZeros())) << what << ": A";
  EXPECT_TRUE(Same(a.q.data(), b.q.data(), a.q.size())) << what << ": q";
  EXPECT_EQ(a.r, b.r) << what << ": r";
  EXPECT_TRUE(Same(a.l.data(), b.l.data(), a.l.size())) << what << ": l";
  EXPECT_TRUE(Same(a.u.data(), b.u.data(), a.u.size())) << what << ": u";
}

// Forward through the walk, then back and forth (the slots, the moving
// samples and the rotations of the last tick differ most from the next's).
std::vector<int> TickOrder() {
  std::vector<int> ticks;
  for (int tick = 0; tick < 640; tick += 23) ticks.push_back(tick);
  for (int tick = 600; tick > 0; tick -= 61) ticks.push_back(tick);
  ticks.push_back(333);
  ticks.push_back(334);
  return ticks;
}

TEST(IsmpcIncrementalUpdate, KeptProblemEqualsAFreshOneEveryTick) {
  for (const Formulation f :
       {Formulation::kCondensed, Formulation::kSparse, Formulation::kOffset}) {
    for (int variant = 0; variant < 3; ++variant) {
      SeedTick t(TailKind::kAnticipative, 1.0, 3.2);
      const walk::FootstepPlan base = Variant(t.plan, variant);
      IsmpcProblem kept(t.Config(f));
      int measured = 0, from_rest = 0;
      for (const int tick : TickOrder()) {
        SetTick(&t, base, tick);
        measured += t.reach.active && t.reach.measured;
        from_rest += t.reach.active && !t.reach.measured;
        const IsmpcTick data = t.Tick();
        kept.Update(data);
        IsmpcProblem fresh(t.Config(f));
        fresh.Update(data);
        ExpectSameQp(kept.problem(), fresh.problem(),
                     std::string(ToString(f)) + " plan " + std::to_string(variant) + " tick " +
                         std::to_string(tick));
      }
      EXPECT_GT(measured, 5);
      EXPECT_GT(from_rest, 5);
    }
  }
}

TEST(IsmpcIncrementalUpdate, LayoutSamplesEqualSupportAt) {
  const walk::RobotParams robot = walk::RobotPreset("hrp4_seed");
  for (int variant = 0; variant < 3; ++variant) {
    SeedTick t(TailKind::kAnticipative, 1.6, 3.2);
    const walk::FootstepPlan base = Variant(t.plan, variant);
    int widened = 0, double_support = 0;
    for (int tick = 0; tick < 700; tick += 7) {
      SetTick(&t, base, tick);
      for (int i = 0; i <= t.P; ++i) {
        const SampleSupport& s = t.layout.sample(i);
        const SampleSupport e =
            SupportAt(t.plan, 0.01 * tick + i * t.delta, t.delta, robot.d_zx_m, robot.d_zy_m);
        const std::string what =
            "plan " + std::to_string(variant) + " tick " + std::to_string(tick) + " i " +
            std::to_string(i);
        ASSERT_EQ(s.foot_a, e.foot_a) << what;
        ASSERT_EQ(s.foot_b, e.foot_b) << what;
        ASSERT_EQ(s.double_support, e.double_support) << what;
        ASSERT_EQ(s.interior, e.interior) << what;
        double_support += s.double_support;
        if (s.half_extent != e.half_extent) {  // the both-feet-data box (horizon.h)
          ++widened;
          EXPECT_TRUE(i >= 1 && s.interior && s.foot_b <= t.layout.last_fixed()) << what;
          EXPECT_EQ(s.weight_a, 0.5) << what;
          EXPECT_EQ(s.weight_b, 0.5) << what;
          EXPECT_EQ(s.yaw_rad, t.plan.steps[s.foot_a].yaw_rad) << what;
          continue;
        }
        EXPECT_EQ(s.weight_a, e.weight_a) << what;
        EXPECT_EQ(s.weight_b, e.weight_b) << what;
        EXPECT_EQ(s.yaw_rad, e.yaw_rad) << what;
      }
    }
    EXPECT_GT(double_support, 1000) << variant;
    if (variant != 2) {
      EXPECT_GT(widened, 0) << variant;  // same-yaw feet only
    }
  }
}

}  // namespace
}  // namespace steplab::ismpc
