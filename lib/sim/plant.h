// The linear-inverted-pendulum plant (formulations.md §1) that both
// controllers drive: constant CoM height, pushes on the CoM, the ZMP as
// input, integrated exactly per control tick (lip/discretization.h).
//
// Over a tick the commanded ZMP moves linearly, from command.zmp at the
// tick's start with command.zmp_velocity. Plant modes (scenario.h):
//  * ideal:    that ZMP is applied as is (the seed's simulation);
//  * physical: the commanded ZMP at the tick's start and at its end are each
//    projected onto the current support polygon and the applied ZMP moves
//    linearly between the two projections (as a real foot would: the ZMP
//    cannot leave the support polygon; a convex polygon contains the segment).
// A push that starts or ends inside a tick splits it, so the force is
// constant on each piece and the integration stays exact.
#ifndef STEPLAB_SIM_PLANT_H_
#define STEPLAB_SIM_PLANT_H_

#include <Eigen/Dense>

#include "lip/discretization.h"
#include "lip/push.h"
#include "scenario/scenario.h"
#include "control/controller.h"
#include "walk/robot.h"
#include "walk/support_polygon.h"

namespace steplab::sim {

using scenario::PlantMode;

// What one tick did.
struct TickResult {
  Eigen::Vector2d zmp_begin = Eigen::Vector2d::Zero();  // applied, tick start [m]
  Eigen::Vector2d zmp_end = Eigen::Vector2d::Zero();    // applied, tick end [m]
  // How far the commanded ZMP segment leaves the support polygon (0 inside) [m].
  double zmp_violation_m = 0.0;
  Eigen::Vector2d mean_push_force_n = Eigen::Vector2d::Zero();  // over the tick [N]
};

class LipPlant {
 public:
  // Throws std::invalid_argument for a non-positive period or bad robot values.
  LipPlant(const walk::RobotParams& robot, PlantMode mode, double control_period_s,
           lip::PushSchedule pushes);

  // Sets the state at time t (the applied ZMP starts at zmp).
  void Reset(double t_s, const Eigen::Vector2d& com, const Eigen::Vector2d& com_velocity,
             const Eigen::Vector2d& zmp);
  // Runs one control tick of the period with `command` and the support
  // polygon of the tick's start. No heap allocation.
  TickResult Step(const ControlCommand& command, const walk::ConvexPolygon& support);

  const PlantState& state() const { return state_; }
  double eta() const { return eta_; }
  double control_period_s() const { return dt_s_; }
  PlantMode mode() const { return mode_; }
  const lip::PushSchedule& pushes() const { return pushes_; }

 private:
  void Integrate(const lip::ZmpVelocityLip& d, const Eigen::Vector2d& u,
                 const Eigen::Vector2d& accel);

  PlantMode mode_;
  double mass_kg_, eta_, dt_s_;
  lip::PushSchedule pushes_;
  lip::ZmpVelocityLip tick_;  // the discretisation over a whole tick
  long tick_index_ = 0;
  double t0_s_ = 0.0;
  Eigen::Vector3d x_, y_;  // (c, ċ, z) per axis
  PlantState state_;
};

}  // namespace steplab::sim

#endif  // STEPLAB_SIM_PLANT_H_
