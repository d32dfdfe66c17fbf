// Settings of the DCM controller (seed §2; formulations.md §3), read from a
// scenario's `controller.dcm:` section. Every key is optional; the defaults
// are the seed's (docs/dcm-controller.md has the table):
//
//   controller:
//     dcm:
//       gain: 1.1                    # K = gain·I (> 1)
//       gain_matrix: [1.1, 0, 0, 1.1]  # or a full K, row-major (every eigenvalue Re > 1)
//       feedforward: zero_order_hold # | continuous (seed Eq. 10 as written);
//                                    # simplified_model_control.h
//       step_adapter:
//         enabled: true
//         form: mean_zmp             # mean_zmp (seed Eq. 21) | constant_zmp (Khadiv)
//         weights: [100, 100, 500, 500, 0.01]  # H = diag(α₁x, α₁y, α₂x, α₂y, α₃)
//         kinematic_region: stance   # stance: IS-MPC's box, |r_T − (0, ±ℓ)| ≤ d_a/2 in
//                                    # the stance frame (robot ℓ, d_a,x, d_a,y) |
//                                    # nominal: |r_T − r_T,nom| ≤ kinematic_box (seed)
//         kinematic_box: [0.5, 0.05] # nominal region only: per axis [m] (robot d_a,x, d_a,y)
//         swing_reach: true          # touch-down reachable by the swing foot (robot's
//                                    # max_swing_*; step_adapter.h) | false (seed)
//         t_min: 0.2                 # step duration bounds [s] (robot T_min, T_max)
//         t_max: 0.65
//       replanning:
//         footstep_m: 0.01           # thresholds of the seed's replanning rule
//         dcm_eos_m: 0.01
//         impact_s: 0.01
//         later_steps: planner       # planner (footstep planner replans from the
//                                    # adapted step) | shift (later steps move by the
//                                    # same displacement and time change)
//       solver: auto                 # solvers/registry.h name (--solver overrides)
//       solver_options: {}           # {name: value}, checked by the solver
#ifndef STEPLAB_DCM_DCM_SETTINGS_H_
#define STEPLAB_DCM_DCM_SETTINGS_H_

#include <Eigen/Dense>
#include <string>

#include "dcm/replanning_rule.h"
#include "dcm/simplified_model_control.h"
#include "dcm/step_adapter.h"
#include "model/solver_options.h"
#include "scenario/yaml_reader.h"
#include "walk/robot.h"

namespace steplab::dcm {

enum class LaterSteps { kPlanner, kShift };
const char* ToString(LaterSteps policy);  // "planner" | "shift"

struct DcmSettings {
  Eigen::Matrix2d gain = 1.1 * Eigen::Matrix2d::Identity();  // K (seed Eq. 10)
  Feedforward feedforward = Feedforward::kZeroOrderHold;
  bool adapt_steps = true;
  StepAdapterSettings adapter;
  ReplanThresholds replan;
  LaterSteps later_steps = LaterSteps::kPlanner;
  std::string solver = "auto";
  model::SolverOptions solver_options;
};

// The seed's settings with the robot's T_min, T_max, ℓ, d_a box and swing
// limits.
DcmSettings DefaultDcmSettings(const walk::RobotParams& robot);

// Throws scenario::InputError ("<where>: <key>: expected ...") for an invalid
// value (K without every eigenvalue's real part > 1, non-positive weights,
// t_min ≥ t_max, negative thresholds, empty solver name).
void ValidateDcmSettings(const DcmSettings& settings, const std::string& where);

// Reads the section above (defaults from DefaultDcmSettings(robot)); unknown
// keys are errors. Calls reader.Finish() and ValidateDcmSettings.
DcmSettings ParseDcmSettings(scenario::YamlReader& reader, const walk::RobotParams& robot);
// With the default robot (walk::RobotParams{}: the seed's HRP-4).
DcmSettings ParseDcmSettings(scenario::YamlReader& reader);

}  // namespace steplab::dcm

#endif  // STEPLAB_DCM_DCM_SETTINGS_H_
