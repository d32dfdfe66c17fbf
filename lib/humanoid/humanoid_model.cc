#include "humanoid/humanoid_model.h"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "scenario/input_error.h"

namespace steplab::humanoid {
namespace {

const char* const kFootPrefix[2] = {"l_", "r_"};

}  // namespace

std::string DefaultModelPath() {
  const std::string source = std::string(STEPLAB_HUMANOID_SOURCE_DIR) + "/hrp4_class.xml";
  if (std::filesystem::exists(source)) return source;
  return std::string(STEPLAB_HUMANOID_INSTALL_DIR) + "/hrp4_class.xml";
}

int HumanoidModel::Id(int type, const std::string& name, const char* what) const {
  const int id = mj_name2id(model_, type, name.c_str());
  if (id < 0) {
    throw scenario::InputError(path_ + ": the model has no " + what + " '" + name +
                               "' (steplab's humanoid needs the names of hrp4_class.xml)");
  }
  return id;
}

HumanoidModel::HumanoidModel(const std::string& mjcf_path) : path_(mjcf_path) {
  if (!std::filesystem::exists(mjcf_path)) {
    throw scenario::InputError(mjcf_path + ": no such model file");
  }
  char error[1000] = "";
  model_ = mj_loadXML(mjcf_path.c_str(), nullptr, error, sizeof(error));
  if (model_ == nullptr) {
    throw scenario::InputError(mjcf_path + ": MuJoCo could not load the model: " + error);
  }
  try {
    pelvis_body_ = Id(mjOBJ_BODY, "pelvis", "body");
    torso_body_ = Id(mjOBJ_BODY, "torso", "body");
    head_site_ = Id(mjOBJ_SITE, "head", "site");
    floor_geom_ = Id(mjOBJ_GEOM, "floor", "geom");
    walk_key_ = Id(mjOBJ_KEY, "walk", "keyframe");
    if (model_->jnt_type[0] != mjJNT_FREE || model_->nv < 6) {
      throw scenario::InputError(path_ + ": the first joint must be the pelvis's free joint");
    }
    for (int s = 0; s < 2; ++s) {
      const std::string p = kFootPrefix[s];
      FootIndices& f = feet_[s];
      f.body = Id(mjOBJ_BODY, p + "foot", "body");
      f.sole_site = Id(mjOBJ_SITE, p + "sole", "site");
      f.ankle_site = Id(mjOBJ_SITE, p + "ankle", "site");
      f.knee_site = Id(mjOBJ_SITE, p + "knee", "site");
      f.hip_site = Id(mjOBJ_SITE, p + "hip", "site");
      for (int k = 0; k < kCornersPerFoot; ++k) {
        const int g = Id(mjOBJ_GEOM, p + "sole_" + std::to_string(k), "geom");
        if (model_->geom_bodyid[g] != f.body || model_->geom_type[g] != mjGEOM_SPHERE) {
          throw scenario::InputError(path_ + ": geom '" + p + "sole_" + std::to_string(k) +
                                     "' must be a sphere of body '" + p + "foot'");
        }
        f.corner_geoms[k] = g;
        f.corner_offsets[k] = Eigen::Vector3d(model_->geom_pos[3 * g], model_->geom_pos[3 * g + 1],
                                              model_->geom_pos[3 * g + 2] - model_->geom_size[3 * g]);
      }
      // The dofs on the path from the foot to the root, root first.
      for (int d = model_->body_dofadr[f.body] + model_->body_dofnum[f.body] - 1; d >= 0;
           d = model_->dof_parentid[d]) {
        f.dofs.insert(f.dofs.begin(), d);
      }
    }
    const Eigen::Vector3d c0 = feet_[0].corner_offsets[0], c2 = feet_[0].corner_offsets[2];
    sole_size_ = Eigen::Vector2d(std::abs(c0.x() - c2.x()), std::abs(c0.y() - c2.y()));
    actuated_dofs_.resize(model_->nu);
    torque_limits_.resize(model_->nu);
    for (int a = 0; a < model_->nu; ++a) {
      if (model_->actuator_trntype[a] != mjTRN_JOINT || !model_->actuator_ctrllimited[a]) {
        throw scenario::InputError(path_ + ": actuator " + std::to_string(a) +
                                   " must be a torque motor on a joint with a ctrlrange");
      }
      actuated_dofs_[a] = model_->jnt_dofadr[model_->actuator_trnid[2 * a]];
      torque_limits_[a] = std::min(std::abs(model_->actuator_ctrlrange[2 * a]),
                                   std::abs(model_->actuator_ctrlrange[2 * a + 1]));
    }
    if (model_->nu != model_->nv - 6) {
      throw scenario::InputError(path_ + ": every joint but the free joint must be actuated (" +
                                 std::to_string(model_->nu) + " actuators, " +
                                 std::to_string(model_->nv - 6) + " joints)");
    }
    total_mass_ = mj_getTotalmass(model_);
    mjData* d = mj_makeData(model_);
    mj_resetDataKeyframe(model_, d, walk_key_);
    mj_forward(model_, d);
    const double sole_z = 0.5 * (d->site_xpos[3 * feet_[0].sole_site + 2] +
                                 d->site_xpos[3 * feet_[1].sole_site + 2]);
    com_height_ = d->subtree_com[3 * pelvis_body_ + 2] - sole_z;
    foot_distance_ = std::abs(d->site_xpos[3 * feet_[0].sole_site + 1] -
                              d->site_xpos[3 * feet_[1].sole_site + 1]);
    mj_deleteData(d);
  } catch (...) {
    mj_deleteModel(model_);
    throw;
  }
}

HumanoidModel::~HumanoidModel() { mj_deleteModel(model_); }

walk::RobotParams HumanoidModel::LipParams(const walk::RobotParams& preset) const {
  if (sole_size_.x() < preset.d_zx_m - 1e-12 || sole_size_.y() < preset.d_zy_m - 1e-12) {
    throw std::invalid_argument(path_ + ": the sole (" + std::to_string(sole_size_.x()) + " x " +
                                std::to_string(sole_size_.y()) +
                                " m) is smaller than the ZMP box d_z of the robot parameters");
  }
  walk::RobotParams p = preset;
  p.mass_kg = total_mass_;
  p.com_height_m = com_height_;
  return p;
}

}  // namespace steplab::humanoid
