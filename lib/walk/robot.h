// Robot parameters shared by the plant, the planner and both controllers
// (formulations.md §4). Lengths in metres, times in seconds, mass in kg.
#ifndef STEPLAB_WALK_ROBOT_H_
#define STEPLAB_WALK_ROBOT_H_

#include <cmath>
#include <string>
#include <vector>

namespace steplab::walk {

struct RobotParams {
  std::string preset;           // "hrp4_seed", "hrp4_tro2020", or "" if custom
  double mass_kg = 39.0;
  double com_height_m = 0.75;
  double gravity_mps2 = 9.81;
  double t_min_s = 0.2;         // shortest step duration
  double t_max_s = 0.65;        // longest step duration
  double ell_m = 0.2;           // nominal lateral distance between the feet
  double d_ax_m = 0.5;          // kinematic box (IS-MPC d_a), x size
  double d_ay_m = 0.05;         //                              y size
  double d_zx_m = 0.08;         // foot / ZMP box (IS-MPC d_z), x size
  double d_zy_m = 0.08;         //                              y size
  // Fraction of each step's duration spent in double support on either side
  // of each impact (0.2 in the seed's code: ≈40 % of the walk in DS).
  double double_support_fraction = 0.2;
  // Swing-foot limits per axis of the stance foot's frame (walk/swing_reach.h):
  // the largest speed and acceleration a swing foot reaches. Not given by the
  // seed or the papers: assumptions for an HRP-4-class robot that admit the
  // seed's nominal steps with margin (walk/robot.cc; docs/plant-and-scenarios.md,
  // "Swing foot").
  double max_swing_speed_mps = 3.0;
  double max_swing_acceleration_mps2 = 20.0;

  // ω = η = sqrt(g / h) [1/s] (formulations.md §0: the report has it inverted).
  double eta() const { return std::sqrt(gravity_mps2 / com_height_m); }
};

// Presets of formulations.md §4. Throws std::invalid_argument for an unknown
// name, listing the known ones.
RobotParams RobotPreset(const std::string& name);
std::vector<std::string> RobotPresetNames();

}  // namespace steplab::walk

#endif  // STEPLAB_WALK_ROBOT_H_
