// Settings of the unicycle footstep planner (seed §2.1.1, [UNICYCLE] Dafarra
// et al. IROS 2018; formulations.md §3–§4). Read from a scenario's
// `planner:` section; defaults are the seed's.
#ifndef STEPLAB_FOOTSTEPS_PLANNER_SETTINGS_H_
#define STEPLAB_FOOTSTEPS_PLANNER_SETTINGS_H_

#include <string>

#include "scenario/yaml_reader.h"
#include "walk/footstep_plan.h"
#include "walk/robot.h"

namespace steplab::footsteps {

// How the impact times are chosen: the seed's greedy search over the
// unicycle samples, or all impact times jointly optimised offline (Ceres or
// Ipopt over the modelling layer), both started from the greedy plan.
enum class TimingMethod { kGreedy, kCeres, kIpopt };
const char* ToString(TimingMethod method);
// "greedy" | "ceres" | "ipopt"; throws std::invalid_argument otherwise.
TimingMethod ParseTimingMethod(const std::string& name);

struct PlannerSettings {
  // Step cost φ = K_t/Δt² + K_x‖Δx‖² (seed Eq. 2).
  double k_t = 0.01;  // [s²]
  double k_x = 1.0;   // [1/m²]
  // Feasible steps (seed Eq. 3b–3d).
  double t_min_s = 0.2;         // shortest step (robot T_min unless overridden)
  double t_max_s = 0.65;        // longest step (robot T_max unless overridden)
  double d_max_m = 0.4;         // largest distance between consecutive feet
  double theta_max_rad = 0.45;  // largest yaw change between consecutive feet
  // The unicycle: a displaced point d ahead of it tracks a reference point that
  // moves from start to goal at the cruise speed (feed-forward + feedback).
  double sample_time_s = 0.01;           // dT, the trajectory sampling
  double cruise_speed_mps = 0.3;         // reference point speed
  double feedback_gain = 0.1;            // [1/s]
  double displacement_m = 0.1;           // d
  double ell_m = 0.2;                    // lateral distance between the feet (robot ℓ)
  double double_support_fraction = 0.2;  // copied into the plan (robot)
  walk::Foot first_swing_foot = walk::Foot::kRight;
  // Time both initial feet stand before the first swing's timing starts:
  // steps[1] "lands" this long after steps[0] (the start of the walk), so the
  // walk opens with a double support of this + f·Δ₁ in which the DCM moves
  // onto the first stance foot (seed Table 3 starts its clock the same way).
  double initial_double_support_s = 0.4;
  TimingMethod timing = TimingMethod::kGreedy;
};

// The seed defaults with the robot's T_min, T_max, ℓ and double support.
PlannerSettings DefaultPlannerSettings(const walk::RobotParams& robot);

// Throws scenario::InputError naming the setting and its valid range (key
// names as in the YAML section) if a value is out of range or t_min ≥ t_max.
void ValidatePlannerSettings(const PlannerSettings& settings, const std::string& where = "planner");

// Reads the `planner:` section (all keys optional):
//   k_t, k_x, t_min, t_max, d_max, theta_max, sample_time, cruise_speed,
//   feedback_gain, displacement, ell, first_swing_foot (left|right),
//   initial_double_support,
//   timing (greedy|ceres|ipopt)
// Times in s, lengths in m, angles in rad. Defaults from
// DefaultPlannerSettings(robot). Calls reader.Finish() (unknown keys fail)
// and ValidatePlannerSettings.
PlannerSettings ParsePlannerSettings(scenario::YamlReader& reader, const walk::RobotParams& robot);

}  // namespace steplab::footsteps

#endif  // STEPLAB_FOOTSTEPS_PLANNER_SETTINGS_H_
