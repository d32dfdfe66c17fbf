#include "ismpc/zmp_velocity_formulation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace steplab::ismpc {
namespace {

using internal::EntryIndex;
using internal::FromPattern;
using internal::FullColumnStart;
using internal::MapPairs;
using internal::ShiftGroups;
using internal::ShiftMap;
using internal::Triplets;
using model::kInfinity;

}  // namespace

ZmpVelocityFormulation::ZmpVelocityFormulation(const IsmpcProblemConfig& config)
    : IsmpcFormulation(config) {
  const int C = config_.control_samples;
  zmp_lo_.resize(2 * C);
  zmp_hi_.resize(2 * C);
}

void ZmpVelocityFormulation::AddZmpVelocityBlocks() {
  blocks_.zmp_velocity_x = problem_.AddVariables("zmp_velocity_x", config_.control_samples);
  blocks_.zmp_velocity_y = problem_.AddVariables("zmp_velocity_y", config_.control_samples);
}

void ZmpVelocityFormulation::AddEffort() {
  const int C = config_.control_samples;
  model::SparseMatrix P(2 * C, 2 * C);
  P.setIdentity();
  P *= 2.0;
  problem_.AddQuadraticCost("zmp_velocity_effort", {blocks_.zmp_velocity_x, blocks_.zmp_velocity_y},
                            P, Eigen::VectorXd::Zero(2 * C));
}

// Local columns [z | f_x | f_y]: z the 2C ZMP columns of zmp_part, then
// every slot's columns with all 2C rows. A ZMP column l holds rows from 2l
// on (as many as zmp_part gives it); a footstep column all 2C rows.
void ZmpVelocityFormulation::AddZmpBox(model::BlockId zx, model::BlockId zy,
                                       const Triplets& zmp_part) {
  const int C = config_.control_samples, F = config_.max_footsteps;
  Triplets t = zmp_part;
  std::vector<int> rows_in_column(2 * C, 0);
  for (const auto& e : zmp_part) ++rows_in_column[e.col()];
  for (int r = 0; r < 2 * C; ++r)
    for (int s = 0; s < 2 * F; ++s) t.emplace_back(r, 2 * C + s, 1.0);
  zmp_box_ = &problem_.AddLinearConstraint(
      "zmp_box", {zx, zy, blocks_.footstep_x, blocks_.footstep_y},
      FromPattern(2 * C, 2 * C + 2 * F, t), Eigen::VectorXd::Constant(2 * C, -kInfinity),
      Eigen::VectorXd::Constant(2 * C, kInfinity));

  const model::SparseMatrix& A = zmp_box_->A();
  box_zx_start_.resize(C);
  box_zy_start_.resize(C);
  for (int l = 0; l < C; ++l) {
    box_zx_start_[l] = EntryIndex(A, 2 * l, l);
    box_zy_start_[l] = EntryIndex(A, 2 * l, C + l);
    if (A.outerIndexPtr()[l + 1] - box_zx_start_[l] != rows_in_column[l] ||
        A.outerIndexPtr()[C + l + 1] - box_zy_start_[l] != rows_in_column[C + l]) {
      throw std::logic_error("IsmpcProblem: unexpected ZMP column of zmp_box");
    }
  }
  box_fx_start_.resize(F);
  box_fy_start_.resize(F);
  double* values = zmp_box_->mutable_values();
  for (int s = 0; s < F; ++s) {
    box_fx_start_[s] = FullColumnStart(A, 2 * C + s, 2 * C);
    box_fy_start_[s] = FullColumnStart(A, 2 * C + F + s, 2 * C);
    std::fill(values + box_fx_start_[s], values + box_fx_start_[s] + 2 * C, 0.0);
    std::fill(values + box_fy_start_[s], values + box_fy_start_[s] + 2 * C, 0.0);
  }
  box_slot_a_.assign(C, -1);  // nothing written yet
  box_slot_b_.assign(C, -1);
  box_cos_ = Eigen::VectorXd::Constant(C, std::nan(""));  // never equal: first Update writes all
  box_sin_ = box_wa_ = box_wb_ = box_cos_;
}

// Row 0 on u_x, row 1 on u_y.
void ZmpVelocityFormulation::AddStability() {
  const int C = config_.control_samples;
  Triplets t;
  for (int i = 0; i < C; ++i) {
    t.emplace_back(0, i, 1.0);
    t.emplace_back(1, C + i, 1.0);
  }
  stability_ = &problem_.AddLinearConstraint(
      "stability", {blocks_.zmp_velocity_x, blocks_.zmp_velocity_y}, FromPattern(2, 2 * C, t),
      Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
}

// Rows 2k, 2k+1 (sample k + 1, box frame x', y'):
//   R(θ_k)ᵀ (p_z − w_a f_a − w_b f_b) within the bounds,
// so a slot's columns get (cos, −sin) on x and (sin, cos) on y times −w.
// Only the slots of sample k are nonzero; the ones written last are zeroed
// first. A sample whose rotation, slots and weights are the ones last
// written (most of them from tick to tick) is skipped.
void ZmpVelocityFormulation::UpdateZmpBox(const IsmpcTick& tick, const Eigen::Vector2d& known_zmp) {
  const int C = config_.control_samples;
  const HorizonLayout& layout = *tick.layout;
  const SampleBoxes& b = boxes();
  model::LinearConstraint& box = *zmp_box_;
  double* values = box.mutable_values(0, 0);  // marks nothing: each write range is marked
  for (int k = 0; k < C; ++k) {
    const double ca = b.cos[k], sa = b.sin[k];
    const bool same_rotation = ca == box_cos_[k] && sa == box_sin_[k];
    const bool same_slots = b.slot_a[k] == box_slot_a_[k] && b.slot_b[k] == box_slot_b_[k] &&
                            b.wa[k] == box_wa_[k] && b.wb[k] == box_wb_[k];
    if (same_rotation && same_slots) continue;  // sample k's entries are as written
    for (const int old : {box_slot_a_[k], box_slot_b_[k]}) {
      if (old < 0) continue;
      box.MarkValuesChanged(box_fx_start_[old] + 2 * k, box_fx_start_[old] + 2 * k + 2);
      box.MarkValuesChanged(box_fy_start_[old] + 2 * k, box_fy_start_[old] + 2 * k + 2);
      values[box_fx_start_[old] + 2 * k] = values[box_fx_start_[old] + 2 * k + 1] = 0.0;
      values[box_fy_start_[old] + 2 * k] = values[box_fy_start_[old] + 2 * k + 1] = 0.0;
    }
    for (const int slot : {b.slot_a[k], b.slot_b[k]}) {
      if (slot < 0) continue;
      const double w = b.SlotWeight(slot, k);
      const int ox = box_fx_start_[slot] + 2 * k, oy = box_fy_start_[slot] + 2 * k;
      if (w == 0.0) continue;  // zeroed above or never written
      box.MarkValuesChanged(ox, ox + 2);
      box.MarkValuesChanged(oy, oy + 2);
      values[ox] = -w * ca;
      values[ox + 1] = -w * -sa;
      values[oy] = -w * sa;
      values[oy + 1] = -w * ca;
    }
    box_cos_[k] = ca;
    box_sin_[k] = sa;
    box_slot_a_[k] = b.slot_a[k];
    box_slot_b_[k] = b.slot_b[k];
    box_wa_[k] = b.wa[k];
    box_wb_[k] = b.wb[k];
  }
  for (int k = 0; k < C; ++k) {
    const double hx = layout.sample(k + 1).half_extent.x();
    const double hy = layout.sample(k + 1).half_extent.y();
    // Known part of R(θ)ᵀ(p_z − c) moved to the bounds.
    const Eigen::Vector2d v = known_zmp - b.data_centre.col(k);
    const double vx = b.cos[k] * v.x() + b.sin[k] * v.y();
    const double vy = -b.sin[k] * v.x() + b.cos[k] * v.y();
    zmp_lo_[2 * k] = -hx - vx;
    zmp_hi_[2 * k] = hx - vx;
    zmp_lo_[2 * k + 1] = -hy - vy;
    zmp_hi_[2 * k + 1] = hy - vy;
  }
  box.mutable_lower() = zmp_lo_;
  box.mutable_upper() = zmp_hi_;
}

// One entry per column: c_i on u_x,i then on u_y,i.
void ZmpVelocityFormulation::UpdateStability(const IsmpcTick& tick) {
  const int C = config_.control_samples;
  const Eigen::VectorXd& c = tick.stability->coefficients();
  double* st = stability_->mutable_values();
  std::copy(c.data(), c.data() + C, st);
  std::copy(c.data(), c.data() + C, st + C);
  stability_->mutable_lower() = tick.stability->rhs();
  stability_->mutable_upper() = tick.stability->rhs();
}

void ZmpVelocityFormulation::SetZmpGuess(const IsmpcTick&, const Eigen::VectorXd& ux,
                                         const Eigen::VectorXd& uy, const Eigen::VectorXd&,
                                         const Eigen::VectorXd&) {
  problem_.SetInitialValues(blocks_.zmp_velocity_x, ux);
  problem_.SetInitialValues(blocks_.zmp_velocity_y, uy);
}

void ZmpVelocityFormulation::ReadZmpVelocities(const Eigen::VectorXd& x, const IsmpcTick&,
                                               Eigen::VectorXd* ux, Eigen::VectorXd* uy) const {
  const int C = config_.control_samples;
  *ux = x.segment(problem_.block(blocks_.zmp_velocity_x).offset, C);
  *uy = x.segment(problem_.block(blocks_.zmp_velocity_y).offset, C);
}

void ZmpVelocityFormulation::ShiftZmpDuals(Eigen::VectorXd* y_rows,
                                           Eigen::VectorXd* y_bounds) const {
  const int C = config_.control_samples;
  ShiftGroups(y_rows, problem_.linear_row_offset("zmp_box"), 2, C, 1, true);
  for (model::BlockId block : {blocks_.zmp_velocity_x, blocks_.zmp_velocity_y})
    ShiftGroups(y_bounds, problem_.block(block).offset, 1, C, 1, true);
}

void ZmpVelocityFormulation::ChangeZmpFrame(const FrameChange& change, Eigen::VectorXd* x,
                                            Eigen::VectorXd* y_rows,
                                            Eigen::VectorXd* y_bounds) const {
  (void)y_rows;  // zmp_box rows are in their boxes' frames
  const int C = config_.control_samples;
  auto vector = [&](const Eigen::Vector2d& v) { return change.Vector(v); };
  const int ux = problem_.block(blocks_.zmp_velocity_x).offset;
  const int uy = problem_.block(blocks_.zmp_velocity_y).offset;
  if (x) MapPairs(x, ux, uy, C, vector);
  if (y_bounds) MapPairs(y_bounds, ux, uy, C, vector);
}

void ZmpVelocityFormulation::ZmpShiftMaps(std::vector<int>* row_from,
                                          std::vector<int>* column_from) const {
  const int C = config_.control_samples;
  const int box = problem_.linear_row_offset("zmp_box");
  ShiftMap(row_from, box, 2, C, 1, box);
  for (model::BlockId block : {blocks_.zmp_velocity_x, blocks_.zmp_velocity_y}) {
    const int o = problem_.block(block).offset;
    ShiftMap(column_from, o, 1, C, 1, o);
  }
}

void ZmpVelocityFormulation::SetUpQuantityBases(QuantityBases* bases) const {
  const int C = config_.control_samples;
  for (int a = 0; a < 2; ++a) {
    const int u0 = problem_.block(a == 0 ? blocks_.zmp_velocity_x : blocks_.zmp_velocity_y).offset;
    for (int l = 0; l < C; ++l) {
      AffineExpression& e = bases->velocity(l, a);
      e = AffineExpression({u0 + l});
      e.mutable_coefficients()[0] = 1.0;
    }
  }
}

}  // namespace steplab::ismpc
