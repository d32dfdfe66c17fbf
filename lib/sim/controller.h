// The interface a walking controller implements to run in the closed loop
// (sim/simulation.h). The DCM controller (formulations/dcm) and IS-MPC
// (formulations/ismpc) both implement it; tests use a simple one of their own.
#ifndef STEPLAB_SIM_CONTROLLER_H_
#define STEPLAB_SIM_CONTROLLER_H_

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "model/solution.h"
#include "walk/footstep_plan.h"

namespace steplab::sim {

// What the controller measures at the start of a control tick.
struct PlantState {
  double t_s = 0;
  Eigen::Vector2d com = Eigen::Vector2d::Zero();           // [m]
  Eigen::Vector2d com_velocity = Eigen::Vector2d::Zero();  // [m/s]
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();  // applied ZMP now [m]
  Eigen::Vector2d dcm = Eigen::Vector2d::Zero();  // ξ = c + ċ/η [m]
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
  // the plant's support polygon follows this plan.
  virtual const walk::FootstepPlan& plan() const = 0;
};

}  // namespace steplab::sim

#endif  // STEPLAB_SIM_CONTROLLER_H_
