// The condensed IS-MPC formulation, the paper's form [Scianca et al., T-RO
// 2020, §IV] (formulations.md §2; the table in ismpc_problem.h): the
// variables are the ZMP velocities u and the footsteps f, and the ZMP
// samples are written as z_i = x_z^k + δ Σ_{l<i} u_l, so
//   blocks  zmp_velocity_x, zmp_velocity_y, footstep_x, footstep_y
//   terms   zmp_velocity_effort, footstep_tracking, zmp_box, kinematic,
//           stability (zmp_velocity_formulation.h, ismpc_formulation.h)
// and the zmp_box rows of sample i are dense in u_0..u_{i−1} (≈ C² entries
// over u). A sample's O(C) entries over u are rewritten only when its
// rotation changed.
#ifndef STEPLAB_ISMPC_CONDENSED_FORMULATION_H_
#define STEPLAB_ISMPC_CONDENSED_FORMULATION_H_

#include "ismpc/zmp_velocity_formulation.h"

namespace steplab::ismpc {

class CondensedFormulation final : public ZmpVelocityFormulation {
 public:
  // Throws std::invalid_argument on bad sizes.
  explicit CondensedFormulation(const IsmpcProblemConfig& config);

  void SetUpQuantityBases(QuantityBases* bases) const override;
  void RefreshQuantityBases(const IsmpcTick& tick, QuantityBases* bases) const override;

 private:
  void UpdateTerms(const IsmpcTick& tick) override;
};

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_CONDENSED_FORMULATION_H_
