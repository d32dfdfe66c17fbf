#include "sim/verdict.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "walk/robot.h"

namespace steplab::sim {
namespace {

const walk::RobotParams kSeed = walk::RobotPreset("hrp4_seed");
constexpr double kNoFall = std::numeric_limits<double>::quiet_NaN();

TEST(CaptureDistance, SeedNumbers) {
  // ℓ_max = ‖(0.25, 0.225)‖, q = e^{−ηT_min}.
  const double reach = std::hypot(0.25, 0.225);
  EXPECT_NEAR(MaxStepReach(kSeed), reach, 1e-15);
  const double q = std::exp(-kSeed.eta() * 0.2);
  EXPECT_NEAR(CaptureDistance(kSeed, 1), reach * q, 1e-15);
  EXPECT_NEAR(CaptureDistance(kSeed, 2), reach * (q + q * q), 1e-15);
  EXPECT_NEAR(CaptureDistance(kSeed, 0), reach * q / (1 - q), 1e-15);
  EXPECT_NEAR(CaptureDistance(kSeed, 0), 0.3166, 5e-4);
  EXPECT_LT(CaptureDistance(kSeed, 3), CaptureDistance(kSeed, 0));
}

walk::FootstepPlan TwoFeet(double t_last) {
  walk::FootstepPlan plan;
  walk::Footstep a, b;
  a.position = {0.0, -0.1};
  b.position = {0.0, 0.1};
  b.foot = walk::Foot::kLeft;
  a.foot = walk::Foot::kRight;
  b.t_impact_s = t_last;
  plan.steps = {a, b};
  return plan;
}

// A log with a DCM and CoM velocity per row, 0.1 s apart.
SimulationLog MakeLog(const std::vector<Eigen::Vector4d>& rows) {
  SimulationLog log(static_cast<int>(rows.size()), {});
  for (size_t i = 0; i < rows.size(); ++i) {
    double* r = log.AppendRow('D', "", "", false);
    r[SimulationLog::kT] = 0.1 * i;
    r[SimulationLog::kDcmX] = rows[i](0);
    r[SimulationLog::kDcmY] = rows[i](1);
    r[SimulationLog::kComdotX] = rows[i](2);
    r[SimulationLog::kComdotY] = rows[i](3);
  }
  return log;
}

TEST(RecoveryJudge, FallsBeyondTheCaptureDistance) {
  const RecoveryJudge judge(kSeed, scenario::VerdictSpec{});
  walk::Footstep s;
  const walk::ConvexPolygon foot = walk::FootRectangle(s, 0.08, 0.08);
  const double d = judge.capture_distance_m();
  EXPECT_FALSE(judge.Falls({0.04 + d - 1e-6, 0.0}, foot));
  EXPECT_TRUE(judge.Falls({0.04 + d + 1e-6, 0.0}, foot));
  EXPECT_TRUE(judge.Falls({NAN, 0.0}, foot));
}

// A non-finite state is a fall, never a recovery, in the log or at the end.
TEST(RecoveryJudge, ANonFiniteStateIsAFall) {
  const RecoveryJudge judge(kSeed, scenario::VerdictSpec{});
  std::vector<Eigen::Vector4d> rows(30, Eigen::Vector4d::Zero());
  const Verdict clean = judge.Judge(MakeLog(rows), TwoFeet(1.0), kNoFall);
  ASSERT_TRUE(clean.recovered) << clean.detail;
  rows[5](2) = std::numeric_limits<double>::infinity();  // CoM velocity before settling
  const Verdict v = judge.Judge(MakeLog(rows), TwoFeet(1.0), kNoFall);
  EXPECT_TRUE(v.fell) << v.detail;
  EXPECT_FALSE(v.recovered);
  EXPECT_NEAR(v.t_fell_s, 0.5, 1e-12);
  // Clean rows, a NaN DCM after the last tick.
  rows[5](2) = 0.0;
  EndState end;
  end.t_s = 3.0;
  end.dcm = {std::nan(""), 0.0};
  const Verdict at_end = judge.Judge(MakeLog(rows), TwoFeet(1.0), kNoFall, {}, &end);
  EXPECT_TRUE(at_end.fell) << at_end.detail;
  EXPECT_FALSE(at_end.recovered);
  EXPECT_DOUBLE_EQ(at_end.t_fell_s, 3.0);
}

// The end state is judged: a DCM off the final feet, or a CoM still moving,
// after the last tick is no recovery even when every logged tick was fine.
TEST(RecoveryJudge, TheStateAfterTheLastTickIsJudged) {
  const RecoveryJudge judge(kSeed, scenario::VerdictSpec{});
  const std::vector<Eigen::Vector4d> rows(30, Eigen::Vector4d::Zero());
  EndState end;
  end.t_s = 3.0;
  EXPECT_TRUE(judge.Judge(MakeLog(rows), TwoFeet(1.0), kNoFall, {}, &end).recovered);
  end.dcm = {0.1, 0.0};  // 6 cm ahead of the 4 cm half foot
  const Verdict off = judge.Judge(MakeLog(rows), TwoFeet(1.0), kNoFall, {}, &end);
  EXPECT_FALSE(off.recovered);
  EXPECT_NE(off.detail.find("at the end of the run"), std::string::npos) << off.detail;
  end.dcm = {0.0, 0.0};
  end.com_velocity = {0.2, 0.0};
  EXPECT_FALSE(judge.Judge(MakeLog(rows), TwoFeet(1.0), kNoFall, {}, &end).recovered);
  // A run whose last logged tick is before the settling time but whose end is
  // after it is judged (the run lasts until the end of its last tick).
  const std::vector<Eigen::Vector4d> short_rows(20, Eigen::Vector4d::Zero());  // t ≤ 1.9 s
  end.com_velocity = {0.0, 0.0};
  end.t_s = 2.0;
  EXPECT_TRUE(judge.Judge(MakeLog(short_rows), TwoFeet(1.0), kNoFall, {}, &end).recovered);
}

TEST(RecoveryJudge, RecoveredWhenSettledInsideAndAtRest) {
  const RecoveryJudge judge(kSeed, scenario::VerdictSpec{});  // settle 1.0 s, 0.05 m/s
  // 21 rows: t = 0 .. 2.0 s; last impact at 0.5 s → judged from 1.5 s.
  std::vector<Eigen::Vector4d> rows(21, Eigen::Vector4d(0.0, 0.0, 0.01, 0.0));
  rows[3] = {0.5, 0.0, 0.3, 0.0};  // outside before the settling time: does not matter
  const Verdict v = judge.Judge(MakeLog(rows), TwoFeet(0.5), kNoFall);
  EXPECT_TRUE(v.recovered) << v.detail;
  EXPECT_FALSE(v.fell);
}

TEST(RecoveryJudge, NotRecoveredWhenTheDcmLeavesTheFinalPolygonLate) {
  const RecoveryJudge judge(kSeed, scenario::VerdictSpec{});
  std::vector<Eigen::Vector4d> rows(21, Eigen::Vector4d(0.0, 0.0, 0.0, 0.0));
  rows[17] = {0.0, 0.15, 0.0, 0.0};  // y beyond the left foot's edge (0.14)
  const Verdict v = judge.Judge(MakeLog(rows), TwoFeet(0.5), kNoFall);
  EXPECT_FALSE(v.recovered);
  EXPECT_FALSE(v.fell);
  EXPECT_NE(v.detail.find("outside the final support polygon"), std::string::npos);
}

TEST(RecoveryJudge, NotRecoveredWhileTheComStillMoves) {
  const RecoveryJudge judge(kSeed, scenario::VerdictSpec{});
  std::vector<Eigen::Vector4d> rows(21, Eigen::Vector4d(0.0, 0.0, 0.0, 0.0));
  rows[20] = {0.0, 0.0, 0.04, 0.04};  // 0.057 m/s > 0.05
  EXPECT_FALSE(judge.Judge(MakeLog(rows), TwoFeet(0.5), kNoFall).recovered);
}

TEST(RecoveryJudge, UndecidedWhenTheRunIsTooShort) {
  const RecoveryJudge judge(kSeed, scenario::VerdictSpec{});
  std::vector<Eigen::Vector4d> rows(21, Eigen::Vector4d(0.0, 0.0, 0.0, 0.0));
  const Verdict v = judge.Judge(MakeLog(rows), TwoFeet(1.5), kNoFall);  // needs t ≥ 2.5
  EXPECT_FALSE(v.recovered);
  EXPECT_FALSE(v.fell);
  EXPECT_NE(v.detail.find("undecided"), std::string::npos);
}

TEST(RecoveryJudge, FellIsReportedWithItsTime) {
  const RecoveryJudge judge(kSeed, scenario::VerdictSpec{});
  std::vector<Eigen::Vector4d> rows(5, Eigen::Vector4d::Zero());
  const Verdict v = judge.Judge(MakeLog(rows), TwoFeet(0.5), 0.3);
  EXPECT_TRUE(v.fell);
  EXPECT_FALSE(v.recovered);
  EXPECT_DOUBLE_EQ(v.t_fell_s, 0.3);
}

// The criteria side by side on a run that is judged and recovered (21 rows,
// last impact 0.5 s): each one fails on its own evidence.
// zmp_violation_m per row: 0 except `violations` {row, value}.
SimulationLog RecoveredLog(const std::vector<std::pair<int, double>>& violations = {}) {
  SimulationLog log(21, {});
  for (int i = 0; i < 21; ++i) {
    double* r = log.AppendRow('D', "", "", false);
    r[SimulationLog::kT] = 0.1 * i;
    r[SimulationLog::kComdotX] = 0.01;
    for (const auto& [row, value] : violations) {
      if (row == i) r[SimulationLog::kZmpViolationM] = value;
    }
  }
  return log;
}

LandedFootstep Landing(int index, bool reached) {
  LandedFootstep l;
  l.index = index;
  l.commanded = {0.3, -0.1};
  l.foot = reached ? l.commanded : Eigen::Vector2d(0.25, -0.1);
  l.landed = l.foot;
  l.reached = reached;
  l.swing_duration_s = 0.35;
  l.needed_speed_mps = reached ? 1.2 : 3.4;
  l.t_touch_down_s = 0.4;
  return l;
}

TEST(Criteria, AllHoldOnACleanRun) {
  const RecoveryJudge judge(kSeed, scenario::VerdictSpec{});
  const Verdict v =
      judge.Judge(RecoveredLog(), TwoFeet(0.5), kNoFall, {Landing(2, true), Landing(3, true)});
  EXPECT_TRUE(v.capture);
  EXPECT_TRUE(v.vrp_feasible);
  EXPECT_TRUE(v.reachable);
  EXPECT_TRUE(v.recovered_strict);
  EXPECT_EQ(v.capture_reason + v.vrp_feasible_reason + v.reachable_reason +
                v.recovered_strict_reason,
            "");
}

TEST(Criteria, VrpFeasibleIsTheCommandedZmpWithinTheTolerance) {
  scenario::VerdictSpec spec;
  spec.vrp_tolerance_m = 0.001;
  const RecoveryJudge judge(kSeed, spec);
  EXPECT_TRUE(judge.Judge(RecoveredLog({{4, 0.001}}), TwoFeet(0.5), kNoFall).vrp_feasible);
  // Early in the run (before the settling time) counts too.
  const SimulationLog log = RecoveredLog({{4, 0.001}, {3, 0.0011}});
  const Verdict v = judge.Judge(log, TwoFeet(0.5), kNoFall);
  EXPECT_FALSE(v.vrp_feasible);
  EXPECT_TRUE(v.capture);
  EXPECT_TRUE(v.reachable);
  EXPECT_FALSE(v.recovered_strict);
  EXPECT_NE(v.vrp_feasible_reason.find("at t = 0.3 s"), std::string::npos) << v.vrp_feasible_reason;
  EXPECT_EQ(v.recovered_strict_reason, v.vrp_feasible_reason);
  // A looser tolerance accepts it.
  spec.vrp_tolerance_m = 0.002;
  EXPECT_TRUE(RecoveryJudge(kSeed, spec).Judge(log, TwoFeet(0.5), kNoFall).recovered_strict);
}

TEST(Criteria, ReachableNeedsEveryLandedFootstepReached) {
  const RecoveryJudge judge(kSeed, scenario::VerdictSpec{});
  const Verdict v =
      judge.Judge(RecoveredLog(), TwoFeet(0.5), kNoFall, {Landing(2, true), Landing(3, false)});
  EXPECT_FALSE(v.reachable);
  EXPECT_TRUE(v.capture);
  EXPECT_TRUE(v.vrp_feasible);
  EXPECT_FALSE(v.recovered_strict);
  EXPECT_NE(v.reachable_reason.find("footstep 3 landed 0.05 m from its target"),
            std::string::npos)
      << v.reachable_reason;
  EXPECT_NE(v.reachable_reason.find("3.4 m/s"), std::string::npos) << v.reachable_reason;
}

TEST(Criteria, CaptureCanFailAloneAndSaysWhy) {
  const RecoveryJudge judge(kSeed, scenario::VerdictSpec{});
  std::vector<Eigen::Vector4d> rows(21, Eigen::Vector4d(0.0, 0.0, 0.0, 0.0));
  rows[17] = {0.0, 0.15, 0.0, 0.0};  // outside the final polygon after settling
  const Verdict v = judge.Judge(MakeLog(rows), TwoFeet(0.5), kNoFall, {Landing(2, true)});
  EXPECT_FALSE(v.capture);
  EXPECT_TRUE(v.vrp_feasible);  // judged: the run is long enough
  EXPECT_TRUE(v.reachable);
  EXPECT_FALSE(v.recovered_strict);
  EXPECT_EQ(v.capture_reason, v.detail);
  EXPECT_EQ(v.recovered_strict_reason, v.detail);
}

TEST(Criteria, NoneHoldsWhenFallenOrUndecided) {
  const RecoveryJudge judge(kSeed, scenario::VerdictSpec{});
  for (const auto& [fell_at, t_last] : {std::pair<double, double>{0.3, 0.5}, {kNoFall, 1.5}}) {
    const Verdict v = judge.Judge(RecoveredLog(), TwoFeet(t_last), fell_at, {Landing(2, true)});
    EXPECT_FALSE(v.capture);
    EXPECT_FALSE(v.vrp_feasible);
    EXPECT_FALSE(v.reachable);
    EXPECT_FALSE(v.recovered_strict);
    EXPECT_EQ(v.vrp_feasible_reason, v.detail);
    EXPECT_EQ(v.reachable_reason, v.detail);
    EXPECT_NE(v.detail.find(std::isnan(fell_at) ? "undecided" : "fell"), std::string::npos);
  }
}

}  // namespace
}  // namespace steplab::sim
