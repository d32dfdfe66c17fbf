// The IS-MPC quadratic program [Scianca et al., "MPC for Humanoid Gait
// Generation: Stability and Feasibility", T-RO 2020, §IV] (formulations.md
// §2) over the modelling layer (model/problem.h). Built once for a horizon
// size; every tick Update() writes the values of the tick into the same
// structure. Coordinates are whatever frame the caller gives:
// IsmpcController passes everything in the current support foot's frame
// (support_frame.h), so the QP's values do not grow with the distance walked.
//
// IsmpcProblem owns the formulation config.formulation names, through the
// IsmpcFormulation interface (ismpc_formulation.h), and forwards to it.
// Three formulations (ismpc_settings.h), one class each, with the same
// minimiser in the ZMP velocities u, the ZMP samples and the footsteps f
// (tests/ismpc):
//
//                     condensed            sparse               offset
//   class             CondensedFormulation SparseFormulation    OffsetFormulation
//                     condensed_formulation.h, sparse_formulation.h, offset_formulation.h
//   variables         u, f                 u, f, z              v, f
//   ZMP velocity      u (variables)        u (variables)        (z_{i+1} − z_i)/δ
//   ZMP samples z_i   z_0 + δΣ_{l<i} u_l   z (variables)        c_i(f) + R(θ_i) v_i
//   ZMP box           2C rows over u, f    2C rows over z, f    bounds of v
//   integration       —                    2C equality rows     —
//   effort P          2I                   2I                   block-tridiagonal + f arrow
// condensed and sparse share their terms over u (zmp_velocity_formulation.h);
// all three share the footstep cost, the kinematic rows, the per-sample box
// data and the extension (ismpc_formulation.h). ZmpVelocities() returns u
// for any of them.
//
// Variables (blocks):
//   zmp_velocity_x, zmp_velocity_y   ẋ_z^{k+i}, ẏ_z^{k+i}, i = 0..C−1   [m/s]
//                                    (condensed, sparse)
//   footstep_x, footstep_y           the adaptable footsteps, slot s = plan
//                                    index layout.first_adaptable() + s   [m]
//   zmp_x, zmp_y (sparse only)       x_z^{k+i}, y_z^{k+i}, i = 1..C      [m]
//   zmp_offset_x, zmp_offset_y       v_i = R(θ_i)ᵀ(p_z^{k+i} − c_i), i = 1..C, the
//     (offset only)                  ZMP in the frame of its moving box [m];
//                                    their bounds ±d_z/2 (the sample's half
//                                    extents) ARE the ZMP box constraints
// The footstep blocks have max_footsteps slots; slots not used this tick are
// pinned by their bounds (lower = upper = the candidate position, where the
// footstep cost is zero) and enter no constraint with a nonzero coefficient.
//
// Terms:
//   cost  "zmp_velocity_effort"  Σ_i (ẋ_z^{k+i})² + (ẏ_z^{k+i})²; offset: the
//                        same sum with u_i = (z_{i+1} − z_i)/δ, z_0 = x_z^k and
//                        z_i = c_i(f) + R(θ_i) v_i, a quadratic in (v, f) whose
//                        constant makes the objective equal the others'
//   cost  "footstep_tracking"    β Σ_j ‖p_f^j − p̂_f^j‖²  (p̂: the nominal plan)
//   rows  "zmp_box"      2C, condensed and sparse:
//                        −d_z/2 ≤ R(θ_i)ᵀ(p_z^{k+i} − c_i) ≤ d_z/2, i = 1..C
//                        (c_i the moving box centre, horizon.h; the rotation
//                        couples x and y; condensed: p_z^{k+i} = p_z^k + δΣ_{l<i} u_l)
//   rows  "kinematic"    2F: −d_a/2 ≤ R(θ_{j−1})ᵀ(p_f^j − p_f^{j−1}) − (0, ±ℓ) ≤ d_a/2;
//                        slot 0 (p_f^{j−1} data): its bounds intersected with
//                        the swing foot's reach box tick.reach (step_reach.h)
//                        when active; per axis, when the two do not overlap,
//                        the bound collapses to the reachable point nearest
//                        the kinematic box (the foot cannot be elsewhere)
//   rows  "stability"    2: stability_constraint.h, x then y (equalities);
//                        offset: Σ_i c_i (z_{i+1} − z_i) = δ · rhs, over (v, f)
//   rows  "zmp_dynamics" 2C, sparse only: x_z^{k+i+1} − x_z^{k+i} − δ ẋ_z^{k+i} = 0
//
// The terms above are sealed (model::Problem::SealTerms): the non-const
// lookups by name refuse them; they are read through a const Problem&.
//
// Extension, two ways:
//  * formulation-independent (quantities.h, user_constraint.h): Expression()
//    gives the ZMP, ZMP velocity, CoM, CoM velocity and DCM at a horizon
//    sample and the adaptable footsteps as affine maps of the decision
//    vector in whichever formulation this is; AddLinearConstraint bounds
//    them, with bounds that may be Parameters set between ticks. Every
//    Update re-syncs them (no hook, no allocation).
//  * raw: problem() is the model::Problem; a user may add blocks and terms
//    after construction (they keep their own values; IsmpcController calls a
//    hook each tick to update them). Such terms are formulation-specific.
// Update() touches only the terms above and the user constraints.
#ifndef STEPLAB_ISMPC_ISMPC_PROBLEM_H_
#define STEPLAB_ISMPC_ISMPC_PROBLEM_H_

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "ismpc/ismpc_formulation.h"

namespace steplab::ismpc {

class IsmpcProblem {
 public:
  // The formulation config.formulation names (MakeIsmpcFormulation).
  // Throws std::invalid_argument on bad sizes.
  explicit IsmpcProblem(const IsmpcProblemConfig& config);

  // The formulation behind the interface; every call below is its.
  IsmpcFormulation& formulation() { return *formulation_; }
  const IsmpcFormulation& formulation() const { return *formulation_; }

  // See IsmpcFormulation (ismpc_formulation.h) for each.
  void Update(const IsmpcTick& tick) { formulation_->Update(tick); }
  model::Problem& problem() { return formulation_->problem(); }
  const model::Problem& problem() const { return formulation_->problem(); }
  const IsmpcBlocks& blocks() const { return formulation_->blocks(); }
  const IsmpcProblemConfig& config() const { return formulation_->config(); }
  void SetInitialGuess(const IsmpcTick& tick, const Eigen::VectorXd& ux,
                       const Eigen::VectorXd& uy) {
    formulation_->SetInitialGuess(tick, ux, uy);
  }
  void ZmpVelocities(const model::Solution& solution, const IsmpcTick& tick, Eigen::VectorXd* ux,
                     Eigen::VectorXd* uy) const {
    formulation_->ZmpVelocities(solution, tick, ux, uy);
  }

  // ---- extension over formulation-independent quantities -------------------
  const AffineExpression& Expression(const Quantity& q) { return formulation_->Expression(q); }
  Parameter& AddParameter(const std::string& name, double value) {
    return formulation_->AddParameter(name, value);
  }
  UserConstraint& AddLinearConstraint(const std::string& name, const std::vector<Row>& rows,
                                      Bound lower, Bound upper,
                                      const UserConstraintOptions& options = {}) {
    return formulation_->AddLinearConstraint(name, rows, std::move(lower), std::move(upper),
                                             options);
  }
  int num_user_constraints() const { return formulation_->num_user_constraints(); }
  const UserConstraint& user_constraint(int i) const { return formulation_->user_constraint(i); }
  void SyncUserTerms() { formulation_->SyncUserTerms(); }

 private:
  std::unique_ptr<IsmpcFormulation> formulation_;
};

// The warm-start maps of IsmpcFormulation for an IsmpcProblem (the
// controller's and the benchmark's per-tick calls; see ismpc_formulation.h).
inline void ShiftSolutionBySample(const IsmpcProblem& qp, int slot_shift,
                                  model::Solution* solution) {
  qp.formulation().ShiftSolutionBySample(slot_shift, solution);
}
inline void ChangeSolutionFrame(const IsmpcProblem& qp, const FrameChange& change,
                                model::Solution* solution) {
  qp.formulation().ChangeSolutionFrame(change, solution);
}
inline void SampleShiftMaps(const IsmpcProblem& qp, int slot_shift, std::vector<int>* row_from,
                            std::vector<int>* column_from) {
  qp.formulation().SampleShiftMaps(slot_shift, row_from, column_from);
}

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_ISMPC_PROBLEM_H_
