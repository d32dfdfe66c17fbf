// The whole-body inverse-dynamics QP (docs/wholebody.md), solved every
// physics tick: the layer below both walking controllers that the seed
// assumes and never built (seed §2.3, footnote 3).
//
//   variables  q̈ (nv), contact forces at the 4 sole corners of each foot in
//              contact (3 each, world frame), joint torques τ (nu)
//   dynamics   M(q) q̈ + h(q, q̇) = Sᵀ τ + Σ_c J_c(q)ᵀ f_c      (nv rows)
//   contact    f_c,z ≥ 0 and the linearised friction pyramid
//              |f_c,x| ≤ μ f_c,z, |f_c,y| ≤ μ f_c,z (seed Eq. 30, C_f F ≤ 0);
//              each stance sole does not accelerate:
//              J_foot q̈ + J̇_foot q̇ = −k_d v_foot                 (6 rows/foot)
//   limits     |τ_i| ≤ τ_max,i
//   costs      ½ Σ_task w_task ‖J_task q̈ + J̇_task q̇ − a*_task‖²:
//              CoM acceleration (from the LIP command), swing-sole pose,
//              torso orientation, posture; plus small regularisation of f, τ.
//
// One model::Problem per contact set (both feet, left only, right only),
// built once at construction with fixed sparsity (the kinematic tree's: M's
// entries between a dof and its ancestors, a corner's Jacobian over the dofs
// that move its foot); Update writes the values in place and the solver is
// made once per contact set, so nothing is rebuilt or allocated per tick.
#ifndef STEPLAB_WHOLEBODY_WHOLEBODY_QP_H_
#define STEPLAB_WHOLEBODY_WHOLEBODY_QP_H_

#include <Eigen/Dense>
#include <array>
#include <memory>
#include <string>

#include "humanoid/humanoid_model.h"
#include "humanoid/mujoco_plant.h"
#include "model/problem.h"
#include "model/solution.h"
#include "model/solver.h"
#include "model/solver_options.h"

namespace steplab::wholebody {

// Which soles are in contact (and so carry forces and must not accelerate).
enum class ContactSet { kBoth = 0, kLeft = 1, kRight = 2 };
inline constexpr int kNumContactSets = 3;
const char* ToString(ContactSet set);
bool InContact(ContactSet set, walk::Foot foot);

struct WholeBodyQpSettings {
  double friction_coefficient = 0.7;  // μ of the pyramid (the floor's is 1.0)
  double stance_damping_per_s = 20;   // k_d of the stance-sole condition
  // Task weights (dimensionless relative weights of squared accelerations).
  // Chosen on the seed's nominal walk, both controllers, for tracking:
  // the CoM acceleration error and the landing error, over com {10, 100} ×
  // swing {10, 100} × torso {1, 10, 100} (docs/humanoid.md, "Task weights").
  double com_weight = 100.0;
  double swing_weight = 100.0;
  double torso_weight = 10.0;
  double posture_weight = 0.01;
  double force_regularization = 1e-5;   // per N²
  double torque_regularization = 1e-6;  // per (N·m)²
};

// The task accelerations of one tick (world frame).
struct WholeBodyTargets {
  Eigen::Vector3d com_acceleration = Eigen::Vector3d::Zero();  // c̈* [m/s²]
  // The swing sole (single support only): [linear; angular] acceleration.
  Eigen::Matrix<double, 6, 1> swing_acceleration = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Vector3d torso_angular_acceleration = Eigen::Vector3d::Zero();  // [rad/s²]
  Eigen::VectorXd joint_acceleration;  // posture task, nu entries [rad/s²]
};

class WholeBodyQp {
 public:
  // Makes the three problems and one solver for each (solvers::MakeSolver:
  // unknown names and bad options throw std::invalid_argument here).
  WholeBodyQp(const humanoid::HumanoidModel& model, const WholeBodyQpSettings& settings,
              const std::string& solver = "auto", const model::SolverOptions& options = {});
  ~WholeBodyQp();

  // Writes this tick's values from the plant's state (mass matrix, bias
  // forces, Jacobians and their rates, by finite differences of the
  // Jacobians over the previous call) and solves the contact set's problem.
  // Returns the solution; torques() holds τ when it succeeded (else the
  // last successful τ: the caller decides what a failure means and counts it).
  const model::Solution& Solve(const humanoid::MujocoPlant& plant, ContactSet contacts,
                               const WholeBodyTargets& targets);

  const Eigen::VectorXd& torques() const { return torques_; }
  // Contact forces of the last solve, per foot and corner (zero off contact).
  const Eigen::Vector3d& contact_force(walk::Foot foot, int corner) const;
  model::Problem& problem(ContactSet set);
  const WholeBodyQpSettings& settings() const { return settings_; }
  // Writes the problem of `set` for the plant's current state without
  // solving it (export-qp, tests).
  model::Problem& Update(const humanoid::MujocoPlant& plant, ContactSet set,
                         const WholeBodyTargets& targets);

 private:
  struct Phase;
  void BuildPhase(ContactSet set);
  void ComputeKinematics(const humanoid::MujocoPlant& plant);

  const humanoid::HumanoidModel& model_;
  WholeBodyQpSettings settings_;
  std::string solver_name_;
  model::SolverOptions options_;
  std::array<std::unique_ptr<Phase>, kNumContactSets> phases_;

  // Per-tick quantities (preallocated).
  int nv_, nu_;
  Eigen::MatrixXd mass_;  // M (nv × nv)
  Eigen::VectorXd bias_;  // h − passive forces
  Eigen::VectorXd neg_bias_;  // −bias_, the dynamics rows' bounds
  Eigen::VectorXd qvel_;
  // Jacobians: CoM (3 × nv), soles (6 × nv: linear; angular), torso angular
  // (3 × nv), corners (3 × nv each), and their previous values.
  Eigen::MatrixXd jac_com_, jac_com_prev_, jac_torso_, jac_torso_prev_;
  std::array<Eigen::MatrixXd, 2> jac_sole_, jac_sole_prev_;
  std::array<std::array<Eigen::MatrixXd, humanoid::kCornersPerFoot>, 2> jac_corner_;
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> mj_jacp_, mj_jacr_;
  Eigen::Vector3d com_bias_, torso_bias_;  // J̇ q̇
  std::array<Eigen::Matrix<double, 6, 1>, 2> sole_bias_;
  std::array<Eigen::Matrix<double, 6, 1>, 2> sole_velocity_;
  double prev_time_s_ = 0;
  bool have_prev_ = false;
  Eigen::VectorXd torques_;
  std::array<std::array<Eigen::Vector3d, humanoid::kCornersPerFoot>, 2> forces_;
  // Scratch for task Hessians and gradients.
  Eigen::MatrixXd hessian_;
  Eigen::VectorXd gradient_;
};

}  // namespace steplab::wholebody

#endif  // STEPLAB_WHOLEBODY_WHOLEBODY_QP_H_
