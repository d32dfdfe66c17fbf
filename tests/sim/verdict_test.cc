#include "sim/verdict.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

}  // namespace
}  // namespace steplab::sim
