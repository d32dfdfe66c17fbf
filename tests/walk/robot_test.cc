#include "walk/robot.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "walk/swing_reach.h"

namespace steplab::walk {
namespace {

TEST(RobotPreset, SeedMatchesTables1And2) {
  const RobotParams p = RobotPreset("hrp4_seed");
  EXPECT_EQ(p.preset, "hrp4_seed");
  EXPECT_DOUBLE_EQ(p.mass_kg, 39.0);
  EXPECT_DOUBLE_EQ(p.com_height_m, 0.75);
  EXPECT_NEAR(p.eta(), 3.6, 0.02);  // Table 1's ω, with ω = sqrt(g/h)
  EXPECT_DOUBLE_EQ(p.t_min_s, 0.2);
  EXPECT_DOUBLE_EQ(p.t_max_s, 0.65);
  EXPECT_DOUBLE_EQ(p.ell_m, 0.2);
  EXPECT_DOUBLE_EQ(p.d_ax_m, 0.5);
  EXPECT_DOUBLE_EQ(p.d_ay_m, 0.05);
  EXPECT_DOUBLE_EQ(p.d_zx_m, 0.08);
  EXPECT_DOUBLE_EQ(p.d_zy_m, 0.08);
  EXPECT_DOUBLE_EQ(p.double_support_fraction, 0.2);
}

TEST(RobotPreset, Tro2020MatchesIsMpcSectionVIII) {
  const RobotParams p = RobotPreset("hrp4_tro2020");
  EXPECT_EQ(p.preset, "hrp4_tro2020");
  EXPECT_DOUBLE_EQ(p.com_height_m, 0.78);
  EXPECT_DOUBLE_EQ(p.d_zx_m, 0.04);
  EXPECT_DOUBLE_EQ(p.d_zy_m, 0.04);
  EXPECT_DOUBLE_EQ(p.d_ax_m, 0.3);
  EXPECT_DOUBLE_EQ(p.d_ay_m, 0.07);
  EXPECT_DOUBLE_EQ(p.ell_m, 0.18);
  EXPECT_DOUBLE_EQ(p.double_support_fraction, 0.2);  // 60/40 single/double
}

// The swing limits admit the seed's nominal swing, 0.348 m (two steps of
// 0.174 m) in 0.348 s of single support (0.58 s steps, 40 % double support),
// at rest at both ends: it needs 1.2 m/s at 20 m/s² and at least 4d/T².
TEST(RobotPreset, SwingLimitsAdmitTheSeedsNominalSwing) {
  const double d = 2 * 0.174, t_single = 0.6 * 0.58;
  for (const std::string& name : RobotPresetNames()) {
    const RobotParams p = RobotPreset(name);
    EXPECT_EQ(p.max_swing_speed_mps, 3.0) << name;
    EXPECT_EQ(p.max_swing_acceleration_mps2, 20.0) << name;
    EXPECT_GT(p.max_swing_acceleration_mps2, 4 * d / (t_single * t_single)) << name;
    const double needed = RestToRestPeakSpeed(d, t_single, p.max_swing_acceleration_mps2);
    EXPECT_NEAR(needed, 1.21, 0.01) << name;
    EXPECT_GT(p.max_swing_speed_mps, 2 * needed) << name;
    EXPECT_LE(TimeToRest(d, 0.0, SwingLimitsOf(p)), t_single) << name;
  }
}

TEST(RobotPreset, UnknownNameListsKnownOnes) {
  try {
    RobotPreset("atlas");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hrp4_seed"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("hrp4_tro2020"), std::string::npos);
  }
  EXPECT_EQ(RobotPresetNames().size(), 2u);
}

}  // namespace
}  // namespace steplab::walk
