// Reachable footsteps (ismpc/step_reach.h): the reach box of the first
// adaptable footstep from the measured swing foot and from rest at lift-off,
// the kinematic bounds of slot 0 as its intersection with the kinematic box
// (every formulation; the collapse when they do not overlap), the timing
// adaptation's earliest impact, and IsmpcController::OnFootstepLanded.
#include "ismpc/step_reach.h"

#include <gtest/gtest.h>

#include <utility>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ismpc/ismpc_controller.h"
#include "ismpc/ismpc_problem.h"
#include "ismpc/step_timing_adaptation.h"
#include "seed_tick.h"
#include "solvers/registry.h"
#include "walk/swing_reach.h"

namespace steplab::ismpc {
namespace {

using testing::SeedTick;
using testing::TimingSettings;

constexpr Formulation kAll[] = {Formulation::kCondensed, Formulation::kSparse,
                                Formulation::kOffset};

// The seed plan rotated by psi about the origin: the stance frame is not the
// world frame.
void Rotate(SeedTick* t, double psi) {
  const Eigen::Rotation2Dd R(psi);
  for (walk::Footstep& s : t->plan.steps) {
    s.position = R * s.position;
    s.yaw_rad += psi;
  }
}

Eigen::Matrix2d Rt(double yaw) { return Eigen::Rotation2Dd(yaw).toRotationMatrix().transpose(); }

constexpr double kSingleSupport = 1.3;  // single support of a foot of the seed walk

TEST(IsmpcStepReach, FromTheMeasuredSwingFootInSingleSupport) {
  SeedTick t(TailKind::kAnticipative, 1.6, 3.2);
  Rotate(&t, 0.4);
  t.At(kSingleSupport, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  const walk::SupportPhase phase = walk::PhaseAt(t.plan, kSingleSupport);
  ASSERT_FALSE(phase.double_support);
  const int j = t.layout.first_adaptable();
  ASSERT_EQ(j, phase.stance + 1);
  const double yaw = t.plan.steps[j - 1].yaw_rad;
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(yaw).toRotationMatrix();
  sim::SwingFootState swing;
  swing.active = true;
  swing.target_step = j;
  swing.position = t.plan.steps[j - 2].position + R * Eigen::Vector2d(0.05, 0.01);
  swing.velocity = R * Eigen::Vector2d(0.8, -0.1);
  const walk::SwingLimits limits = walk::SwingLimitsOf(t.robot);
  const StepReach r = FirstStepReach(t.layout, t.plan, swing, kSingleSupport, limits);
  ASSERT_TRUE(r.active);
  EXPECT_TRUE(r.measured);
  EXPECT_EQ(r.step, j);
  const double t_j = t.plan.steps[j].t_impact_s, t_prev = t.plan.steps[j - 1].t_impact_s;
  const double f = t.plan.double_support_fraction;
  const double touch_down = t_j - f * (t_j - t_prev);
  EXPECT_EQ(TouchDownTime(t.plan, j), touch_down);
  EXPECT_NEAR(r.tau_s, touch_down - kSingleSupport, 1e-12);
  ASSERT_GT(r.tau_s, 0.05);
  const walk::ReachBox box = walk::ReachAtRest(Rt(yaw) * swing.velocity, r.tau_s, limits);
  EXPECT_LT((r.lo_m - (Rt(yaw) * swing.position + box.lo_m)).norm(), 1e-12);
  EXPECT_LT((r.hi_m - (Rt(yaw) * swing.position + box.hi_m)).norm(), 1e-12);
  EXPECT_GT(box.hi_m.x(), -box.lo_m.x() + 0.01);  // moving forward: reaches further forward

  // Without the plant's swing foot (or one for another step): from rest at
  // lift-off over the single support.
  for (const int target : {-1, j}) {
    sim::SwingFootState other = swing;
    other.active = target == j ? false : true;
    other.target_step = target;
    const StepReach rest = FirstStepReach(t.layout, t.plan, other, kSingleSupport, limits);
    ASSERT_TRUE(rest.active);
    EXPECT_FALSE(rest.measured);
    EXPECT_NEAR(rest.tau_s, (1 - 2 * f) * (t_j - t_prev), 1e-12);
    const walk::ReachBox b = walk::ReachAtRest(Eigen::Vector2d::Zero(), rest.tau_s, limits);
    const Eigen::Vector2d lift_off = Rt(yaw) * t.plan.steps[j - 2].position;
    EXPECT_LT((rest.lo_m - (lift_off + b.lo_m)).norm(), 1e-12);
    EXPECT_LT((rest.hi_m - (lift_off + b.hi_m)).norm(), 1e-12);
  }
}

TEST(IsmpcStepReach, FromRestBeforeLiftOffInDoubleSupport) {
  SeedTick t(TailKind::kAnticipative, 1.6, 3.2);
  const double t_k = t.plan.steps[3].t_impact_s;  // double support onto foot 3
  t.At(t_k, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  ASSERT_TRUE(walk::PhaseAt(t.plan, t_k).double_support);
  ASSERT_EQ(t.layout.first_adaptable(), 4);
  const walk::SwingLimits limits = walk::SwingLimitsOf(t.robot);
  const StepReach r = FirstStepReach(t.layout, t.plan, sim::SwingFootState(), t_k, limits);
  ASSERT_TRUE(r.active);
  EXPECT_FALSE(r.measured);
  const double f = t.plan.double_support_fraction;
  EXPECT_NEAR(r.tau_s, (1 - 2 * f) * (t.plan.steps[4].t_impact_s - t.plan.steps[3].t_impact_s),
              1e-12);
  const walk::ReachBox b = walk::ReachAtRest(Eigen::Vector2d::Zero(), r.tau_s, limits);
  const Eigen::Vector2d lift_off = t.plan.steps[2].position;  // yaw 0
  EXPECT_LT((r.lo_m - (lift_off + b.lo_m)).norm(), 1e-12);
  EXPECT_LT((r.hi_m - (lift_off + b.hi_m)).norm(), 1e-12);
  // After the last impact there is no footstep to reach.
  t.At(t.plan.steps.back().t_impact_s + 0.5, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  EXPECT_FALSE(FirstStepReach(t.layout, t.plan, sim::SwingFootState(), 0, limits).active);
}

// Kinematic bounds (lower, upper) of a problem updated with the tick.
struct KinematicBounds {
  Eigen::VectorXd lo, hi;
};
KinematicBounds Bounds(Formulation f, const SeedTick& t) {
  IsmpcProblem qp(t.Config(f));
  qp.Update(t.Tick());
  const model::LinearConstraint& kin = std::as_const(qp).problem().linear_constraint("kinematic");
  return {kin.lower(), kin.upper()};
}

TEST(IsmpcStepReach, SlotZeroBoundsAreTheIntersectionWithTheKinematicBox) {
  SeedTick t(TailKind::kAnticipative, 1.6, 3.2);
  Rotate(&t, 0.4);
  t.At(kSingleSupport, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  const int F = t.layout.max_adaptable();
  for (const Formulation f : kAll) {
    t.reach = StepReach();
    const KinematicBounds paper = Bounds(f, t);
    const Eigen::Vector2d klo(paper.lo[0], paper.lo[1]), khi(paper.hi[0], paper.hi[1]);
    ASSERT_GT(khi.x() - klo.x(), 0.4);  // d_a,x = 0.5 m
    StepReach& r = t.reach;
    r.active = true;
    r.step = t.layout.first_adaptable();
    // x: cuts the box from below; y: from above.
    r.lo_m = {klo.x() + 0.1, klo.y() - 1.0};
    r.hi_m = {khi.x() + 1.0, khi.y() - 0.01};
    const KinematicBounds cut = Bounds(f, t);
    EXPECT_EQ(cut.lo[0], klo.x() + 0.1) << ToString(f);
    EXPECT_EQ(cut.hi[0], khi.x()) << ToString(f);
    EXPECT_EQ(cut.lo[1], klo.y()) << ToString(f);
    EXPECT_EQ(cut.hi[1], khi.y() - 0.01) << ToString(f);
    for (int row = 2; row < 2 * F; ++row) {  // the other slots are the paper's
      EXPECT_EQ(cut.lo[row], paper.lo[row]) << ToString(f) << " row " << row;
      EXPECT_EQ(cut.hi[row], paper.hi[row]) << ToString(f) << " row " << row;
    }
    // No overlap: the reachable point nearest the kinematic box.
    r.lo_m = {khi.x() + 0.02, klo.y() - 0.05};
    r.hi_m = {khi.x() + 0.05, klo.y() - 0.03};
    const KinematicBounds collapsed = Bounds(f, t);
    EXPECT_EQ(collapsed.lo[0], khi.x() + 0.02) << ToString(f);
    EXPECT_EQ(collapsed.hi[0], khi.x() + 0.02) << ToString(f);
    EXPECT_EQ(collapsed.lo[1], klo.y() - 0.03) << ToString(f);
    EXPECT_EQ(collapsed.hi[1], klo.y() - 0.03) << ToString(f);
    // A reach box of another footstep (a stale one) is not applied.
    r.step = t.layout.first_adaptable() + 1;
    const KinematicBounds stale = Bounds(f, t);
    EXPECT_EQ(stale.lo, paper.lo) << ToString(f);
    EXPECT_EQ(stale.hi, paper.hi) << ToString(f);
  }
  // FirstStepReach's box, as the controller passes it: the intersection.
  sim::SwingFootState swing;
  swing.active = true;
  swing.target_step = t.layout.first_adaptable();
  swing.position = t.plan.steps[swing.target_step - 2].position;
  swing.velocity = Eigen::Rotation2Dd(0.4) * Eigen::Vector2d(1.5, 0.0);
  t.reach = FirstStepReach(t.layout, t.plan, swing, kSingleSupport, walk::SwingLimitsOf(t.robot));
  ASSERT_TRUE(t.reach.measured);
  const KinematicBounds with = Bounds(Formulation::kOffset, t);
  const StepReach reach = t.reach;
  t.reach = StepReach();
  const KinematicBounds without = Bounds(Formulation::kOffset, t);
  int cut = 0;
  for (int axis = 0; axis < 2; ++axis) {
    ASSERT_LE(reach.lo_m[axis], without.hi[axis]);  // overlapping here
    ASSERT_GE(reach.hi_m[axis], without.lo[axis]);
    EXPECT_EQ(with.lo[axis], std::max(without.lo[axis], reach.lo_m[axis])) << axis;
    EXPECT_EQ(with.hi[axis], std::min(without.hi[axis], reach.hi_m[axis])) << axis;
    cut += with.lo[axis] != without.lo[axis] || with.hi[axis] != without.hi[axis];
  }
  EXPECT_GE(cut, 1);  // the reach limits this step
}

// The earliest impact leaves the swing foot exactly τ_reach to the target:
// measured, t_td(t_j) = t_k + TimeToRest(Rᵀ(p_j − p_sw), Rᵀv_sw); from rest,
// the single support lasts TimeToRest(Rᵀ(p_j − p_{j−2}), 0).
TEST(IsmpcStepReach, EarliestReachableImpactFollowsTheDoubleSupportConvention) {
  SeedTick t(TailKind::kAnticipative, 1.6, 3.2);
  Rotate(&t, -0.3);
  const int j = walk::PhaseAt(t.plan, kSingleSupport).stance + 1;
  const double yaw = t.plan.steps[j - 1].yaw_rad, f = t.plan.double_support_fraction;
  const walk::SwingLimits limits = walk::SwingLimitsOf(t.robot);
  sim::SwingFootState swing;
  swing.active = true;
  swing.target_step = j;
  swing.position = t.plan.steps[j - 2].position + Eigen::Vector2d(0.1, 0.02);
  swing.velocity = Eigen::Vector2d(0.5, 0.3);
  const double tau = walk::TimeToRest(Rt(yaw) * (t.plan.steps[j].position - swing.position),
                                      Rt(yaw) * swing.velocity, limits);
  ASSERT_GT(tau, 0.05);
  walk::FootstepPlan moved = t.plan;
  moved.steps[j].t_impact_s = EarliestReachableImpact(t.plan, j, swing, kSingleSupport, limits);
  EXPECT_NEAR(TouchDownTime(moved, j), kSingleSupport + tau, 1e-12);
  swing.active = false;
  const double rest =
      walk::TimeToRest(Rt(yaw) * (t.plan.steps[j].position - t.plan.steps[j - 2].position),
                       Eigen::Vector2d::Zero(), limits);
  const double from_rest = EarliestReachableImpact(t.plan, j, swing, kSingleSupport, limits);
  EXPECT_NEAR((1 - 2 * f) * (from_rest - t.plan.steps[j - 1].t_impact_s), rest, 1e-12);
  EXPECT_EQ(EarliestReachableImpact(t.plan, 1, swing, 0, limits),
            -std::numeric_limits<double>::infinity());
}

// A forward push asks for a much shorter step; the swing foot's reach keeps
// it no shorter than the foot needs, or stops the change altogether.
TEST(IsmpcStepReach, TimingAdaptationRespectsTheTimeToReach) {
  SeedTick t(TailKind::kAnticipative, 1.6, 3.2);
  const double t_k = kSingleSupport;
  const int j = walk::PhaseAt(t.plan, t_k).stance, next = j + 1;
  const Eigen::Vector2d foot = t.plan.steps[j].position;
  t.At(t_k, foot, foot);
  const FeasibilityRegion r = t.Region();
  const Eigen::Vector2d xu(r.max.x() + 0.5, 0.5 * (r.min.y() + r.max.y()));  // hopeless
  t.At(t_k, foot, xu);
  const TimingDecision free = DecideStepTiming(TimingSettings(t), t.plan, t_k, xu, t.Region());
  ASSERT_TRUE(free.change);
  EXPECT_FALSE(free.reach_limited);
  const double t_next = t.plan.steps[next].t_impact_s;
  // The swing foot 5 cm short of the target, at rest: it needs τ_reach.
  sim::SwingFootState swing;
  swing.active = true;
  swing.target_step = next;
  swing.position = t.plan.steps[next].position - Eigen::Vector2d(0.05, 0.0);
  const walk::SwingLimits limits = walk::SwingLimitsOf(t.robot);
  const double earliest = EarliestReachableImpact(t.plan, next, swing, t_k, limits);
  ASSERT_GT(earliest, free.new_impact_s + 0.01);
  ASSERT_LT(earliest, t_next - 0.01);
  const TimingDecision limited =
      DecideStepTiming(TimingSettings(t), t.plan, t_k, xu, t.Region(), earliest);
  ASSERT_TRUE(limited.change);
  EXPECT_TRUE(limited.reach_limited);
  EXPECT_EQ(limited.new_impact_s, earliest);
  walk::FootstepPlan applied = t.plan;
  ApplyStepTiming(limited, &applied);
  EXPECT_GE(TouchDownTime(applied, next) - t_k + 1e-12,
            walk::TimeToRest(t.plan.steps[next].position - swing.position, Eigen::Vector2d::Zero(),
                             limits));
  // Far away: the step cannot be shortened at all.
  swing.position = t.plan.steps[next].position - Eigen::Vector2d(0.6, 0.0);
  const double late = EarliestReachableImpact(t.plan, next, swing, t_k, limits);
  ASSERT_GT(late, t_next);
  EXPECT_FALSE(DecideStepTiming(TimingSettings(t), t.plan, t_k, xu, t.Region(), late).change);
}

sim::PlantState StandingOn(const Eigen::Vector2d& foot, double t_s) {
  sim::PlantState s;
  s.t_s = t_s;
  s.com = s.zmp = s.dcm = foot;
  return s;
}

// OnFootstepLanded writes the landed position into plan(): the next tick's
// kinematic rows are centred on it, and the reach from rest starts there.
// The QP is in the support foot's frame (yaw 0 here: world = local + origin),
// which moves with the landed stance foot.
TEST(IsmpcStepReach, OnFootstepLandedMovesThePlan) {
  const walk::FootstepPlan nominal = testing::SeedPlan();
  const walk::RobotParams robot = walk::RobotPreset("hrp4_seed");
  IsmpcSettings settings;
  settings.solver = "sparse";
  IsmpcController c(settings, robot, nominal, solvers::MakeSolver("sparse", {}));
  const double t_k = kSingleSupport;
  const int stance = walk::PhaseAt(nominal, t_k).stance;
  sim::ControlCommand command;
  const sim::PlantState state = StandingOn(nominal.steps[stance].position, t_k);
  c.Step(state, &command, nullptr);
  ASSERT_EQ(c.layout().first_adaptable(), stance + 1);
  const model::LinearConstraint& kin =
      std::as_const(c).qp().problem().linear_constraint("kinematic");
  const Eigen::VectorXd lo = kin.lower(), hi = kin.upper();
  const StepReach before = c.reach();
  const Eigen::Vector2d origin_before = c.frame().origin_m;
  EXPECT_EQ(origin_before, nominal.steps[stance].position);
  ASSERT_TRUE(before.active);
  EXPECT_FALSE(before.measured);

  const Eigen::Vector2d moved_stance(0.015, -0.01), moved_lift_off(-0.02, 0.005);
  c.OnFootstepLanded(stance, nominal.steps[stance].position + moved_stance);
  c.OnFootstepLanded(stance - 1, nominal.steps[stance - 1].position + moved_lift_off);
  EXPECT_EQ(c.plan().steps[stance].position, nominal.steps[stance].position + moved_stance);
  EXPECT_EQ(c.plan().steps[stance - 1].position,
            nominal.steps[stance - 1].position + moved_lift_off);
  c.Step(state, &command, nullptr);
  const StepReach after = c.reach();
  const Eigen::Vector2d origin_after = c.frame().origin_m;
  EXPECT_LT((origin_after - origin_before - moved_stance).norm(), 1e-15);
  const Eigen::Vector2d frame_moved = origin_after - origin_before;  // yaw 0
  EXPECT_LT((after.lo_m + frame_moved - before.lo_m - moved_lift_off).norm(), 1e-12);
  EXPECT_LT((after.hi_m + frame_moved - before.hi_m - moved_lift_off).norm(), 1e-12);
  // Slot 0's kinematic box is centred on the landed stance foot (the reach
  // from rest over a whole single support does not cut it here).
  for (int axis = 0; axis < 2; ++axis) {
    ASSERT_LT(after.lo_m[axis], kin.lower()[axis]) << axis;
    ASSERT_GT(after.hi_m[axis], kin.upper()[axis]) << axis;
    EXPECT_NEAR(kin.lower()[axis] + frame_moved[axis] - lo[axis], moved_stance[axis], 1e-12)
        << axis;
    EXPECT_NEAR(kin.upper()[axis] + frame_moved[axis] - hi[axis], moved_stance[axis], 1e-12)
        << axis;
  }
  EXPECT_THROW(c.OnFootstepLanded(nominal.size(), Eigen::Vector2d::Zero()), std::out_of_range);
  EXPECT_THROW(c.OnFootstepLanded(-1, Eigen::Vector2d::Zero()), std::out_of_range);
}

// The controller passes the plant's swing foot to the QP (swing_reach on),
// and nothing with swing_reach off (the paper's QP).
TEST(IsmpcStepReach, ControllerUsesTheMeasuredSwingFootOnlyWhenOn) {
  const walk::FootstepPlan nominal = testing::SeedPlan();
  const walk::RobotParams robot = walk::RobotPreset("hrp4_seed");
  const double t_k = kSingleSupport;
  const int stance = walk::PhaseAt(nominal, t_k).stance;
  sim::PlantState state = StandingOn(nominal.steps[stance].position, t_k);
  state.swing.active = true;
  state.swing.target_step = stance + 1;
  state.swing.position = nominal.steps[stance - 1].position + Eigen::Vector2d(0.1, 0.0);
  state.swing.velocity = {1.0, 0.0};
  for (const bool on : {true, false}) {
    IsmpcSettings settings;
    settings.solver = "sparse";
    settings.swing_reach = on;
    IsmpcController c(settings, robot, nominal, solvers::MakeSolver("sparse", {}));
    sim::ControlCommand command;
    c.Step(state, &command, nullptr);
    EXPECT_EQ(c.reach().active, on);
    if (!on) continue;
    EXPECT_TRUE(c.reach().measured);
    // In the tick's support frame, from the swing foot expressed there.
    const StepReach expected = FirstStepReach(c.layout(), c.local_plan(), c.local_state().swing,
                                              t_k, walk::SwingLimitsOf(robot));
    EXPECT_EQ(c.local_state().swing.position, c.frame().PointToLocal(state.swing.position));
    EXPECT_EQ(c.reach().lo_m, expected.lo_m);
    EXPECT_EQ(c.reach().hi_m, expected.hi_m);
  }
}

}  // namespace
}  // namespace steplab::ismpc
