// Walking on the humanoid through the whole-body QP (docs/wholebody.md): turns
// a walking controller's command — the ZMP (= VRP) over the coming control
// tick and its footstep plan, adaptations included — into the tasks of the
// whole-body QP every physics tick, and decides the contacts:
//  * CoM: c̈* = η²(c_ref − z_cmd(t)) + k_p (c_ref − c) + k_d (ċ_ref − ċ)
//    horizontally, where (c_ref, ċ_ref) is the LIP driven by the command
//    from the measured state at the control tick (the feedback on the CoM
//    error), and a PD on the constant CoM height h of the model;
//  * swing sole: swing_trajectory.h towards plan().steps[target] at the end
//    of the plan's single support, re-planned every control tick; a late
//    foot keeps descending until it touches;
//  * torso upright with the feet's mean yaw; posture towards the walking
//    keyframe (low weight).
// A foot lifts off when the plan's single support begins and becomes stance
// when MuJoCo reports its contact (humanoid::kContactForceThreshold_n) after
// the apex: touch-downs are the robot's, not the plan's.
#ifndef STEPLAB_WHOLEBODY_WHOLEBODY_WALKER_H_
#define STEPLAB_WHOLEBODY_WHOLEBODY_WALKER_H_

#include <Eigen/Dense>
#include <array>

#include "control/controller.h"
#include "humanoid/humanoid_model.h"
#include "humanoid/mujoco_plant.h"
#include "walk/footstep_plan.h"
#include "walk/robot.h"
#include "wholebody/swing_trajectory.h"
#include "wholebody/wholebody_qp.h"

namespace steplab::wholebody {

struct WalkerSettings {
  double com_kp_per_s2 = 100, com_kd_per_s = 20;        // on c_ref − c
  double height_kp_per_s2 = 100, height_kd_per_s = 20;  // on h − c_z
  // Swing sole: critically damped at 50 rad/s (k_d = 2·50), so that its
  // tracking error decays in ~20 ms, two control ticks.
  double swing_kp_per_s2 = 2500, swing_kd_per_s = 100;
  double torso_kp_per_s2 = 400, torso_kd_per_s = 40;
  double posture_kp_per_s2 = 25, posture_kd_per_s = 10;
  double swing_apex_m = 0.06;            // swing-sole height at mid-swing
  double late_descent_mps = 0.3;         // a foot past its touch-down time sinks at this speed
};

// A foot that touched down during the physics tick.
struct Touchdown {
  bool happened = false;
  int step = -1;                                   // plan index it landed as
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // sole centre [m]
  double yaw_rad = 0;
  Eigen::Vector2d commanded = Eigen::Vector2d::Zero();  // the plan's target then
  double t_s = 0, t_lift_off_s = 0;
  Eigen::Vector2d lift_off_position = Eigen::Vector2d::Zero();
  double planned_t_s = 0;  // the plan's touch-down time (end of its single support)
};

// What one physics tick did.
struct PhysicsTick {
  ContactSet contacts = ContactSet::kBoth;
  model::SolveStatus status = model::SolveStatus::kNotSolved;
  double solve_time_us = 0;
  Touchdown touchdown;
};

class WholeBodyWalker {
 public:
  WholeBodyWalker(const humanoid::HumanoidModel& model, const walk::RobotParams& lip,
                  const WalkerSettings& settings, const WholeBodyQpSettings& qp_settings,
                  const std::string& solver = "auto", const model::SolverOptions& options = {});

  // Both feet stance, at the plant's state.
  void Reset(const humanoid::MujocoPlant& plant);
  // At a control tick: the command for the coming period, with the
  // controller's current plan (read again every physics tick).
  void SetCommand(const humanoid::MujocoPlant& plant, const control::ControlCommand& command,
                  const walk::FootstepPlan& plan);
  // One physics tick: contacts and tasks, the QP; the torques to apply are
  // torques() (the last good ones if this solve failed).
  PhysicsTick Tick(const humanoid::MujocoPlant& plant, const walk::FootstepPlan& plan,
                   const humanoid::ContactReading& contacts);

  const Eigen::VectorXd& torques() const { return qp_.torques(); }
  // The whole-body QP of the last Tick and its solution (export-qp).
  model::Problem& last_problem() { return qp_.problem(last_contacts_); }
  const model::Solution& last_solution() const { return *last_solution_; }
  WholeBodyQp& qp() { return qp_; }
  const WholeBodyTargets& targets() const { return targets_; }
  ContactSet contacts() const;
  // The swing foot as the controllers measure it (control::SwingFootState).
  control::SwingFootState SwingState(const humanoid::MujocoPlant& plant) const;
  // The swing sole's reference now (valid while a foot swings) [m].
  const Eigen::Vector3d& swing_reference() const { return swing_ref_; }

 private:
  struct FootMode {
    bool swing = false;
    int target = -1;       // plan index it lands as
    int landed_step = -1;  // plan index of the footstep it stands on
    double t_lift_s = 0;
    Eigen::Vector3d lift_position = Eigen::Vector3d::Zero();
    double lift_yaw = 0;
  };
  void Retarget(const walk::FootstepPlan& plan, double t_s);
  void ComputeTargets(const humanoid::MujocoPlant& plant, const walk::FootstepPlan& plan,
                      double t_s);

  const humanoid::HumanoidModel& model_;
  walk::RobotParams lip_;
  WalkerSettings settings_;
  WholeBodyQp qp_;
  WholeBodyTargets targets_;
  std::array<FootMode, 2> feet_;
  Eigen::VectorXd q_nominal_;  // joint positions of the walking keyframe
  ContactSet last_contacts_ = ContactSet::kBoth;
  const model::Solution* last_solution_ = nullptr;
  // The LIP reference of this control tick.
  Eigen::Vector2d c_ref_ = Eigen::Vector2d::Zero(), cdot_ref_ = Eigen::Vector2d::Zero();
  control::ControlCommand command_;
  double t_command_s_ = 0;
  double t_last_tick_s_ = 0;
  // The swing's horizontal reference.
  Quintic2d swing_xy_;
  double t_swing_plan_s_ = 0;
  double planned_touchdown_s_ = 0;
  Eigen::Vector3d swing_ref_ = Eigen::Vector3d::Zero();
  Eigen::Vector2d swing_ref_v_ = Eigen::Vector2d::Zero(), swing_ref_a_ = Eigen::Vector2d::Zero();
};

}  // namespace steplab::wholebody

#endif  // STEPLAB_WHOLEBODY_WHOLEBODY_WALKER_H_
