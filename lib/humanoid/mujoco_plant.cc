#include "humanoid/mujoco_plant.h"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace steplab::humanoid {
namespace {

Eigen::Map<const Eigen::Vector3d> Vec3(const mjtNum* p) { return Eigen::Map<const Eigen::Vector3d>(p); }

}  // namespace

double FootPose::yaw_rad() const { return std::atan2(rotation(1, 0), rotation(0, 0)); }

MujocoPlant::MujocoPlant(const HumanoidModel& model)
    : model_(model), data_(mj_makeData(model.mj())) {
  if (model.mj()->opt.integrator != mjINT_EULER) {
    throw std::invalid_argument(model.path() + ": option integrator: expected Euler (the plant "
                                "steps with mj_Euler)");
  }
}

MujocoPlant::~MujocoPlant() { mj_deleteData(data_); }

void MujocoPlant::Reset(double t_s, const walk::Footstep& left, const walk::Footstep& right) {
  const mjModel* m = model_.mj();
  mj_resetDataKeyframe(m, data_, model_.walk_keyframe());
  mj_forward(m, data_);
  // The keyframe's feet midpoint and its offset from the pelvis.
  const FootPose l = foot_pose(walk::Foot::kLeft), r = foot_pose(walk::Foot::kRight);
  const Eigen::Vector3d mid_key = 0.5 * (l.position + r.position);
  const double yaw = 0.5 * (left.yaw_rad + right.yaw_rad);
  const Eigen::Vector2d mid = 0.5 * (left.position + right.position);
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Vector3d base(data_->qpos[0], data_->qpos[1], data_->qpos[2]);
  base = turn * (base - mid_key);
  data_->qpos[0] = mid.x() + base.x();
  data_->qpos[1] = mid.y() + base.y();
  data_->qpos[2] = base.z();  // soles on the floor (z = 0)
  const Eigen::Quaterniond q(turn);
  data_->qpos[3] = q.w();
  data_->qpos[4] = q.x();
  data_->qpos[5] = q.y();
  data_->qpos[6] = q.z();
  data_->time = t_s;
  mju_zero(data_->qvel, m->nv);
  mju_zero(data_->ctrl, m->nu);
  mj_forward(m, data_);
  mj_subtreeVel(m, data_);
}

void MujocoPlant::Step(const Eigen::VectorXd& torques_nm, const Eigen::Vector2d& push_n) {
  const mjModel* m = model_.mj();
  for (int a = 0; a < m->nu; ++a) data_->ctrl[a] = torques_nm[a];
  const int torso = model_.torso_body();
  mjtNum* f = data_->xfrc_applied + 6 * torso;
  const Eigen::Vector3d force(push_n.x(), push_n.y(), 0.0);
  // xfrc_applied acts at the body's CoM (xipos): add the moment of the force
  // about it so that its line passes through the whole-body CoM.
  const Eigen::Vector3d arm = com() - Vec3(data_->xipos + 3 * torso);
  const Eigen::Vector3d moment = arm.cross(force);
  for (int i = 0; i < 3; ++i) {
    f[i] = force[i];
    f[3 + i] = moment[i];
  }
  // mj_step without its position and velocity stages, which the forward pass
  // at the end of the last step (or Reset) computed for this same state:
  // only the new torques and push change, so actuation, acceleration and
  // constraint forces are recomputed, then integrated. Then the forward pass
  // at the new state, so that every reading (and the next step) is of it.
  mj_forwardSkip(m, data_, mjSTAGE_VEL, 0);
  mj_Euler(m, data_);
  mj_forward(m, data_);
  mj_subtreeVel(m, data_);
}

Eigen::Vector3d MujocoPlant::com() const {
  return Vec3(data_->subtree_com + 3 * model_.pelvis_body());
}

Eigen::Vector3d MujocoPlant::com_velocity() const {
  return Vec3(data_->subtree_linvel + 3 * model_.pelvis_body());
}

FootPose MujocoPlant::foot_pose(walk::Foot f) const {
  const int site = model_.foot(f).sole_site;
  FootPose p;
  p.position = Vec3(data_->site_xpos + 3 * site);
  p.rotation = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data_->site_xmat +
                                                                              9 * site);
  return p;
}

Eigen::Matrix<double, 6, 1> MujocoPlant::foot_velocity(walk::Foot f) const {
  mjtNum v[6];  // [angular; linear] in world orientation (flg_local 0)
  mj_objectVelocity(model_.mj(), data_, mjOBJ_SITE, model_.foot(f).sole_site, v, 0);
  Eigen::Matrix<double, 6, 1> out;
  out << v[3], v[4], v[5], v[0], v[1], v[2];
  return out;
}

double MujocoPlant::torso_tilt_rad() const {
  const double zz = data_->xmat[9 * model_.torso_body() + 8];
  return std::acos(std::max(-1.0, std::min(1.0, zz)));
}

ContactReading MujocoPlant::ReadContacts() const {
  const mjModel* m = model_.mj();
  ContactReading r;
  double moment_x = 0, moment_y = 0, fz_total = 0;
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    const int other = c.geom1 == model_.floor_geom() ? c.geom2
                      : c.geom2 == model_.floor_geom() ? c.geom1
                                                        : -1;
    if (other < 0) continue;
    mjtNum local[6];
    mj_contactForce(m, data_, i, local);
    // Contact frame rows: normal, tangent 1, tangent 2 (frame stored row-wise).
    Eigen::Vector3d world = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) world += local[k] * Vec3(c.frame + 3 * k);
    // The force on the robot: the normal points from geom1 to geom2.
    if (c.geom2 == model_.floor_geom()) world = -world;
    r.total_force_n += world;
    // Any geom of a foot's body is the foot (the corners are made to touch;
    // a tilted foot may touch with its sole box too).
    int foot = -1;
    for (int s = 0; s < 2; ++s) {
      if (m->geom_bodyid[other] == model_.foot(FootOfIndex(s)).body) {
        foot = s;
      }
    }
    if (foot < 0) {
      r.non_foot_contact = true;
      r.non_foot_geom = other;
      continue;
    }
    r.normal_force_n[foot] += world.z();
    moment_x += c.pos[0] * world.z();
    moment_y += c.pos[1] * world.z();
    fz_total += world.z();
  }
  for (int s = 0; s < 2; ++s) r.in_contact[s] = r.normal_force_n[s] > kContactForceThreshold_n;
  if (fz_total > kContactForceThreshold_n) {
    r.cop = Eigen::Vector2d(moment_x / fz_total, moment_y / fz_total);
    r.cop_valid = true;
  }
  return r;
}

Eigen::Vector3d MujocoPlant::site_position(int site) const {
  return Vec3(data_->site_xpos + 3 * site);
}

Eigen::Vector3d MujocoPlant::corner_position(walk::Foot f, int k) const {
  // Offsets are in the foot body's frame.
  const FootIndices& fi = model_.foot(f);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rotation(data_->xmat +
                                                                               9 * fi.body);
  return Vec3(data_->xpos + 3 * fi.body) + rotation * fi.corner_offsets[k];
}

}  // namespace steplab::humanoid
