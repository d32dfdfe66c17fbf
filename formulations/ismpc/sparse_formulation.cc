#include "ismpc/sparse_formulation.h"

namespace steplab::ismpc {

using internal::MapPairs;
using internal::ShiftGroups;
using internal::ShiftMap;

SparseFormulation::SparseFormulation(const IsmpcProblemConfig& config)
    : ZmpVelocityFormulation(config) {
  const int C = config_.control_samples;
  dyn_rhs_ = Eigen::VectorXd::Zero(2 * C);
  z_guess_.resize(C);
  AddZmpVelocityBlocks();
  AddFootstepBlocks();
  blocks_.zmp_x = problem_.AddVariables("zmp_x", C);
  blocks_.zmp_y = problem_.AddVariables("zmp_y", C);
  AddEffort();
  AddFootstepCost();
  // zmp_box rows 2(i−1), 2(i−1)+1 of sample i = 1..C over z_i (column i − 1).
  internal::Triplets box;
  for (int i = 1; i <= C; ++i) {
    for (int r = 2 * (i - 1); r <= 2 * (i - 1) + 1; ++r) {
      box.emplace_back(r, i - 1, 1.0);
      box.emplace_back(r, C + i - 1, 1.0);
    }
  }
  AddZmpBox(blocks_.zmp_x, blocks_.zmp_y, box);
  AddKinematicRows();
  AddStability();
  // ZMP integration: local columns [u_x | u_y | z_x | z_y].
  internal::Triplets t;
  const double d = config_.delta_s;
  for (int axis = 0; axis < 2; ++axis) {
    for (int i = 0; i < C; ++i) {
      const int r = axis * C + i;
      t.emplace_back(r, axis * C + i, -d);
      t.emplace_back(r, 2 * C + axis * C + i, 1.0);
      if (i >= 1) t.emplace_back(r, 2 * C + axis * C + i - 1, -1.0);
    }
  }
  zmp_dynamics_ = &problem_.AddLinearConstraint(
      "zmp_dynamics",
      {blocks_.zmp_velocity_x, blocks_.zmp_velocity_y, blocks_.zmp_x, blocks_.zmp_y},
      internal::FromPattern(2 * C, 4 * C, t), dyn_rhs_, dyn_rhs_);
  FinishSetUp();
}

// The z entries of sample k's rows (column k only): R(θ_k)ᵀ, when its
// rotation changed; then the footstep entries and the bounds (no known ZMP
// part: x_z^k enters through zmp_dynamics), the stability rows, and x_z^k.
void SparseFormulation::UpdateTerms(const IsmpcTick& tick) {
  const int C = config_.control_samples;
  model::LinearConstraint& box = zmp_box();
  double* values = box.mutable_values(0, 0);  // marks nothing: each write range is marked
  for (int k = 0; k < C; ++k) {
    if (!ZmpBoxRotationChanged(k)) continue;
    const double ca = boxes().cos[k], sa = boxes().sin[k];
    box.MarkValuesChanged(box_zx_start(k), box_zx_start(k) + 2);
    box.MarkValuesChanged(box_zy_start(k), box_zy_start(k) + 2);
    values[box_zx_start(k)] = ca;
    values[box_zx_start(k) + 1] = -sa;
    values[box_zy_start(k)] = sa;
    values[box_zy_start(k) + 1] = ca;
  }
  UpdateZmpBox(tick, Eigen::Vector2d::Zero());
  UpdateStability(tick);
  model::LinearConstraint& dyn = *zmp_dynamics_;
  dyn.mutable_lower()[0] = dyn.mutable_upper()[0] = tick.zmp.x();
  dyn.mutable_lower()[C] = dyn.mutable_upper()[C] = tick.zmp.y();
}

// z integrated from x_z^k with u.
void SparseFormulation::SetZmpGuess(const IsmpcTick& tick, const Eigen::VectorXd& ux,
                                    const Eigen::VectorXd& uy, const Eigen::VectorXd& fx,
                                    const Eigen::VectorXd& fy) {
  ZmpVelocityFormulation::SetZmpGuess(tick, ux, uy, fx, fy);
  const int C = config_.control_samples;
  Eigen::VectorXd& z = z_guess_;
  double acc = tick.zmp.x();
  for (int i = 0; i < C; ++i) z[i] = (acc += config_.delta_s * ux[i]);
  problem_.SetInitialValues(blocks_.zmp_x, z);
  acc = tick.zmp.y();
  for (int i = 0; i < C; ++i) z[i] = (acc += config_.delta_s * uy[i]);
  problem_.SetInitialValues(blocks_.zmp_y, z);
}

void SparseFormulation::ShiftZmpDuals(Eigen::VectorXd* y_rows, Eigen::VectorXd* y_bounds) const {
  ZmpVelocityFormulation::ShiftZmpDuals(y_rows, y_bounds);
  const int C = config_.control_samples;
  for (model::BlockId block : {blocks_.zmp_x, blocks_.zmp_y})
    ShiftGroups(y_bounds, problem_.block(block).offset, 1, C, 1, true);
  const int offset = problem_.linear_row_offset("zmp_dynamics");  // rows axis·C + i
  ShiftGroups(y_rows, offset, 1, C, 1, true);
  ShiftGroups(y_rows, offset + C, 1, C, 1, true);
}

// z as points; the zmp_dynamics duals (x row i with y row i) and z's bound
// duals as vectors.
void SparseFormulation::ChangeZmpFrame(const FrameChange& change, Eigen::VectorXd* x,
                                       Eigen::VectorXd* y_rows, Eigen::VectorXd* y_bounds) const {
  ZmpVelocityFormulation::ChangeZmpFrame(change, x, y_rows, y_bounds);
  const int C = config_.control_samples;
  auto point = [&](const Eigen::Vector2d& q) { return change.Point(q); };
  auto vector = [&](const Eigen::Vector2d& v) { return change.Vector(v); };
  const int zx = problem_.block(blocks_.zmp_x).offset, zy = problem_.block(blocks_.zmp_y).offset;
  if (x) MapPairs(x, zx, zy, C, point);
  if (y_rows) {
    const int dyn = problem_.linear_row_offset("zmp_dynamics");
    MapPairs(y_rows, dyn, dyn + C, C, vector);
  }
  if (y_bounds) MapPairs(y_bounds, zx, zy, C, vector);
}

void SparseFormulation::ZmpShiftMaps(std::vector<int>* row_from,
                                     std::vector<int>* column_from) const {
  ZmpVelocityFormulation::ZmpShiftMaps(row_from, column_from);
  const int C = config_.control_samples;
  const int dyn = problem_.linear_row_offset("zmp_dynamics");
  ShiftMap(row_from, dyn, 1, C, 1, dyn);
  ShiftMap(row_from, dyn + C, 1, C, 1, dyn + C);
  for (model::BlockId block : {blocks_.zmp_x, blocks_.zmp_y}) {
    const int o = problem_.block(block).offset;
    ShiftMap(column_from, o, 1, C, 1, o);
  }
}

// z_i is the variable (coefficient 1).
void SparseFormulation::SetUpQuantityBases(QuantityBases* bases) const {
  ZmpVelocityFormulation::SetUpQuantityBases(bases);
  const int C = config_.control_samples;
  for (int a = 0; a < 2; ++a) {
    const int z0 = problem_.block(a == 0 ? blocks_.zmp_x : blocks_.zmp_y).offset;
    for (int i = 1; i <= C; ++i) {
      AffineExpression& e = bases->zmp(i, a);
      e = AffineExpression({z0 + i - 1});
      e.mutable_coefficients()[0] = 1.0;
    }
  }
}

// Nothing changes per tick: z_i = z_i.
void SparseFormulation::RefreshQuantityBases(const IsmpcTick&, QuantityBases*) const {}

}  // namespace steplab::ismpc
