// The closed loop: every control tick the controller measures the plant
// (CoM, ZMP, DCM and the swing foot, sim/swing_foot.h), commands a ZMP, and
// the plant integrates one period on the support polygon of the controller's
// current plan with every landed footstep where it landed (sim/plant.h).
// Touch-downs are handled at the tick's start, before and again after the
// controller's Step (a controller may move a touch-down to now); in the
// physical plant a footstep lands where the swing foot is, and the
// controller hears of it by OnFootstepLanded when that is not where its plan
// had it. In the ideal plant the foot lands on the target (teleports) but
// the swing model still runs and records whether it would have got there.
// The log and the landing records are preallocated:
// the loop itself allocates nothing (controllers should not either).
// The run stops at the first tick that falls (sim/verdict.h).
#ifndef STEPLAB_SIM_SIMULATION_H_
#define STEPLAB_SIM_SIMULATION_H_

#include <functional>
#include <string>
#include <vector>

#include "lip/push.h"
#include "scenario/scenario.h"
#include "control/controller.h"
#include "sim/plan_comparison.h"
#include "sim/simulation_log.h"
#include "sim/solve_stats.h"
#include "sim/swing_foot.h"
#include "sim/verdict.h"
#include "walk/footstep_plan.h"
#include "walk/robot.h"
#include "walk/swing_reach.h"

namespace steplab::sim {

struct SimulationConfig {
  walk::RobotParams robot;
  scenario::PlantMode plant = scenario::PlantMode::kIdeal;
  double control_period_s = 0.01;
  int ticks = 0;
  std::vector<lip::TimedPush> pushes;  // absolute times
  scenario::VerdictSpec verdict;
  // The multibody plant's settings (scenario `mujoco:`, raw; may be null)
  // and the scenario file they come from (for error messages).
  YAML::Node mujoco;
  std::string scenario_file;
  // Called every progress_every ticks with (t, t_end) when set.
  std::function<void(double, double)> progress;
  int progress_every = 50;
};

// Points of the robot per control tick (skeleton.csv, multibody plants only;
// docs/visualization.md): rows × (3 · points.size()) values, x y z per point.
struct BodyTrack {
  std::vector<std::string> points;
  std::vector<double> xyz;  // row-major [m, world]
  int rows = 0;
};

// What only a multibody plant measures (docs/humanoid.md).
struct MultibodyStats {
  bool present = false;
  std::string model_file;
  double physics_timestep_s = 0;
  int wbc_solves = 0, wbc_failures = 0;  // whole-body QPs, every physics tick
  std::string first_wbc_failure;         // its status and time, "" if none
  SolveTimeStats wbc_time;
  double max_torque_ratio = 0;     // max over ticks and joints of |τ| / τ_max
  double max_torso_tilt_deg = 0;
  double max_foot_slip_m = 0;      // largest stance-sole slide over a control tick
  // |c̈ − c̈*| per physics step, c̈ from Newton (contact forces and push over
  // the mass), c̈* the whole-body QP's CoM task: how well the robot realised
  // the LIP's CoM acceleration [m/s²].
  double com_acc_error_median_mps2 = 0, com_acc_error_p90_mps2 = 0, com_acc_error_max_mps2 = 0;
  double max_touchdown_position_error_m = 0;  // |landed − commanded| over touch-downs
  double max_touchdown_time_error_s = 0;      // |touch-down − plan's| over touch-downs
  std::string fell_reason;  // "" when it did not fall
};

struct SimulationResult {
  SimulationLog log;
  // executed: the controller's final plan() with the footsteps that landed
  // during the run where they landed.
  walk::FootstepPlan nominal, executed;
  std::vector<LandedFootstep> landings;  // in landing order
  std::vector<lip::TimedPush> pushes;
  Verdict verdict;
  PlanChange plan_change;
  SolveTimeStats solve_time;        // over ticks with a solve (status ≠ kNotSolved)
  int ticks = 0;                    // simulated
  int qp_failures = 0;              // ticks whose solve did not succeed
  int fallback_ticks = 0;           // ticks where the controller applied a fallback
  double max_zmp_violation_m = 0;   // of the commanded ZMP
  double capture_distance_m = 0;    // the fall threshold used
  double vrp_tolerance_m = 0;       // of the vrp_feasible criterion
  walk::SwingLimits swing_limits;   // of the swing-foot model
  double wall_time_s = 0;           // of the loop
  MultibodyStats multibody;         // present for PlantMode::kMujoco
  BodyTrack skeleton;               // idem
};

// Starts at rest with the CoM and ZMP at the midpoint of the two initial
// feet, at time nominal.steps[0].t_impact_s. Throws std::runtime_error if the
// controller commands a non-finite ZMP. A multibody plant (kMujoco) runs
// the simulator registered for it (RegisterMultibodySimulator); without one
// it throws std::invalid_argument.
SimulationResult Simulate(const SimulationConfig& config, const walk::FootstepPlan& nominal,
                          Controller& controller);

// The closed loop of the multibody plant lives above this library (it needs
// the whole-body QP, formulations/wholebody); the application registers it
// (cli::EnableMultibodyPlant).
using MultibodySimulator = SimulationResult (*)(const SimulationConfig& config,
                                                const walk::FootstepPlan& nominal,
                                                Controller& controller);
void RegisterMultibodySimulator(MultibodySimulator simulator);

}  // namespace steplab::sim

#endif  // STEPLAB_SIM_SIMULATION_H_
