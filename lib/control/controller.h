// The interface a walking controller implements to run in the closed loop
// (sim/simulation.h). The DCM controller (formulations/dcm) and IS-MPC
// (formulations/ismpc) both implement it; tests and downstream projects
// (tests/install/downstream/my_controller.cc) write their own. Target
// steplab::control, below the formulations and the simulator: a controller
// links this, never steplab::sim.
#ifndef STEPLAB_CONTROL_CONTROLLER_H_
#define STEPLAB_CONTROL_CONTROLLER_H_

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "model/solution.h"
#include "walk/footstep_plan.h"

namespace steplab::control {

// The swing foot as the plant measures it (sim/swing_foot.h,
// walk/swing_reach.h). Active during a single support: the foot that lifted
// off at its start and lands, as footstep target_step of the plan, at its end.
struct SwingFootState {
  bool active = false;
  int target_step = -1;  // plan index of the footstep it lands as (stance + 1)
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // world [m]
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // world [m/s]
};

// What the controller measures at the start of a control tick.
struct PlantState {
  double t_s = 0;
  Eigen::Vector2d com = Eigen::Vector2d::Zero();           // [m]
  Eigen::Vector2d com_velocity = Eigen::Vector2d::Zero();  // [m/s]
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();  // applied ZMP now [m]
  Eigen::Vector2d dcm = Eigen::Vector2d::Zero();  // ξ = c + ċ/η [m]
  SwingFootState swing;  // the swing foot now (inactive in double support)
};

// The ZMP (= VRP) asked for over the coming tick: zmp at its start, moving
// at zmp_velocity until its end (IS-MPC's input; the DCM controller holds it
// constant, velocity zero).
struct ControlCommand {
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();           // [m]
  Eigen::Vector2d zmp_velocity = Eigen::Vector2d::Zero();  // [m/s]
  model::SolveStatus status = model::SolveStatus::kNotSolved;  // kNotSolved: no QP this tick
  const char* solver_status = "";  // the back-end's own status name
  double solve_time_us = 0;        // solver time this tick
  bool fallback = false;           // a documented fallback was applied
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string name() const = 0;
  // Extra per-tick log columns of this controller (fixed for a run).
  virtual std::vector<std::string> LogColumns() const { return {}; }
  // Computes the command for the tick starting at state.t_s and writes
  // LogColumns().size() values into log_values.
  virtual void Step(const PlantState& state, ControlCommand* command,
                    double* log_values) = 0;
  // The footsteps as the controller now intends them (adaptations included):
  // the plant's support polygon follows this plan, with the landed footsteps
  // where the plant put them (OnFootstepLanded).
  virtual const walk::FootstepPlan& plan() const = 0;
  // Called by the closed loop, before the next Step, when footstep `step`
  // of plan() has landed at `position` [m, world]. In the physical plant that
  // is where the swing foot could get by its touch-down time, which may
  // differ from the plan's position (sim/swing_foot.h); the controller must
  // then treat the footstep as being there (plan() included). The closed
  // loop's support polygons use the landed positions whatever the
  // controller does; the default ignores the call (a controller whose plan
  // is fixed).
  virtual void OnFootstepLanded(int step, const Eigen::Vector2d& position) {
    (void)step;
    (void)position;
  }
};

}  // namespace steplab::control

// The names as the closed loop's code (and older controllers) spell them.
namespace steplab::sim {
using control::ControlCommand;
using control::Controller;
using control::PlantState;
using control::SwingFootState;
}  // namespace steplab::sim

#endif  // STEPLAB_CONTROL_CONTROLLER_H_
