// What the condensed and sparse IS-MPC formulations share (ismpc_problem.h):
// their variables include the ZMP velocities u [IS-MPC §IV], so
//   blocks  zmp_velocity_x, zmp_velocity_y   u_i, i = 0..C−1 [m/s]
//   cost    zmp_velocity_effort              Σ_i ‖u_i‖²  (P = 2I)
//   rows    zmp_box     2C rows over (ZMP columns, footsteps):
//                       −d_z/2 ≤ R(θ_i)ᵀ(p_z^{k+i} − c_i) ≤ d_z/2, i = 1..C;
//                       the ZMP columns are the derived class's (u itself,
//                       condensed; the ZMP samples z, sparse)
//   rows    stability   2 rows Σ_i c_i u_i = rhs (stability_constraint.h)
// and the ZMP velocities are read from u. The derived class writes the
// entries of its ZMP columns of zmp_box (only at samples whose rotation
// changed: ZmpBoxRotationChanged) before UpdateZmpBox writes the footstep
// entries and the bounds.
#ifndef STEPLAB_ISMPC_ZMP_VELOCITY_FORMULATION_H_
#define STEPLAB_ISMPC_ZMP_VELOCITY_FORMULATION_H_

#include <Eigen/Dense>
#include <vector>

#include "ismpc/formulation_util.h"
#include "ismpc/ismpc_formulation.h"

namespace steplab::ismpc {

class ZmpVelocityFormulation : public IsmpcFormulation {
 protected:
  explicit ZmpVelocityFormulation(const IsmpcProblemConfig& config);

  // ---- structure, in the derived constructor's order ----
  void AddZmpVelocityBlocks();  // zmp_velocity_x, zmp_velocity_y
  void AddEffort();             // zmp_velocity_effort
  // zmp_box over {zx, zy, footstep_x, footstep_y}: zmp_part holds the
  // entries of the ZMP columns (local columns 0..2C−1: x then y, the rows
  // of sample i = l + 1.. of column l in 2(i−1), 2(i−1)+1, from row 2l on);
  // every footstep column holds all 2C rows.
  void AddZmpBox(model::BlockId zx, model::BlockId zy, const internal::Triplets& zmp_part);
  void AddStability();  // stability, over u

  // ---- values ----
  // Whether sample k's rotation differs from the one its zmp_box entries
  // were last written with (the derived class then rewrites its ZMP
  // entries of sample k's rows, marking them changed).
  bool ZmpBoxRotationChanged(int k) const {
    return boxes().cos[k] != box_cos_[k] || boxes().sin[k] != box_sin_[k];
  }
  // The footstep entries of the samples whose slots or rotation changed,
  // and the bounds: R(θ)ᵀ(known_zmp − data centre) moved to them, with
  // known_zmp the ZMP's part the ZMP columns do not carry (x_z^k,
  // condensed; none, sparse).
  void UpdateZmpBox(const IsmpcTick& tick, const Eigen::Vector2d& known_zmp);
  void UpdateStability(const IsmpcTick& tick);

  // Start of ZMP column l (x, y) of zmp_box in its value array (the entry
  // of row 2l), and the array.
  int box_zx_start(int l) const { return box_zx_start_[l]; }
  int box_zy_start(int l) const { return box_zy_start_[l]; }
  model::LinearConstraint& zmp_box() { return *zmp_box_; }

  // ---- IsmpcFormulation (the parts over u; sparse extends them) ----
  void SetZmpGuess(const IsmpcTick& tick, const Eigen::VectorXd& ux, const Eigen::VectorXd& uy,
                   const Eigen::VectorXd& fx, const Eigen::VectorXd& fy) override;
  void ReadZmpVelocities(const Eigen::VectorXd& x, const IsmpcTick& tick, Eigen::VectorXd* ux,
                         Eigen::VectorXd* uy) const override;
  void ShiftZmpDuals(Eigen::VectorXd* y_rows, Eigen::VectorXd* y_bounds) const override;
  void ChangeZmpFrame(const FrameChange& change, Eigen::VectorXd* x, Eigen::VectorXd* y_rows,
                      Eigen::VectorXd* y_bounds) const override;
  void ZmpShiftMaps(std::vector<int>* row_from, std::vector<int>* column_from) const override;
  // The velocity bases u_l (the variables); the derived class adds z_i.
  void SetUpQuantityBases(QuantityBases* bases) const override;

 private:
  model::LinearConstraint* zmp_box_ = nullptr;
  model::LinearConstraint* stability_ = nullptr;
  Eigen::VectorXd zmp_lo_, zmp_hi_;  // bound buffers
  // Values are written in place, only where they can change (Update owns
  // the values of its terms and remembers what it wrote last): the column
  // starts of the ZMP columns and of the footstep columns (all 2C rows
  // each); per sample the rotation, slots and weights last written (the
  // slots' entries are zeroed before new ones).
  std::vector<int> box_zx_start_, box_zy_start_, box_fx_start_, box_fy_start_;
  std::vector<int> box_slot_a_, box_slot_b_;
  Eigen::VectorXd box_cos_, box_sin_, box_wa_, box_wb_;
};

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_ZMP_VELOCITY_FORMULATION_H_
