// The closed loop on the multibody humanoid (docs/humanoid.md): the
// controller at its control period on the robot's measured CoM, CoM
// velocity, centre of pressure (as the applied ZMP), DCM and swing foot; the
// whole-body QP (formulations/wholebody) every physics tick turning its
// command into joint torques; MuJoCo's physics and contacts at 1 kHz; pushes
// on the torso through the whole-body CoM. What sim::Simulate runs for
// PlantMode::kMujoco once EnableMultibodyPlant has registered it.
//
// Fell: a geom other than a sole corner touches the floor, the torso tilts
// past kFallTiltDeg, or the state is not finite. Recovered: as on the LIP
// (sim/verdict.h: the DCM in the final support polygon, at rest at the end),
// judged on the robot's measured state. A footstep lands where MuJoCo puts
// the foot, when its contact is felt; it counts as reached within
// kMultibodyReachedTolerance_m of the controller's target.
#ifndef STEPLAB_CLI_MULTIBODY_SIMULATION_H_
#define STEPLAB_CLI_MULTIBODY_SIMULATION_H_

#include <functional>
#include <string>

#include "control/controller.h"
#include "scenario/scenario.h"
#include "sim/simulate_overrides.h"
#include "sim/simulation.h"
#include "walk/footstep_plan.h"
#include "wholebody/wholebody_qp.h"
#include "wholebody/wholebody_walker.h"

namespace steplab::cli {

inline constexpr double kFallTiltDeg = 30.0;
inline constexpr double kMultibodyReachedTolerance_m = 0.02;

// Settings of the multibody loop beyond the scenario's.
struct MultibodySettings {
  std::string model_file;  // "" = humanoid::DefaultModelPath()
  std::string wbc_solver = "auto";
  wholebody::WalkerSettings walker;
  wholebody::WholeBodyQpSettings qp;
};

// Reads a scenario's `mujoco:` section (all keys optional; docs/humanoid.md):
//   model: MJCF file (relative to the scenario file; default hrp4_class.xml)
//   wbc: {solver, friction, stance_damping, com_weight, swing_weight,
//         torso_weight, posture_weight, force_regularization, torque_regularization}
//   walker: {com_kp, com_kd, height_kp, height_kd, swing_kp, swing_kd,
//            torso_kp, torso_kd, posture_kp, posture_kd, swing_apex, late_descent}
// Throws scenario::InputError ("<file>: mujoco.<key>: expected ...").
MultibodySettings ParseMultibodySettings(const YAML::Node& section, const std::string& file);

// The loop itself. Throws std::invalid_argument when the control period is
// not a whole number of physics steps, scenario::InputError for a bad model
// file, std::runtime_error for a non-finite command.
sim::SimulationResult SimulateMultibody(const sim::SimulationConfig& config,
                                        const walk::FootstepPlan& nominal,
                                        control::Controller& controller,
                                        const MultibodySettings& settings = {});

// Registers SimulateMultibody (default settings) as sim::Simulate's
// simulator for PlantMode::kMujoco. Idempotent.
void EnableMultibodyPlant();

// The scenario as the multibody plant runs it: when the plant (flags.plant,
// else the scenario's) is mujoco, the robot's mass and CoM height are the
// humanoid model's (HumanoidModel::LipParams), so that the controllers and
// the verdict use the robot's LIP; otherwise `s` unchanged. Throws
// scenario::InputError for a model that does not load.
scenario::Scenario ScenarioForPlant(const scenario::Scenario& s,
                                    const sim::SimulateOverrides& flags);

// Sees every whole-body QP the multibody loop solves (`steplab export-qp
// --qp wholebody`): control tick, physics step within it, time, contact set.
using WholeBodyQpObserver =
    std::function<void(int tick, int substep, double t_s, wholebody::ContactSet contacts,
                       model::Problem& problem, const model::Solution& solution)>;
// Installs `observer` for the runs of this thread while alive.
class ScopedWholeBodyQpObserver {
 public:
  explicit ScopedWholeBodyQpObserver(WholeBodyQpObserver observer);
  ~ScopedWholeBodyQpObserver();
  ScopedWholeBodyQpObserver(const ScopedWholeBodyQpObserver&) = delete;
  ScopedWholeBodyQpObserver& operator=(const ScopedWholeBodyQpObserver&) = delete;

 private:
  WholeBodyQpObserver previous_;
};

// The log columns the multibody plant adds after the controller's.
const std::vector<std::string>& MultibodyLogColumns();

}  // namespace steplab::cli

#endif  // STEPLAB_CLI_MULTIBODY_SIMULATION_H_
