// The IS-MPC quadratic program [IS-MPC §IV] (formulations.md §2) over the
// modelling layer (model/problem.h). Built once for a horizon size; every
// tick Update() writes the values of the tick into the same structure.
//
// Variables (blocks):
//   zmp_velocity_x, zmp_velocity_y   ẋ_z^{k+i}, ẏ_z^{k+i}, i = 0..C−1   [m/s]
//   footstep_x, footstep_y           the adaptable footsteps, slot s = plan
//                                    index layout.first_adaptable() + s   [m]
//   zmp_x, zmp_y (sparse only)       x_z^{k+i}, y_z^{k+i}, i = 1..C      [m]
// The footstep blocks have max_footsteps slots; slots not used this tick are
// pinned by their bounds (lower = upper = the candidate position, where the
// footstep cost is zero) and enter no constraint with a nonzero coefficient.
//
// Terms:
//   cost  "zmp_velocity_effort"  Σ_i (ẋ_z^{k+i})² + (ẏ_z^{k+i})²
//   cost  "footstep_tracking"    β Σ_j ‖p_f^j − p̂_f^j‖²  (p̂: the nominal plan)
//   rows  "zmp_box"      2C: −d_z/2 ≤ R(θ_i)ᵀ(p_z^{k+i} − c_i) ≤ d_z/2, i = 1..C
//                        (c_i the moving box centre, horizon.h; the rotation
//                        couples x and y; condensed: p_z^{k+i} = p_z^k + δΣ_{l<i} u_l)
//   rows  "kinematic"    2F: −d_a/2 ≤ R(θ_{j−1})ᵀ(p_f^j − p_f^{j−1}) − (0, ±ℓ) ≤ d_a/2
//   rows  "stability"    2: stability_constraint.h, x then y (equalities)
//   rows  "zmp_dynamics" 2C, sparse only: x_z^{k+i+1} − x_z^{k+i} − δ ẋ_z^{k+i} = 0
// Both formulations have the same minimiser (tests/ismpc).
//
// Extension: problem() is the model::Problem; a user may add blocks and terms
// after construction (they keep their own values; IsmpcController calls a
// hook each tick to update them). Update() only touches the terms above.
#ifndef STEPLAB_ISMPC_ISMPC_PROBLEM_H_
#define STEPLAB_ISMPC_ISMPC_PROBLEM_H_

#include <Eigen/Dense>

#include "ismpc/horizon.h"
#include "ismpc/ismpc_settings.h"
#include "ismpc/stability_constraint.h"
#include "model/problem.h"
#include "model/solution.h"
#include "walk/footstep_plan.h"
#include "walk/robot.h"

namespace steplab::ismpc {

struct IsmpcProblemConfig {
  int control_samples = 160;  // C
  int max_footsteps = 4;      // footstep block size
  double delta_s = 0.01;
  double beta = 1e7;
  Formulation formulation = Formulation::kCondensed;
  walk::RobotParams robot;    // d_z, d_a, ℓ
};

struct IsmpcBlocks {
  model::BlockId zmp_velocity_x = -1, zmp_velocity_y = -1;
  model::BlockId footstep_x = -1, footstep_y = -1;
  model::BlockId zmp_x = -1, zmp_y = -1;  // sparse only
};

// The data of one tick.
struct IsmpcTick {
  const HorizonLayout* layout = nullptr;
  const walk::FootstepPlan* plan = nullptr;     // current positions of all feet
  const walk::FootstepPlan* nominal = nullptr;  // candidate footsteps p̂
  const StabilityConstraint* stability = nullptr;
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();  // x_z^k
};

class IsmpcProblem {
 public:
  // Throws std::invalid_argument on bad sizes.
  explicit IsmpcProblem(const IsmpcProblemConfig& config);

  // Writes the tick's values (coefficients, bounds, linear terms). No allocation.
  void Update(const IsmpcTick& tick);

  model::Problem& problem() { return problem_; }
  const model::Problem& problem() const { return problem_; }
  const IsmpcBlocks& blocks() const { return blocks_; }
  const IsmpcProblemConfig& config() const { return config_; }

  // An initial point consistent with the formulation: ZMP velocities u (C
  // per axis), the footstep slots from the tick's plan, ZMP samples
  // integrated from x_z^k (sparse). Used for warm starts / fallbacks.
  void SetInitialGuess(const IsmpcTick& tick, const Eigen::VectorXd& ux,
                       const Eigen::VectorXd& uy);

 private:
  void BuildStructure();
  void UpdateZmpBox(const IsmpcTick& tick);
  void UpdateKinematic(const IsmpcTick& tick);
  void UpdateFootstepCost(const IsmpcTick& tick);

  IsmpcProblemConfig config_;
  model::Problem problem_;
  IsmpcBlocks blocks_;
  // Per-sample data of the tick (size C): rotation, slots and data centre.
  Eigen::VectorXd cos_, sin_, wa_, wb_;
  Eigen::VectorXi slot_a_, slot_b_;
  Eigen::Matrix2Xd data_centre_;
  // Bound buffers (no allocation per tick).
  Eigen::VectorXd zmp_lo_, zmp_hi_, kin_lo_, kin_hi_, f_lo_, f_hi_, fx_ref_, fy_ref_, q_f_;
  Eigen::VectorXd dyn_rhs_, z_guess_;
};

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_ISMPC_PROBLEM_H_
