#include "ismpc/condensed_formulation.h"

#include <vector>

namespace steplab::ismpc {

CondensedFormulation::CondensedFormulation(const IsmpcProblemConfig& config)
    : ZmpVelocityFormulation(config) {
  const int C = config_.control_samples;
  AddZmpVelocityBlocks();
  AddFootstepBlocks();
  AddEffort();
  AddFootstepCost();
  // zmp_box rows 2(i−1), 2(i−1)+1 of sample i = 1..C over u_l, l < i.
  internal::Triplets t;
  for (int i = 1; i <= C; ++i) {
    for (int r = 2 * (i - 1); r <= 2 * (i - 1) + 1; ++r) {
      for (int l = 0; l < i; ++l) {
        t.emplace_back(r, l, 1.0);
        t.emplace_back(r, C + l, 1.0);
      }
    }
  }
  AddZmpBox(blocks_.zmp_velocity_x, blocks_.zmp_velocity_y, t);
  AddKinematicRows();
  AddStability();
  FinishSetUp();
}

// The u entries of sample k's rows, in every column l ≤ k: δ R(θ_k)ᵀ, when
// its rotation changed; then the footstep entries and the bounds, with
// x_z^k in them.
void CondensedFormulation::UpdateTerms(const IsmpcTick& tick) {
  const int C = config_.control_samples;
  const double d = config_.delta_s;
  model::LinearConstraint& box = zmp_box();
  double* values = box.mutable_values(0, 0);  // marks nothing: each write range is marked
  for (int k = 0; k < C; ++k) {
    if (!ZmpBoxRotationChanged(k)) continue;
    const double ca = boxes().cos[k], sa = boxes().sin[k];
    for (int l = 0; l <= k; ++l) {
      const int ox = box_zx_start(l) + 2 * (k - l), oy = box_zy_start(l) + 2 * (k - l);
      box.MarkValuesChanged(ox, ox + 2);
      box.MarkValuesChanged(oy, oy + 2);
      values[ox] = d * ca;
      values[ox + 1] = d * -sa;
      values[oy] = d * sa;
      values[oy + 1] = d * ca;
    }
  }
  UpdateZmpBox(tick, tick.zmp);
  UpdateStability(tick);
}

// z_i = x_z^k + δ Σ_{l<i} u_l: coefficients δ (constant), constant x_z^k.
void CondensedFormulation::SetUpQuantityBases(QuantityBases* bases) const {
  ZmpVelocityFormulation::SetUpQuantityBases(bases);
  const int C = config_.control_samples;
  for (int a = 0; a < 2; ++a) {
    const int u0 = problem_.block(a == 0 ? blocks_.zmp_velocity_x : blocks_.zmp_velocity_y).offset;
    for (int i = 1; i <= C; ++i) {
      std::vector<int> columns(i);
      for (int l = 0; l < i; ++l) columns[l] = u0 + l;
      AffineExpression& e = bases->zmp(i, a);
      e = AffineExpression(std::move(columns));
      e.mutable_coefficients().setConstant(config_.delta_s);
    }
  }
}

void CondensedFormulation::RefreshQuantityBases(const IsmpcTick& tick, QuantityBases* bases) const {
  const int C = config_.control_samples;
  for (int a = 0; a < 2; ++a)
    for (int i = 1; i <= C; ++i) bases->zmp(i, a).set_constant(tick.zmp[a]);
}

}  // namespace steplab::ismpc
