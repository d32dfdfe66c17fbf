// The sparse IS-MPC formulation [Scianca et al., T-RO 2020, §IV]
// (formulations.md §2; the table in ismpc_problem.h): the ZMP samples are
// variables too, tied to u by the integration as equalities, so every
// zmp_box row has O(1) entries over the ZMP (O(C) nonzeros in all):
//   blocks  zmp_velocity_x, zmp_velocity_y, footstep_x, footstep_y,
//           zmp_x, zmp_y   x_z^{k+i}, y_z^{k+i}, i = 1..C [m]
//   terms   zmp_velocity_effort, footstep_tracking, zmp_box, kinematic,
//           stability (zmp_velocity_formulation.h, ismpc_formulation.h),
//           zmp_dynamics  2C rows x_z^{k+i+1} − x_z^{k+i} − δ ẋ_z^{k+i} = 0
//                         (row axis·C + i; x_z^k in the first row's bounds)
// Same minimiser as the condensed form, more variables.
#ifndef STEPLAB_ISMPC_SPARSE_FORMULATION_H_
#define STEPLAB_ISMPC_SPARSE_FORMULATION_H_

#include <vector>

#include "ismpc/zmp_velocity_formulation.h"

namespace steplab::ismpc {

class SparseFormulation final : public ZmpVelocityFormulation {
 public:
  // Throws std::invalid_argument on bad sizes.
  explicit SparseFormulation(const IsmpcProblemConfig& config);

  void SetUpQuantityBases(QuantityBases* bases) const override;
  void RefreshQuantityBases(const IsmpcTick& tick, QuantityBases* bases) const override;

 private:
  void UpdateTerms(const IsmpcTick& tick) override;
  // The parts over u (ZmpVelocityFormulation) and over z, zmp_dynamics.
  void SetZmpGuess(const IsmpcTick& tick, const Eigen::VectorXd& ux, const Eigen::VectorXd& uy,
                   const Eigen::VectorXd& fx, const Eigen::VectorXd& fy) override;
  void ShiftZmpDuals(Eigen::VectorXd* y_rows, Eigen::VectorXd* y_bounds) const override;
  void ChangeZmpFrame(const FrameChange& change, Eigen::VectorXd* x, Eigen::VectorXd* y_rows,
                      Eigen::VectorXd* y_bounds) const override;
  void ZmpShiftMaps(std::vector<int>* row_from, std::vector<int>* column_from) const override;

  model::LinearConstraint* zmp_dynamics_ = nullptr;
  Eigen::VectorXd dyn_rhs_, z_guess_;  // buffers
};

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_SPARSE_FORMULATION_H_
