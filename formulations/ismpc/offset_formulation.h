// The offset IS-MPC formulation (formulations.md §2; the table in
// ismpc_problem.h), a change of variables of [Scianca et al., T-RO 2020,
// §IV]: the variables are the ZMP offsets from the moving box centres, in
// the box frame, and the footsteps,
//   blocks  zmp_offset_x, zmp_offset_y   v_i = R(θ_i)ᵀ(p_z^{k+i} − c_i),
//                                        i = 1..C [m]; their bounds ±d_z/2
//                                        (the sample's half extents) ARE the
//                                        ZMP box constraints
//           footstep_x, footstep_y
//   terms   zmp_velocity_effort  Σ_i ‖u_i‖² with u_i = (z_{i+1} − z_i)/δ,
//                                z_0 = x_z^k, z_i = c_i(f) + R(θ_i) v_i: a
//                                quadratic in (v, f), P block-tridiagonal
//                                in v plus a footstep arrow, whose constant
//                                makes the objective equal the others'
//           footstep_tracking, kinematic (ismpc_formulation.h)
//           stability            2 rows Σ_i c_i (z_{i+1} − z_i) = δ · rhs
//                                over (v, f)
// The effort's P couples every offset with every footstep slot structurally
// (which slot enters which box changes from tick to tick), 4·C·F entries of
// which only those at the samples where a box centre moves (double
// supports) are nonzero; Update writes the v–f arrow only there and the
// v–v couplings only where a rotation changed (the diagonal is constant).
// There is no ZMP velocity variable: u is differenced from the ZMP samples
// (ZmpVelocities, and the quantities' u_l = (z_{l+1} − z_l)/δ).
#ifndef STEPLAB_ISMPC_OFFSET_FORMULATION_H_
#define STEPLAB_ISMPC_OFFSET_FORMULATION_H_

#include <Eigen/Dense>
#include <vector>

#include "ismpc/ismpc_formulation.h"

namespace steplab::ismpc {

class OffsetFormulation final : public IsmpcFormulation {
 public:
  // Throws std::invalid_argument on bad sizes.
  explicit OffsetFormulation(const IsmpcProblemConfig& config);

  // z_i = c_i(f) + R(θ_i) v_i over (v_x,i, v_y,i, f_a,0..F−1); u_l as
  // differences. The coefficients change per tick.
  void SetUpQuantityBases(QuantityBases* bases) const override;
  void RefreshQuantityBases(const IsmpcTick& tick, QuantityBases* bases) const override;

 private:
  // Index tables of the entries Update writes, in the effort's and the
  // stability rows' CSC value arrays (built once with the structure).
  void IndexEffort();
  void UpdateTerms(const IsmpcTick& tick) override;
  // The offsets from the box centres of the guess's footsteps (after Update:
  // std::logic_error before).
  void SetZmpGuess(const IsmpcTick& tick, const Eigen::VectorXd& ux, const Eigen::VectorXd& uy,
                   const Eigen::VectorXd& fx, const Eigen::VectorXd& fy) override;
  void ReadZmpVelocities(const Eigen::VectorXd& x, const IsmpcTick& tick, Eigen::VectorXd* ux,
                         Eigen::VectorXd* uy) const override;
  void ShiftZmpDuals(Eigen::VectorXd* y_rows, Eigen::VectorXd* y_bounds) const override;
  // Nothing: the offsets and their bounds are in their boxes' frames.
  void ChangeZmpFrame(const FrameChange&, Eigen::VectorXd*, Eigen::VectorXd*,
                      Eigen::VectorXd*) const override {}
  void ZmpShiftMaps(std::vector<int>* row_from, std::vector<int>* column_from) const override;

  model::QuadraticCost* effort_ = nullptr;
  model::LinearConstraint* stability_ = nullptr;
  // Per tick: the data part of the ZMP differences h_k = d_k − d_{k−1} with
  // d_{−1} = x_z^k (2 × C), Σ_k b_k b_kᵀ (F × F), the effort's linear term
  // (2C + 2F), Σ_k c_k b_k (stability coefficients, F), the offsets' bounds
  // and the initial offsets.
  Eigen::MatrixXd h_, bb_;
  Eigen::VectorXd q_effort_, cb_, zmp_lo_, zmp_hi_, v_guess_x_, v_guess_y_;
  // Positions of the v–v couplings of samples k, k + 1 (xx, xy, yx, yy), the
  // footstep columns (all 2C offset rows first, then the same-axis footstep
  // rows), and per sample the slots whose v–f entries were written last
  // tick (at most kMaxArrowSlots). The rotations the v–v couplings were last
  // written with.
  static constexpr int kMaxArrowSlots = 6;
  std::vector<int> vv_xx_, vv_xy_, vv_yx_, vv_yy_, pf_x_start_, pf_y_start_;
  Eigen::VectorXd vv_cos_, vv_sin_;
  std::vector<int> arrow_slots_, arrow_count_;
  std::vector<char> moves_;  // the box centre of sample k + 1 moves (w_k ≠ w_{k−1})
};

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_OFFSET_FORMULATION_H_
