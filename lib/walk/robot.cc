#include "walk/robot.h"

#include <stdexcept>

namespace steplab::walk {
namespace {

// Swing-foot limits (walk/swing_reach.h), the same for both HRP-4 presets.
// Neither the seed nor the papers give a swing limit for HRP-4: these are
// assumptions, per axis of the stance frame, that a scenario can change
// (robot.max_swing_speed_mps, robot.max_swing_acceleration_mps2) or a sweep
// vary. The seed's nominal plan moves the swing foot 0.348 m (two step
// lengths of 0.174 m) in 0.348 s of single support (0.58 s steps, 40 %
// double support). At rest at both ends that needs at least 4d/T² =
// 11.5 m/s² (bang-bang, peak 2d/T = 2.0 m/s); with A = 20 m/s² the smallest
// peak speed is 1.2 m/s (walk::RestToRestPeakSpeed). So 3.0 m/s and 20 m/s²
// admit the nominal gait with margin: 2.5x the needed speed, 1.74x the
// least acceleration; the nominal swing uses 59 % of the 0.594 m the foot
// can reach at rest in 0.348 s, and gets there in 0.264 s. Human swing feet
// peak at about 4 m/s in fast walking; 3 m/s keeps a smaller robot below that.
constexpr double kHrp4MaxSwingSpeed_mps = 3.0;
constexpr double kHrp4MaxSwingAcceleration_mps2 = 20.0;

// Seed report Tables 1-2 (HRP-4), with the seed code's 20 % double support
// on either side of each impact (formulations.md §4).
RobotParams Hrp4Seed() {
  RobotParams p;
  p.preset = "hrp4_seed";
  p.mass_kg = 39.0;
  p.com_height_m = 0.75;
  p.gravity_mps2 = 9.81;
  p.t_min_s = 0.2;
  p.t_max_s = 0.65;
  p.ell_m = 0.2;
  p.d_ax_m = 0.5;
  p.d_ay_m = 0.05;
  p.d_zx_m = 0.08;
  p.d_zy_m = 0.08;
  p.double_support_fraction = 0.2;
  p.max_swing_speed_mps = kHrp4MaxSwingSpeed_mps;
  p.max_swing_acceleration_mps2 = kHrp4MaxSwingAcceleration_mps2;
  return p;
}

// HRP-4 as simulated in [IS-MPC §VIII] (formulations.md §4): h = 0.78 m,
// d_z = 0.04 x 0.04 m, d_a = 0.3 x 0.07 m, l = 0.18 m, 60/40 single/double
// support (20 % of each step on either side of an impact). The paper gives
// neither the mass nor step-duration limits; the same robot's values from
// the seed (39 kg, 0.2-0.65 s) are kept, and so are the swing limits (the
// same robot).
RobotParams Hrp4Tro2020() {
  RobotParams p = Hrp4Seed();
  p.preset = "hrp4_tro2020";
  p.com_height_m = 0.78;
  p.ell_m = 0.18;
  p.d_ax_m = 0.3;
  p.d_ay_m = 0.07;
  p.d_zx_m = 0.04;
  p.d_zy_m = 0.04;
  p.double_support_fraction = 0.2;
  return p;
}

}  // namespace

std::vector<std::string> RobotPresetNames() { return {"hrp4_seed", "hrp4_tro2020"}; }

RobotParams RobotPreset(const std::string& name) {
  if (name == "hrp4_seed") return Hrp4Seed();
  if (name == "hrp4_tro2020") return Hrp4Tro2020();
  std::string known;
  for (const auto& n : RobotPresetNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown robot preset '" + name + "' (known: " + known + ")");
}

}  // namespace steplab::walk
