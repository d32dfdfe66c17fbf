#include "wholebody/wholebody_walker.h"

#include <cmath>

namespace steplab::wholebody {
namespace {

using humanoid::FootIndex;
using humanoid::FootOfIndex;


Eigen::Matrix3d Yaw(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// The rotation vector e with exp(e) R = R_des (the orientation error).
Eigen::Vector3d OrientationError(const Eigen::Matrix3d& desired, const Eigen::Matrix3d& actual) {
  const Eigen::AngleAxisd aa(desired * actual.transpose());
  return aa.angle() * aa.axis();
}

}  // namespace

WholeBodyWalker::WholeBodyWalker(const humanoid::HumanoidModel& model,
                                 const walk::RobotParams& lip, const WalkerSettings& settings,
                                 const WholeBodyQpSettings& qp_settings, const std::string& solver,
                                 const model::SolverOptions& options)
    : model_(model), lip_(lip), settings_(settings), qp_(model, qp_settings, solver, options) {
  const mjModel* m = model.mj();
  targets_.joint_acceleration.setZero(model.nu());
  q_nominal_.setZero(model.nu());
  const double* key = m->key_qpos + m->nq * model.walk_keyframe();
  for (int a = 0; a < model.nu(); ++a) {
    const int joint = m->actuator_trnid[2 * a];
    q_nominal_[a] = key[m->jnt_qposadr[joint]];
  }
}

void WholeBodyWalker::Reset(const humanoid::MujocoPlant& plant) {
  for (auto& f : feet_) f = FootMode();
  const Eigen::Vector3d c = plant.com(), v = plant.com_velocity();
  c_ref_ = c.head<2>();
  cdot_ref_ = v.head<2>();
  command_ = control::ControlCommand();
  command_.zmp = c.head<2>();
  t_command_s_ = t_last_tick_s_ = plant.t_s();
}

ContactSet WholeBodyWalker::contacts() const {
  if (feet_[0].swing) return ContactSet::kRight;
  if (feet_[1].swing) return ContactSet::kLeft;
  return ContactSet::kBoth;
}

void WholeBodyWalker::SetCommand(const humanoid::MujocoPlant& plant,
                                 const control::ControlCommand& command,
                                 const walk::FootstepPlan& plan) {
  command_ = command;
  t_command_s_ = t_last_tick_s_ = plant.t_s();
  const Eigen::Vector3d c = plant.com(), v = plant.com_velocity();
  c_ref_ = c.head<2>();
  cdot_ref_ = v.head<2>();
  Retarget(plan, plant.t_s());
}

void WholeBodyWalker::Retarget(const walk::FootstepPlan& plan, double t_s) {
  for (int f = 0; f < 2; ++f) {
    FootMode& m = feet_[f];
    if (!m.swing || m.target >= plan.size()) continue;
    const walk::SupportPhase phase = walk::PhaseAt(plan, t_s);
    if (!phase.double_support && phase.stance == m.target - 1) {
      planned_touchdown_s_ = phase.t_end_s;
    }
    const double remaining = planned_touchdown_s_ - t_s;
    const Eigen::Vector2d target = plan.steps[m.target].position;
    if (remaining > 0.005) {
      swing_xy_ = Quintic2d::Plan(swing_ref_.head<2>(), swing_ref_v_, swing_ref_a_, target,
                                  remaining);
    } else {
      swing_xy_ = Quintic2d::Plan(target, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                                  target, 1.0);
    }
    t_swing_plan_s_ = t_s;
  }
}

control::SwingFootState WholeBodyWalker::SwingState(const humanoid::MujocoPlant& plant) const {
  control::SwingFootState s;
  for (int f = 0; f < 2; ++f) {
    if (!feet_[f].swing) continue;
    s.active = true;
    s.target_step = feet_[f].target;
    s.position = plant.foot_pose(FootOfIndex(f)).position.head<2>();
    s.velocity = plant.foot_velocity(FootOfIndex(f)).head<2>();
  }
  return s;
}

PhysicsTick WholeBodyWalker::Tick(const humanoid::MujocoPlant& plant,
                                  const walk::FootstepPlan& plan,
                                  const humanoid::ContactReading& contacts) {
  PhysicsTick out;
  const double t = plant.t_s();
  // Which footstep each foot stands on, from the plan's start.
  for (int f = 0; f < 2; ++f) {
    if (feet_[f].landed_step >= 0) continue;
    for (int j = 0; j < std::min(2, plan.size()); ++j) {
      if (FootIndex(plan.steps[j].foot) == f) feet_[f].landed_step = j;
    }
  }
  // Lift-off when the plan's single support begins (and the other foot stands).
  const walk::SupportPhase phase = walk::PhaseAt(plan, t);
  if (!phase.double_support && phase.stance + 1 < plan.size()) {
    const int j = phase.stance;
    const int sf = FootIndex(walk::Other(plan.steps[j].foot));
    FootMode& m = feet_[sf];
    if (!m.swing && m.landed_step < j + 1 && !feet_[1 - sf].swing) {
      const humanoid::FootPose pose = plant.foot_pose(FootOfIndex(sf));
      m.swing = true;
      m.target = j + 1;
      m.t_lift_s = t;
      m.lift_position = pose.position;
      m.lift_yaw = pose.yaw_rad();
      planned_touchdown_s_ = phase.t_end_s;
      swing_ref_ = pose.position;
      swing_ref_v_.setZero();
      swing_ref_a_.setZero();
      Retarget(plan, t);
    }
  }
  // Touch-down: contact after the apex.
  for (int f = 0; f < 2; ++f) {
    FootMode& m = feet_[f];
    if (!m.swing) continue;
    const double total = std::max(planned_touchdown_s_ - m.t_lift_s, 1e-3);
    const double s = (t - m.t_lift_s) / total;
    if (s > 0.5 && contacts.in_contact[f]) {
      const humanoid::FootPose pose = plant.foot_pose(FootOfIndex(f));
      out.touchdown.happened = true;
      out.touchdown.step = m.target;
      out.touchdown.position = pose.position.head<2>();
      out.touchdown.yaw_rad = pose.yaw_rad();
      out.touchdown.commanded = plan.steps[m.target].position;
      out.touchdown.t_s = t;
      out.touchdown.t_lift_off_s = m.t_lift_s;
      out.touchdown.lift_off_position = m.lift_position.head<2>();
      out.touchdown.planned_t_s = planned_touchdown_s_;
      m.swing = false;
      m.landed_step = m.target;
    }
  }
  ComputeTargets(plant, plan, t);
  out.contacts = this->contacts();
  const model::Solution& sol = qp_.Solve(plant, out.contacts, targets_);
  last_contacts_ = out.contacts;
  last_solution_ = &sol;
  out.status = sol.status;
  out.solve_time_us = 1e6 * sol.timing.total_s;
  t_last_tick_s_ = t;
  return out;
}

void WholeBodyWalker::ComputeTargets(const humanoid::MujocoPlant& plant,
                                     const walk::FootstepPlan& plan, double t) {
  const mjModel* m = model_.mj();
  const mjData* d = plant.data();
  const WalkerSettings& k = settings_;
  // CoM: the LIP reference driven by the command, and feedback on its error.
  const double eta2 = lip_.eta() * lip_.eta();
  const double dt = t - t_last_tick_s_;
  const Eigen::Vector2d z_cmd = command_.zmp + command_.zmp_velocity * (t - t_command_s_);
  if (dt > 0) {
    cdot_ref_ += dt * eta2 * (c_ref_ - z_cmd);
    c_ref_ += dt * cdot_ref_;
  }
  const Eigen::Vector3d c = plant.com(), cdot = plant.com_velocity();
  targets_.com_acceleration.head<2>() = eta2 * (c_ref_ - z_cmd) +
                                        k.com_kp_per_s2 * (c_ref_ - c.head<2>()) +
                                        k.com_kd_per_s * (cdot_ref_ - cdot.head<2>());
  targets_.com_acceleration.z() =
      k.height_kp_per_s2 * (lip_.com_height_m - c.z()) - k.height_kd_per_s * cdot.z();

  // Swing sole.
  targets_.swing_acceleration.setZero();
  for (int f = 0; f < 2; ++f) {
    const FootMode& fm = feet_[f];
    if (!fm.swing) continue;
    const double total = std::max(planned_touchdown_s_ - fm.t_lift_s, 1e-3);
    const double s = (t - fm.t_lift_s) / total;
    Eigen::Vector2d xy, vxy, axy;
    swing_xy_.Eval(t - t_swing_plan_s_, &xy, &vxy, &axy);
    double z, vz, az;
    if (s < 1.0) {
      double dz, d2z;
      SwingHeight(s, k.swing_apex_m, &z, &dz, &d2z);
      vz = dz / total;
      az = d2z / (total * total);
    } else {  // late: keep sinking until the contact is felt
      z = -k.late_descent_mps * (t - planned_touchdown_s_);
      vz = -k.late_descent_mps;
      az = 0;
    }
    swing_ref_ << xy, z;
    swing_ref_v_ = vxy;
    swing_ref_a_ = axy;
    const double target_yaw = fm.target < plan.size() ? plan.steps[fm.target].yaw_rad : fm.lift_yaw;
    double b, db, d2b;
    MinimumJerk(s, &b, &db, &d2b);
    const double yaw = fm.lift_yaw + b * (target_yaw - fm.lift_yaw);
    const double yaw_rate = s < 1.0 ? (target_yaw - fm.lift_yaw) * db / total : 0.0;
    const humanoid::FootPose pose = plant.foot_pose(FootOfIndex(f));
    const Eigen::Matrix<double, 6, 1> vel = plant.foot_velocity(FootOfIndex(f));
    const Eigen::Vector3d v_ref(vxy.x(), vxy.y(), vz), a_ref(axy.x(), axy.y(), az);
    targets_.swing_acceleration.head<3>() = a_ref + k.swing_kp_per_s2 * (swing_ref_ - pose.position) +
                                            k.swing_kd_per_s * (v_ref - vel.head<3>());
    targets_.swing_acceleration.tail<3>() =
        k.swing_kp_per_s2 * OrientationError(Yaw(yaw), pose.rotation) +
        k.swing_kd_per_s * (Eigen::Vector3d(0, 0, yaw_rate) - vel.tail<3>());
  }

  // Torso upright, facing the feet's mean yaw.
  const double yl = plant.foot_pose(walk::Foot::kLeft).yaw_rad();
  const double yr = plant.foot_pose(walk::Foot::kRight).yaw_rad();
  const double yaw = std::atan2(std::sin(yl) + std::sin(yr), std::cos(yl) + std::cos(yr));
  const int torso = model_.torso_body();
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> r_torso(d->xmat + 9 * torso);
  mjtNum v6[6];
  mj_objectVelocity(m, d, mjOBJ_BODY, torso, v6, 0);
  const Eigen::Vector3d omega(v6[0], v6[1], v6[2]);
  targets_.torso_angular_acceleration =
      k.torso_kp_per_s2 * OrientationError(Yaw(yaw), r_torso) - k.torso_kd_per_s * omega;

  // Posture.
  for (int a = 0; a < model_.nu(); ++a) {
    const int joint = m->actuator_trnid[2 * a];
    const double q = d->qpos[m->jnt_qposadr[joint]], qd = d->qvel[m->jnt_dofadr[joint]];
    targets_.joint_acceleration[a] =
        k.posture_kp_per_s2 * (q_nominal_[a] - q) - k.posture_kd_per_s * qd;
  }
}

}  // namespace steplab::wholebody
