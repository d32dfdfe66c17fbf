// The humanoid in MuJoCo (docs/humanoid.md): the state, one physics step with
// the joint torques and a push, and what the controllers and the verdict
// measure — CoM, CoM velocity, DCM, the centre of pressure from the contact
// forces, foot poses, torso tilt, contacts of bodies other than the feet.
// Contacts are MuJoCo's (no kinematic foot pinning). Nothing allocates after
// construction.
#ifndef STEPLAB_HUMANOID_MUJOCO_PLANT_H_
#define STEPLAB_HUMANOID_MUJOCO_PLANT_H_

#include <mujoco/mujoco.h>

#include <Eigen/Dense>

#include "humanoid/humanoid_model.h"
#include "walk/footstep_plan.h"

namespace steplab::humanoid {

// A foot counts as touching the floor above this normal force [N].
inline constexpr double kContactForceThreshold_n = 5.0;

struct ContactReading {
  // Per foot (0 left, 1 right): total normal force [N] and whether it is
  // above kContactForceThreshold_n.
  double normal_force_n[2] = {0, 0};
  bool in_contact[2] = {false, false};
  // Centre of pressure of all foot contacts on the floor (z = 0) [m];
  // valid when the total normal force is above the threshold.
  Eigen::Vector2d cop = Eigen::Vector2d::Zero();
  bool cop_valid = false;
  Eigen::Vector3d total_force_n = Eigen::Vector3d::Zero();  // all contacts, world
  // A geom of a body other than the feet touches the floor (a fall).
  bool non_foot_contact = false;
  int non_foot_geom = -1;
};

// Pose of a foot: the sole centre [m] and the foot's rotation.
struct FootPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double yaw_rad() const;
};

class MujocoPlant {
 public:
  // Throws std::invalid_argument unless the model integrates with Euler.
  explicit MujocoPlant(const HumanoidModel& model);
  ~MujocoPlant();
  MujocoPlant(const MujocoPlant&) = delete;
  MujocoPlant& operator=(const MujocoPlant&) = delete;

  // The walking posture (keyframe "walk"), at rest, placed and turned so
  // that the feet are centred on `left` and `right` (their mean yaw), the
  // soles on the floor; time t_s.
  void Reset(double t_s, const walk::Footstep& left, const walk::Footstep& right);
  // One physics step (model timestep) with joint torques (actuator order,
  // clamped by MuJoCo to the ctrlrange: the whole-body QP's bounds keep them
  // inside) and a horizontal push applied at the CoM [N]: the torso carries
  // it (xfrc_applied) with the moment that puts its line of action through
  // the whole-body CoM. Reuses the position and velocity stages of the
  // current state, which Reset and Step leave computed: after writing qpos
  // or qvel through data(), call mj_forward first.
  void Step(const Eigen::VectorXd& torques_nm, const Eigen::Vector2d& push_n);

  const HumanoidModel& model() const { return model_; }
  mjData* data() { return data_; }
  const mjData* data() const { return data_; }
  double t_s() const { return data_->time; }

  Eigen::Vector3d com() const;           // [m]
  Eigen::Vector3d com_velocity() const;  // [m/s] (mj_subtreeVel after each step)
  FootPose foot_pose(walk::Foot f) const;
  // Linear and angular velocity of the sole centre, world [m/s, rad/s].
  Eigen::Matrix<double, 6, 1> foot_velocity(walk::Foot f) const;
  // Angle between the torso's z axis and the vertical [rad].
  double torso_tilt_rad() const;
  ContactReading ReadContacts() const;
  // A named point of the body for figures (skeleton.csv) [m].
  Eigen::Vector3d site_position(int site) const;
  Eigen::Vector3d corner_position(walk::Foot f, int k) const;

 private:
  const HumanoidModel& model_;
  mjData* data_;
};

}  // namespace steplab::humanoid

#endif  // STEPLAB_HUMANOID_MUJOCO_PLANT_H_
