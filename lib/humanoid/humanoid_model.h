// steplab's HRP-4-class humanoid (hrp4_class.xml, docs/humanoid.md) as
// MuJoCo loads it: the model, the indices the plant and the whole-body QP
// use (feet, sole corners, torso, actuated joints), and the LIP parameters
// the controllers take from it (mass, CoM height of the walking posture).
// Immutable once loaded; MujocoPlant (mujoco_plant.h) holds the state.
#ifndef STEPLAB_HUMANOID_HUMANOID_MODEL_H_
#define STEPLAB_HUMANOID_HUMANOID_MODEL_H_

#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

#include "walk/footstep_plan.h"
#include "walk/robot.h"

namespace steplab::humanoid {

// Sole corners per foot: the four contact spheres (hrp4_class.xml).
inline constexpr int kCornersPerFoot = 4;

// The feet as array indices (0 left, 1 right), as ContactReading and the
// whole-body QP store them.
inline int FootIndex(walk::Foot f) { return f == walk::Foot::kLeft ? 0 : 1; }
inline walk::Foot FootOfIndex(int i) { return i == 0 ? walk::Foot::kLeft : walk::Foot::kRight; }

// The model file of the source tree (or, installed, of share/steplab/models).
std::string DefaultModelPath();

struct FootIndices {
  int body = -1;       // the foot's body
  int sole_site = -1;  // centre of the sole, on the floor when flat [site]
  int ankle_site = -1, knee_site = -1, hip_site = -1;
  std::array<int, kCornersPerFoot> corner_geoms{};  // contact spheres
  // Corner contact points in the foot's frame (sphere centre minus its
  // radius along the foot's z: on the sole plane) [m].
  std::array<Eigen::Vector3d, kCornersPerFoot> corner_offsets;
  std::vector<int> dofs;  // dofs that move the foot: the base's 6 and the leg's 6
};

class HumanoidModel {
 public:
  // Loads an MJCF file. Throws scenario::InputError naming the file and
  // MuJoCo's message when it does not load or lacks a body, site, geom,
  // keyframe or actuator this code needs (names as in hrp4_class.xml).
  explicit HumanoidModel(const std::string& mjcf_path = DefaultModelPath());
  ~HumanoidModel();
  HumanoidModel(const HumanoidModel&) = delete;
  HumanoidModel& operator=(const HumanoidModel&) = delete;

  const mjModel* mj() const { return model_; }
  const std::string& path() const { return path_; }
  int nv() const { return model_->nv; }
  int nu() const { return model_->nu; }
  double timestep_s() const { return model_->opt.timestep; }

  const FootIndices& foot(walk::Foot f) const { return feet_[FootIndex(f)]; }
  int pelvis_body() const { return pelvis_body_; }
  int torso_body() const { return torso_body_; }
  int head_site() const { return head_site_; }
  int floor_geom() const { return floor_geom_; }
  int walk_keyframe() const { return walk_key_; }
  // The dof each actuator drives (actuator order) and its torque limit [N·m].
  const std::vector<int>& actuated_dofs() const { return actuated_dofs_; }
  const Eigen::VectorXd& torque_limits_nm() const { return torque_limits_; }
  // Sole size of one foot (the rectangle of its corner contacts) [m].
  Eigen::Vector2d sole_size_m() const { return sole_size_; }

  double total_mass_kg() const { return total_mass_; }
  // CoM height above the soles in the walking posture (keyframe "walk") [m].
  double walking_com_height_m() const { return com_height_; }
  // The hips' lateral distance in that posture: the feet's, with soles flat
  // under the hips [m].
  double walking_foot_distance_m() const { return foot_distance_; }

  // `preset` with the LIP parameters the model gives: mass and CoM height
  // (and so η). The ZMP box, kinematic box and timing stay the preset's
  // (controller settings); throws std::invalid_argument when the sole is
  // smaller than the preset's ZMP box d_z (the ZMP constraint would allow
  // a CoP the feet cannot make).
  walk::RobotParams LipParams(const walk::RobotParams& preset) const;

 private:
  int Id(int type, const std::string& name, const char* what) const;

  std::string path_;
  mjModel* model_ = nullptr;
  std::array<FootIndices, 2> feet_;
  int pelvis_body_ = -1, torso_body_ = -1, head_site_ = -1, floor_geom_ = -1, walk_key_ = -1;
  std::vector<int> actuated_dofs_;
  Eigen::VectorXd torque_limits_;
  Eigen::Vector2d sole_size_ = Eigen::Vector2d::Zero();
  double total_mass_ = 0, com_height_ = 0, foot_distance_ = 0;
};

}  // namespace steplab::humanoid

#endif  // STEPLAB_HUMANOID_HUMANOID_MODEL_H_
