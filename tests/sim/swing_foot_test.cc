// The swing-foot model: the time-optimal axis motion against walk/swing_reach.h
// closed forms, and what a footstep does at touch-down, alone and in the
// closed loop (physical and ideal plant).
#include "sim/swing_foot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "capture_point_controller.h"
#include "sim/simulation.h"
#include "walk/robot.h"
#include "walk/support_polygon.h"
#include "walk/swing_reach.h"

namespace steplab::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const walk::SwingLimits kLimits{3.0, 20.0};
constexpr double kH = 1e-3;

// Steps the axis from (0, v0) toward `target` until it is at rest there;
// checks the limits on the way and returns the arrival time.
double ArrivalTime(double target, double v0) {
  double x = 0.0, v = v0, t = 0.0;
  for (int i = 0; i < 100000 && !(x == target && v == 0.0); ++i) {
    const double v_before = v;
    TimeOptimalAxisStep(target, kH, kLimits, &x, &v);
    t += kH;
    EXPECT_LE(std::abs(v), kLimits.max_speed_mps + 1e-12);
    EXPECT_LE(std::abs(v - v_before), kLimits.max_acceleration_mps2 * kH + 1e-12);
  }
  return t;
}

TEST(TimeOptimalAxisStep, ArrivesAtRestAtTheTimeToRest) {
  for (double target : {0.3, -0.3, 0.9, 0.01}) {
    const double t = ArrivalTime(target, 0.0);
    const double t_star = walk::TimeToRest(target, 0.0, kLimits);
    EXPECT_GE(t, t_star - 1e-12) << target;  // within the sub-step of arrival
    EXPECT_LT(t - kH, t_star + 1e-9) << target;
  }
  // Moving away from the target first (brakes, turns back).
  const double t = ArrivalTime(0.1, -2.0);
  const double t_star = walk::TimeToRest(0.1, -2.0, kLimits);
  EXPECT_GE(t, t_star - 1e-12);
  EXPECT_LT(t - kH, t_star + 1e-9);
}

TEST(TimeOptimalAxisStep, NeverOvershootsAndHoldsWithoutChatter) {
  double x = 0.0, v = 0.0;
  for (int i = 0; i < 600; ++i) {
    const double x_before = x;
    TimeOptimalAxisStep(0.3, kH, kLimits, &x, &v);
    EXPECT_GE(x, x_before);
    EXPECT_LE(x, 0.3);
  }
  EXPECT_EQ(x, 0.3);  // arrived (0.245 s) and held exactly
  EXPECT_EQ(v, 0.0);
}

// Exact per step: one 10 ms step is ten 1 ms steps (a constant target).
TEST(TimeOptimalAxisStep, IsExactWhateverTheStep) {
  for (double v0 : {-2.5, 0.0, 1.0, 3.0}) {
    double x1 = 0.0, v1 = v0, x10 = 0.0, v10 = v0;
    for (int k = 0; k < 30; ++k) {
      TimeOptimalAxisStep(0.7, 0.01, kLimits, &x1, &v1);
      for (int i = 0; i < 10; ++i) TimeOptimalAxisStep(0.7, 0.001, kLimits, &x10, &v10);
      EXPECT_NEAR(x1, x10, 1e-12) << v0 << " " << k;
      EXPECT_NEAR(v1, v10, 1e-10) << v0 << " " << k;
    }
  }
}

// Two initial feet at x = 0; footstep 2 (right) at (x2, −0.1), footstep 3
// (left) at (x2, 0.1); steps of 0.6 s, 20 % double support: the single
// support of stance 1 is [0.62, 0.98] s, where foot 0 swings to footstep 2.
walk::FootstepPlan Walk(double x2, double stance_yaw_rad = 0.0) {
  walk::FootstepPlan plan;
  plan.double_support_fraction = 0.2;
  const double t[] = {0.0, 0.5, 1.1, 1.7};
  const Eigen::Vector2d p[] = {{0.0, -0.1}, {0.0, 0.1}, {x2, -0.1}, {x2, 0.1}};
  for (int j = 0; j < 4; ++j) {
    walk::Footstep s;
    s.foot = j % 2 == 0 ? walk::Foot::kRight : walk::Foot::kLeft;
    s.position = p[j];
    s.t_impact_s = t[j];
    plan.steps.push_back(s);
  }
  plan.steps[1].yaw_rad = stance_yaw_rad;
  return plan;
}

struct SwingRun {
  std::vector<LandedFootstep> landings;
  std::vector<std::pair<double, SwingFootState>> states;  // at each tick
};

// The model alone over [0, t_end) with 10 ms ticks.
SwingRun RunModel(const walk::FootstepPlan& plan, bool teleport, double t_end = 1.65) {
  SwingFootModel model(kLimits, plan.size());
  model.Reset(plan);
  SwingRun run;
  for (int k = 0; k * 0.01 < t_end; ++k) {
    const double t = k * 0.01;
    LandedFootstep l;
    if (model.Update(plan, t, teleport, &l)) run.landings.push_back(l);
    EXPECT_FALSE(model.Update(plan, t, teleport, &l));  // idempotent
    run.states.push_back({t, model.state()});
    model.Advance(plan, 0.01);
  }
  return run;
}

TEST(SwingFootModel, AReachableTargetIsReachedAtRest) {
  const SwingRun run = RunModel(Walk(0.3), false);
  ASSERT_EQ(run.landings.size(), 2u);  // footstep 2, then footstep 3 at 1.58 s
  const LandedFootstep& l = run.landings[0];
  EXPECT_EQ(l.index, 2);
  EXPECT_TRUE(l.reached);
  EXPECT_EQ(l.landed, Eigen::Vector2d(0.3, -0.1));
  EXPECT_EQ(l.foot, l.landed);
  EXPECT_NEAR(l.t_lift_off_s, 0.62, 0.01 + 1e-9);
  EXPECT_NEAR(l.t_touch_down_s, 0.98, 0.01 + 1e-9);
  EXPECT_NEAR(l.swing_duration_s, l.t_touch_down_s - l.t_lift_off_s, 1e-15);
  // Less the landing tolerance (swing_foot.h).
  EXPECT_NEAR(l.needed_speed_mps,
              walk::RestToRestPeakSpeed(0.3 - kReachedTolerance_m, l.swing_duration_s, 20.0),
              1e-15);
  // Lifts off at rest from footstep 0; at rest on the target before touch-down.
  const SwingFootState* first = nullptr;
  const SwingFootState* last = nullptr;
  for (const auto& [t, s] : run.states) {
    if (!s.active || s.target_step != 2) continue;
    if (first == nullptr) first = &s;
    last = &s;
  }
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->position, Eigen::Vector2d(0.0, -0.1));
  EXPECT_EQ(first->velocity, Eigen::Vector2d::Zero());
  EXPECT_EQ(last->position, Eigen::Vector2d(0.3, -0.1));
  EXPECT_EQ(last->velocity, Eigen::Vector2d::Zero());
  // No swing in double support.
  for (const auto& [t, s] : run.states) {
    if (t < 0.61 || (t > 0.99 && t < 1.21)) {
      EXPECT_FALSE(s.active) << t;
    }
  }
}

// 0.9 m in 0.36 s: from rest the foot accelerates to V, coasts and brakes
// for the target; braking starts at d/V and it would arrive at d/V + V/A =
// 0.45 s, so at touch-down it is still short by A(0.45 − T)²/2.
TEST(SwingFootModel, AnUnreachableTargetLandsShortInThePhysicalPlant) {
  const SwingRun run = RunModel(Walk(0.9), false);
  ASSERT_GE(run.landings.size(), 1u);
  const LandedFootstep& l = run.landings[0];
  const double V = 3.0, A = 20.0, T = l.swing_duration_s, total = 0.9 / V + V / A;
  ASSERT_GT(T, 0.9 / V);
  EXPECT_FALSE(l.reached);
  EXPECT_NEAR(l.foot.x(), 0.9 - 0.5 * A * (total - T) * (total - T), 1e-12);
  EXPECT_EQ(l.foot.y(), -0.1);
  EXPECT_EQ(l.landed, l.foot);
  EXPECT_EQ(l.commanded, Eigen::Vector2d(0.9, -0.1));
  EXPECT_NEAR(l.landing_error_m(), 0.9 - l.foot.x(), 1e-15);
  EXPECT_EQ(l.needed_speed_mps, kInf);  // A·T²/4 = 0.65 m < 0.9 m
}

TEST(SwingFootModel, TheIdealPlantLandsOnTheTargetButRecordsItUnreached) {
  const SwingRun physical = RunModel(Walk(0.9), false);
  const SwingRun ideal = RunModel(Walk(0.9), true);
  const LandedFootstep& l = ideal.landings[0];
  EXPECT_FALSE(l.reached);
  EXPECT_EQ(l.landed, l.commanded);
  EXPECT_EQ(l.foot, physical.landings[0].foot);
  EXPECT_GT(l.landing_error_m(), 0.05);
}

TEST(SwingFootModel, FollowsATargetThatMovesDuringTheSwing) {
  walk::FootstepPlan plan = Walk(0.3);
  SwingFootModel model(kLimits, plan.size());
  model.Reset(plan);
  LandedFootstep l;
  bool landed = false;
  for (int k = 0; k < 120 && !landed; ++k) {
    if (k == 75) plan.steps[2].position = {0.4, -0.05};  // adapted mid-swing
    landed = model.Update(plan, k * 0.01, false, &l);
    model.Advance(plan, 0.01);
  }
  ASSERT_TRUE(landed);
  EXPECT_TRUE(l.reached);
  EXPECT_EQ(l.landed, Eigen::Vector2d(0.4, -0.05));
}

// The needed speed is per axis of the stance frame: a diagonal step along a
// stance foot yawed 45° is one axis of that frame.
TEST(SwingFootModel, NeededSpeedIsMeasuredInTheStanceFrame) {
  const double d = 0.4;
  walk::FootstepPlan plan = Walk(0.0, M_PI / 4);
  plan.steps[2].position = plan.steps[0].position + d * Eigen::Vector2d(1, 1) / std::sqrt(2.0);
  const SwingRun run = RunModel(plan, false, 1.0);
  ASSERT_EQ(run.landings.size(), 1u);
  const LandedFootstep& l = run.landings[0];
  EXPECT_NEAR(l.needed_speed_mps,
              walk::RestToRestPeakSpeed(d - kReachedTolerance_m, l.swing_duration_s, 20.0), 1e-12);
  EXPECT_GT(l.needed_speed_mps,
            walk::RestToRestPeakSpeed(d / std::sqrt(2.0), l.swing_duration_s, 20.0) + 0.1);
  EXPECT_TRUE(l.reached);
}

// A single support that a controller ends on the tick it began (its timing
// moved within the tick) was no swing: the foot never left the ground, no
// footstep lands, and the foot lifts off when the single support begins again.
TEST(SwingFootModel, ASwingEndedOnItsFirstTickIsNoLanding) {
  const walk::FootstepPlan plan = Walk(0.3);
  SwingFootModel model(walk::SwingLimits{3.0, 20.0}, 8);
  model.Reset(plan);
  LandedFootstep landing;
  EXPECT_FALSE(model.Update(plan, 0.62, false, &landing));
  ASSERT_TRUE(model.state().active);  // lifted off at the single support's start
  walk::FootstepPlan moved = plan;
  moved.steps[2].t_impact_s = 0.6;  // now in the double support around impact 2
  EXPECT_FALSE(model.Update(moved, 0.62, false, &landing));
  EXPECT_FALSE(model.state().active);
  EXPECT_FALSE(model.HasLanded(2));
  EXPECT_FALSE(model.Update(plan, 0.63, false, &landing));  // single support again
  EXPECT_TRUE(model.state().active);
  EXPECT_EQ(model.state().target_step, 2);
  EXPECT_EQ(model.state().position, plan.steps[0].position);
}

TEST(SwingFootModel, RejectsBadLimits) {
  EXPECT_THROW(SwingFootModel({0.0, 20.0}, 4), std::invalid_argument);
  EXPECT_THROW(SwingFootModel({3.0, kInf}, 4), std::invalid_argument);
  EXPECT_THROW(SwingFootModel({3.0, std::nan("")}, 4), std::invalid_argument);
}

// The closed-loop tests are about the feet: a slow pendulum (h = 10 m,
// η ≈ 1/s, capture distance ≈ 1.5 m) keeps the crude capture-point law from
// falling on these long steps.
walk::RobotParams SlowRobot() {
  walk::RobotParams robot = walk::RobotPreset("hrp4_seed");
  robot.com_height_m = 10.0;
  return robot;
}

// The capture-point test controller, recording OnFootstepLanded and able to
// move footstep 2's touch-down to "now" once the swing is past t_now.
class LandingController : public testing::CapturePointController {
 public:
  explicit LandingController(walk::FootstepPlan plan, double touch_down_now_after_s = kInf)
      : CapturePointController(std::move(plan), SlowRobot().eta(), 3.0, 0.08, 0.08),
        now_after_s_(touch_down_now_after_s) {}
  void Step(const PlantState& state, ControlCommand* command, double* log_values) override {
    if (state.swing.active && state.swing.target_step == 2 && state.t_s >= now_after_s_ &&
        !moved_) {
      mutable_plan().steps[2].t_impact_s = state.t_s;
      foot_when_moved_ = state.swing.position;
      t_moved_ = state.t_s;
      moved_ = true;
    }
    CapturePointController::Step(state, command, log_values);
  }
  void OnFootstepLanded(int step, const Eigen::Vector2d& position) override {
    calls.push_back({step, position});
  }
  std::vector<std::pair<int, Eigen::Vector2d>> calls;
  Eigen::Vector2d foot_when_moved_ = Eigen::Vector2d::Zero();
  double t_moved_ = 0;

 private:
  double now_after_s_;
  bool moved_ = false;
};

SimulationResult RunLoop(const walk::FootstepPlan& plan, scenario::PlantMode mode,
                         LandingController& controller, int ticks) {
  SimulationConfig config;
  config.robot = SlowRobot();
  config.plant = mode;
  config.ticks = ticks;
  return Simulate(config, plan, controller);
}

TEST(SimulateSwing, PhysicalPlantLandsShortTellsTheControllerAndSupportsThere) {
  const walk::FootstepPlan plan = Walk(0.9);
  LandingController controller(plan);
  const SimulationResult r = RunLoop(plan, scenario::PlantMode::kPhysical, controller, 150);
  ASSERT_FALSE(r.verdict.fell) << r.verdict.detail;
  ASSERT_EQ(r.landings.size(), 1u);
  const LandedFootstep& l = r.landings[0];
  EXPECT_EQ(l.index, 2);
  EXPECT_FALSE(l.reached);
  EXPECT_LT(l.landed.x(), 0.85);
  ASSERT_EQ(controller.calls.size(), 1u);
  EXPECT_EQ(controller.calls[0].first, 2);
  EXPECT_EQ(controller.calls[0].second, l.landed);
  EXPECT_EQ(r.executed.steps[2].position, l.landed);
  EXPECT_EQ(r.nominal.steps[2].position, Eigen::Vector2d(0.9, -0.1));
  // The controller ignored the call (its plan keeps 0.9), yet on footstep 2
  // the ZMP violation is measured from where the foot landed.
  walk::Footstep landed_foot = plan.steps[2], planned_foot = plan.steps[2];
  landed_foot.position = l.landed;
  const walk::ConvexPolygon landed = walk::FootRectangle(landed_foot, 0.08, 0.08);
  const walk::ConvexPolygon planned = walk::FootRectangle(planned_foot, 0.08, 0.08);
  int checked = 0;
  double largest_difference = 0;
  for (int k = 0; k < r.log.rows(); ++k) {
    if (r.log.support(k) != 'R') continue;  // single support on footstep 2
    const Eigen::Vector2d cmd(r.log.value(k, SimulationLog::kZmpCmdX),
                              r.log.value(k, SimulationLog::kZmpCmdY));
    const double from_landed = std::max(0.0, walk::SignedDistance(landed, cmd));
    const double from_planned = std::max(0.0, walk::SignedDistance(planned, cmd));
    EXPECT_NEAR(r.log.value(k, SimulationLog::kZmpViolationM), from_landed, 1e-12);
    largest_difference = std::max(largest_difference, std::abs(from_landed - from_planned));
    ++checked;
  }
  EXPECT_GT(checked, 10);
  EXPECT_GT(largest_difference, 0.01);
  // Swing columns: the foot during single support, NaN otherwise.
  for (int k = 0; k < r.log.rows(); ++k) {
    const bool swinging = r.log.support(k) != 'D';
    EXPECT_EQ(std::isnan(r.log.value(k, SimulationLog::kSwingX)), !swinging) << k;
    EXPECT_EQ(std::isnan(r.log.value(k, SimulationLog::kSwingVy)), !swinging) << k;
  }
}

TEST(SimulateSwing, IdealPlantLandsOnTheTargetAndRecordsItUnreached) {
  const walk::FootstepPlan plan = Walk(0.9);
  LandingController controller(plan);
  const SimulationResult r = RunLoop(plan, scenario::PlantMode::kIdeal, controller, 150);
  ASSERT_EQ(r.landings.size(), 1u);
  EXPECT_FALSE(r.landings[0].reached);
  EXPECT_EQ(r.landings[0].landed, Eigen::Vector2d(0.9, -0.1));
  EXPECT_TRUE(controller.calls.empty());
  EXPECT_EQ(r.executed.steps[2].position, Eigen::Vector2d(0.9, -0.1));
  EXPECT_FALSE(r.verdict.reachable);
}

TEST(SimulateSwing, ATouchDownMovedToNowLandsWhereTheFootIs) {
  const walk::FootstepPlan plan = Walk(0.3);
  LandingController controller(plan, 0.8);
  const SimulationResult r = RunLoop(plan, scenario::PlantMode::kPhysical, controller, 100);
  ASSERT_GE(r.landings.size(), 1u);
  const LandedFootstep& l = r.landings[0];
  EXPECT_EQ(l.t_touch_down_s, controller.t_moved_);
  EXPECT_EQ(l.landed, controller.foot_when_moved_);
  EXPECT_GT(l.landed.x(), 0.05);        // under way (0.18 s of a 0.245 s motion) ...
  EXPECT_LT(l.landed.x(), 0.3 - 0.01);  // ... but not there
  EXPECT_FALSE(l.reached);
  ASSERT_EQ(controller.calls.size(), 1u);
  EXPECT_EQ(controller.calls[0].second, l.landed);
}

}  // namespace
}  // namespace steplab::sim
