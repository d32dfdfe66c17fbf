#include "ismpc/offset_formulation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "ismpc/formulation_util.h"

namespace steplab::ismpc {
namespace {

using internal::EntryIndex;
using internal::FromPattern;
using internal::FullColumnStart;
using internal::RotT;
using internal::ShiftGroups;
using internal::ShiftMap;
using internal::Triplets;
using model::SparseMatrix;

}  // namespace

// Local columns [v_x | v_y | f_x | f_y] (C, C, F, F).
OffsetFormulation::OffsetFormulation(const IsmpcProblemConfig& config) : IsmpcFormulation(config) {
  const int C = config_.control_samples, F = config_.max_footsteps;
  h_.resize(2, C);
  moves_.resize(C);
  bb_.resize(F, F);
  q_effort_.resize(2 * C + 2 * F);
  cb_.resize(F);
  zmp_lo_.resize(2 * C);
  zmp_hi_.resize(2 * C);
  v_guess_x_.resize(C);
  v_guess_y_.resize(C);
  const int n = 2 * C + 2 * F, fx = 2 * C, fy = 2 * C + F;
  model::Problem& p = problem_;
  blocks_.zmp_offset_x = p.AddVariables("zmp_offset_x", C);
  blocks_.zmp_offset_y = p.AddVariables("zmp_offset_y", C);
  AddFootstepBlocks();
  const std::vector<model::BlockId> vf = {blocks_.zmp_offset_x, blocks_.zmp_offset_y,
                                          blocks_.footstep_x, blocks_.footstep_y};

  // Effort over (v, f), upper triangle. u_k = (z_{k+1} − z_k)/δ couples the
  // offsets of consecutive samples through R(θ_k)ᵀR(θ_{k+1}) (x with y when
  // the yaw changes); R(θ_k)ᵀR(θ_k) = I keeps v_x,k and v_y,k apart. Every
  // footstep slot may enter every box centre (which one does changes with
  // the tick), so f couples to every offset, and f_x to f_x, f_y to f_y.
  {
    Triplets t;
    for (int k = 0; k < C; ++k) {
      t.emplace_back(k, k, 1.0);
      t.emplace_back(C + k, C + k, 1.0);
      if (k + 1 < C) {
        t.emplace_back(k, k + 1, 1.0);
        t.emplace_back(k, C + k + 1, 1.0);
        t.emplace_back(k + 1, C + k, 1.0);
        t.emplace_back(C + k, C + k + 1, 1.0);
      }
      for (int s = 0; s < F; ++s) {
        for (int r : {k, C + k}) {
          t.emplace_back(r, fx + s, 1.0);
          t.emplace_back(r, fy + s, 1.0);
        }
      }
    }
    for (int s = 0; s < F; ++s) {
      for (int j = s; j < F; ++j) {
        t.emplace_back(fx + s, fx + j, 1.0);
        t.emplace_back(fy + s, fy + j, 1.0);
      }
    }
    effort_ = &p.AddQuadraticCost("zmp_velocity_effort", vf, FromPattern(n, n, t),
                                  Eigen::VectorXd::Zero(n));
  }
  AddFootstepCost();
  AddKinematicRows();

  // Stability: row 0 over [v_x | v_y | f_x], row 1 over [v_x | v_y | f_y].
  {
    Triplets t;
    for (int i = 0; i < 2 * C; ++i) {
      t.emplace_back(0, i, 1.0);
      t.emplace_back(1, i, 1.0);
    }
    for (int s = 0; s < F; ++s) {
      t.emplace_back(0, fx + s, 1.0);
      t.emplace_back(1, fy + s, 1.0);
    }
    stability_ = &p.AddLinearConstraint("stability", vf, FromPattern(2, n, t),
                                        Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  }
  IndexEffort();
  FinishSetUp();
}

// The effort's pattern (constructor), local columns [v_x | v_y | f_x | f_y].
// The diagonal κ(2, …, 2, 1) per axis is constant and written here; the v–f
// arrow starts at zero.
void OffsetFormulation::IndexEffort() {
  const int C = config_.control_samples, F = config_.max_footsteps, nv = 2 * C;
  const double d = config_.delta_s, kappa = 2.0 / (d * d);
  const SparseMatrix& P = effort_->P();
  double* values = effort_->mutable_hessian_values();
  vv_xx_.resize(C);
  vv_xy_.resize(C);
  vv_yx_.resize(C);
  vv_yy_.resize(C);
  for (int k = 0; k < C; ++k) {
    const double diagonal = kappa * (k + 1 < C ? 2.0 : 1.0);
    values[EntryIndex(P, k, k)] = diagonal;
    values[EntryIndex(P, C + k, C + k)] = diagonal;
    if (k + 1 == C) continue;
    vv_xx_[k] = EntryIndex(P, k, k + 1);
    vv_xy_[k] = EntryIndex(P, k, C + k + 1);
    vv_yx_[k] = EntryIndex(P, k + 1, C + k);
    vv_yy_[k] = EntryIndex(P, C + k, C + k + 1);
  }
  pf_x_start_.resize(F);
  pf_y_start_.resize(F);
  for (int s = 0; s < F; ++s) {
    pf_x_start_[s] = FullColumnStart(P, nv + s, nv);
    pf_y_start_[s] = FullColumnStart(P, nv + F + s, nv);
    std::fill(values + pf_x_start_[s], values + pf_x_start_[s] + nv, 0.0);
    std::fill(values + pf_y_start_[s], values + pf_y_start_[s] + nv, 0.0);
    for (int j = 0; j <= s; ++j) {  // same-axis footstep rows follow the offsets
      if (EntryIndex(P, nv + j, nv + s) != pf_x_start_[s] + nv + j ||
          EntryIndex(P, nv + F + j, nv + F + s) != pf_y_start_[s] + nv + j) {
        throw std::logic_error("IsmpcProblem: unexpected footstep block of the offset effort");
      }
    }
  }
  arrow_slots_.assign(kMaxArrowSlots * C, -1);
  arrow_count_.assign(C, 0);
  vv_cos_ = Eigen::VectorXd::Constant(C, std::nan(""));  // never equal: first Update writes all
  vv_sin_ = vv_cos_;
  // The stability rows, as UpdateTerms writes them: rows (0, 1) of
  // every offset column, then row 0 of f_x, row 1 of f_y.
  const SparseMatrix& S = stability_->A();
  for (int col = 0; col < nv; ++col) {
    if (EntryIndex(S, 0, col) != 2 * col || EntryIndex(S, 1, col) != 2 * col + 1) {
      throw std::logic_error("IsmpcProblem: unexpected stability rows");
    }
  }
  for (int s = 0; s < F; ++s) {
    if (EntryIndex(S, 0, nv + s) != 2 * nv + s || EntryIndex(S, 1, nv + F + s) != 2 * nv + F + s) {
      throw std::logic_error("IsmpcProblem: unexpected stability rows");
    }
  }
}

// With z_k the ZMP at sample k + 1 (z_{−1} = x_z^k), w_k[s] the weight of
// slot s in its box centre and d_k the data feet's part of it,
//   δ u_k = z_k − z_{k−1} = R_k v_k − R_{k−1} v_{k−1} + Σ_s b_k[s] f_s + h_k,
//   b_k = w_k − w_{k−1},  h_k = d_k − d_{k−1}   (R_{−1} v_{−1} = 0, w_{−1} = 0).
// Σ_k ‖u_k‖² = (1/δ²) Σ_k ‖J_k x + h_k‖² gives P = κ Σ J_kᵀJ_k, q = κ Σ J_kᵀh_k,
// constant κ/2 Σ ‖h_k‖², κ = 2/δ².
// b_k[s] is nonzero only for the (at most four) slots of samples k − 1 and
// k, so the sums over k visit those; the v–v diagonal is constant
// (IndexEffort) and the v_k–f entries are written only for the slots
// of samples k − 1..k + 1 (zero elsewhere), after zeroing last tick's.
void OffsetFormulation::UpdateTerms(const IsmpcTick& tick) {
  const int C = config_.control_samples, F = config_.max_footsteps, nv = 2 * C;
  const double d = config_.delta_s, kappa = 2.0 / (d * d);
  const Eigen::VectorXd& c = tick.stability->coefficients();
  const SampleBoxes& sb = boxes();
  for (int k = 0; k < C; ++k) {
    h_.col(k) =
        sb.data_centre.col(k) - (k > 0 ? Eigen::Vector2d(sb.data_centre.col(k - 1)) : tick.zmp);
    moves_[k] = k == 0 || sb.slot_a[k] != sb.slot_a[k - 1] || sb.slot_b[k] != sb.slot_b[k - 1] ||
                sb.wa[k] != sb.wa[k - 1] ||
                sb.wb[k] != sb.wb[k - 1];  // else w_k = w_{k−1}: b_k = 0
  }
  // One pass over the samples for everything of sample k (every sum runs
  // over k in increasing order).
  bb_.setZero();                    // Σ_k b_k b_kᵀ
  cb_.setZero();                    // Σ_k c_k b_k (stability)
  q_effort_.tail(2 * F).setZero();  // Σ_k b_k h_kᵀ (f part of q, times κ below)
  double constant = 0.0, known_x = 0.0, known_y = 0.0;  // κ/2 Σ‖h_k‖², Σ c_k h_k
  double* P = effort_->mutable_hessian_values();
  double* st = stability_->mutable_values();
  for (int k = 0; k < C; ++k) {
    const double ck = sb.cos[k], sk = sb.sin[k];
    if (moves_[k]) {  // the slots of samples k − 1 and k
      int slots[4], count = 0;
      for (const int s : {sb.slot_a[k], sb.slot_b[k], k > 0 ? sb.slot_a[k - 1] : -1,
                          k > 0 ? sb.slot_b[k - 1] : -1}) {
        if (s >= 0 && std::find(slots, slots + count, s) == slots + count) slots[count++] = s;
      }
      double b[4];
      for (int i = 0; i < count; ++i) b[i] = sb.SlotWeightStep(slots[i], k);
      for (int i = 0; i < count; ++i) {
        if (b[i] == 0.0) continue;
        for (int j = 0; j < count; ++j) bb_(slots[i], slots[j]) += b[i] * b[j];
        q_effort_[nv + slots[i]] += b[i] * h_(0, k);
        q_effort_[nv + F + slots[i]] += b[i] * h_(1, k);
        cb_[slots[i]] += c[k] * b[i];
      }
    }
    // −(R_kᵀ R_{k+1})_{ab}, a: axis of v_k, b: of v_{k+1}; rewritten only
    // where a rotation changed since it was last written.
    const bool same_pair = k + 1 < C && ck == vv_cos_[k] && sk == vv_sin_[k] &&
                           sb.cos[k + 1] == vv_cos_[k + 1] && sb.sin[k + 1] == vv_sin_[k + 1];
    vv_cos_[k] = ck;  // pair k − 1 has read it
    vv_sin_[k] = sk;
    if (k + 1 < C && !same_pair) {
      const double c1 = sb.cos[k + 1], s1 = sb.sin[k + 1];
      auto coupling = [&](int a, int b) {
        return -kappa *
               (RotT(ck, sk, a, 0) * RotT(c1, s1, b, 0) + RotT(ck, sk, a, 1) * RotT(c1, s1, b, 1));
      };
      P[vv_xx_[k]] = coupling(0, 0);
      P[vv_xy_[k]] = coupling(0, 1);
      P[vv_yx_[k]] = coupling(1, 0);
      P[vv_yy_[k]] = coupling(1, 1);
    }
    // v_k–f_s: κ R_kᵀ (b_k[s] − b_{k+1}[s]), for the slots of samples k − 1..k + 1
    // when b_k or b_{k+1} ≠ 0; last tick's entries zeroed first.
    int* written = &arrow_slots_[kMaxArrowSlots * k];
    for (int i = 0; i < arrow_count_[k]; ++i) {
      const int s = written[i];
      P[pf_x_start_[s] + k] = P[pf_x_start_[s] + C + k] = 0.0;
      P[pf_y_start_[s] + k] = P[pf_y_start_[s] + C + k] = 0.0;
    }
    int count = 0;
    const bool moving = moves_[k] || (k + 1 < C && moves_[k + 1]);  // else db = 0
    for (int j = std::max(0, k - 1); moving && j <= std::min(C - 1, k + 1); ++j) {
      for (const int s : {sb.slot_a[j], sb.slot_b[j]}) {
        if (s >= 0 && std::find(written, written + count, s) == written + count) {
          written[count++] = s;
        }
      }
    }
    arrow_count_[k] = count;
    for (int i = 0; i < count; ++i) {
      const int s = written[i];
      const double db = sb.SlotWeightStep(s, k) - (k + 1 < C ? sb.SlotWeightStep(s, k + 1) : 0.0);
      if (db == 0.0) continue;
      P[pf_x_start_[s] + k] = kappa * RotT(ck, sk, 0, 0) * db;
      P[pf_x_start_[s] + C + k] = kappa * RotT(ck, sk, 1, 0) * db;
      P[pf_y_start_[s] + k] = kappa * RotT(ck, sk, 0, 1) * db;
      P[pf_y_start_[s] + C + k] = kappa * RotT(ck, sk, 1, 1) * db;
    }
    // q's offset part and the constant.
    const Eigen::Vector2d dh =
        h_.col(k) - (k + 1 < C ? Eigen::Vector2d(h_.col(k + 1)) : Eigen::Vector2d::Zero());
    for (int a = 0; a < 2; ++a) {
      q_effort_[a * C + k] = kappa * (RotT(ck, sk, a, 0) * dh.x() + RotT(ck, sk, a, 1) * dh.y());
    }
    constant += 0.5 * kappa * h_.col(k).squaredNorm();
    // The ZMP box: bounds of the offsets.
    const Eigen::Vector2d& he = tick.layout->sample(k + 1).half_extent;
    zmp_lo_[k] = -he.x();
    zmp_hi_[k] = he.x();
    zmp_lo_[C + k] = -he.y();
    zmp_hi_[C + k] = he.y();
    // Stability, times δ: Σ_k c_k δu_k = δ rhs; v_k enters δu_k with R_k and
    // δu_{k+1} with −R_k. Pattern: rows (0, 1) of each offset column, then
    // row 0 of the f_x columns, row 1 of the f_y columns.
    const double dc = c[k] - (k + 1 < C ? c[k + 1] : 0.0);
    for (int a = 0; a < 2; ++a) {
      st[2 * (a * C + k)] = dc * RotT(ck, sk, a, 0);
      st[2 * (a * C + k) + 1] = dc * RotT(ck, sk, a, 1);
    }
    known_x += c[k] * h_(0, k);
    known_y += c[k] * h_(1, k);
  }
  for (int s = 0; s < F; ++s) {  // f–f, same axis: upper triangle j ≤ s
    for (int j = 0; j <= s; ++j) {
      P[pf_x_start_[s] + nv + j] = P[pf_y_start_[s] + nv + j] = kappa * bb_(j, s);
    }
  }
  q_effort_.tail(2 * F) *= kappa;
  effort_->SetLinear(q_effort_, constant);
  problem_.SetVariableBounds(blocks_.zmp_offset_x, zmp_lo_.head(C), zmp_hi_.head(C));
  problem_.SetVariableBounds(blocks_.zmp_offset_y, zmp_lo_.tail(C), zmp_hi_.tail(C));
  for (int s = 0; s < F; ++s) st[2 * nv + s] = st[2 * nv + F + s] = cb_[s];
  stability_->mutable_lower()[0] = stability_->mutable_upper()[0] =
      d * tick.stability->rhs()[0] - known_x;
  stability_->mutable_lower()[1] = stability_->mutable_upper()[1] =
      d * tick.stability->rhs()[1] - known_y;
}

// The offsets of z_i = x_z^k + δ Σ_{l<i} u_l from the box centres of the
// guess's footsteps, in the box frames.
void OffsetFormulation::SetZmpGuess(const IsmpcTick& tick, const Eigen::VectorXd& ux,
                                    const Eigen::VectorXd& uy, const Eigen::VectorXd& fx,
                                    const Eigen::VectorXd& fy) {
  if (!updated()) {
    throw std::logic_error("IsmpcProblem::SetInitialGuess: offset formulation before Update");
  }
  const int C = config_.control_samples;
  const SampleBoxes& sb = boxes();
  Eigen::Vector2d z = tick.zmp;
  for (int k = 0; k < C; ++k) {
    z += config_.delta_s * Eigen::Vector2d(ux[k], uy[k]);
    const Eigen::Vector2d e = z - sb.Centre(k, fx.data(), fy.data());
    v_guess_x_[k] = sb.cos[k] * e.x() + sb.sin[k] * e.y();
    v_guess_y_[k] = -sb.sin[k] * e.x() + sb.cos[k] * e.y();
  }
  problem_.SetInitialValues(blocks_.zmp_offset_x, v_guess_x_);
  problem_.SetInitialValues(blocks_.zmp_offset_y, v_guess_y_);
}

// u_k = (z_{k+1} − z_k)/δ with z_{k+1} = c_k(f) + R(θ_k) v_k, z_0 = x_z^k.
void OffsetFormulation::ReadZmpVelocities(const Eigen::VectorXd& x, const IsmpcTick& tick,
                                          Eigen::VectorXd* ux, Eigen::VectorXd* uy) const {
  if (!updated()) {
    throw std::logic_error("IsmpcProblem::ZmpVelocities: offset formulation before Update");
  }
  const int C = config_.control_samples;
  const SampleBoxes& sb = boxes();
  const double* vx = x.data() + problem_.block(blocks_.zmp_offset_x).offset;
  const double* vy = x.data() + problem_.block(blocks_.zmp_offset_y).offset;
  const double* fx = x.data() + problem_.block(blocks_.footstep_x).offset;
  const double* fy = x.data() + problem_.block(blocks_.footstep_y).offset;
  Eigen::Vector2d previous = tick.zmp;
  for (int k = 0; k < C; ++k) {
    const Eigen::Vector2d z =
        sb.Centre(k, fx, fy) + Eigen::Vector2d(sb.cos[k] * vx[k] - sb.sin[k] * vy[k],
                                               sb.sin[k] * vx[k] + sb.cos[k] * vy[k]);
    (*ux)[k] = (z.x() - previous.x()) / config_.delta_s;
    (*uy)[k] = (z.y() - previous.y()) / config_.delta_s;
    previous = z;
  }
}

// The box is the offsets' bounds: their duals shift with the samples.
void OffsetFormulation::ShiftZmpDuals(Eigen::VectorXd*, Eigen::VectorXd* y_bounds) const {
  const int C = config_.control_samples;
  for (model::BlockId block : {blocks_.zmp_offset_x, blocks_.zmp_offset_y})
    ShiftGroups(y_bounds, problem_.block(block).offset, 1, C, 1, true);
}

void OffsetFormulation::ZmpShiftMaps(std::vector<int>*, std::vector<int>* column_from) const {
  const int C = config_.control_samples;
  for (model::BlockId block : {blocks_.zmp_offset_x, blocks_.zmp_offset_y}) {
    const int o = problem_.block(block).offset;
    ShiftMap(column_from, o, 1, C, 1, o);
  }
}

// Columns (v_x,k, v_y,k, f_a,0..F−1) of z_{k+1}, axis a; the offsets come
// before the footsteps (the columns must be sorted).
void OffsetFormulation::SetUpQuantityBases(QuantityBases* bases) const {
  const int C = config_.control_samples, F = config_.max_footsteps;
  const int vx = problem_.block(blocks_.zmp_offset_x).offset;
  const int vy = problem_.block(blocks_.zmp_offset_y).offset;
  for (int a = 0; a < 2; ++a) {
    const int f0 = problem_.block(a == 0 ? blocks_.footstep_x : blocks_.footstep_y).offset;
    if (!(vx + C <= vy && vy + C <= f0)) {
      throw std::logic_error("Quantities: unexpected block order of the offset formulation");
    }
    for (int i = 1; i <= C; ++i) {
      std::vector<int> cols = {vx + i - 1, vy + i - 1};
      for (int s = 0; s < F; ++s) cols.push_back(f0 + s);
      bases->zmp(i, a) = AffineExpression(std::move(cols));
    }
  }
  bases->velocities_are_differences = true;
  bases->coefficients_vary = true;
}

// z_i = c_i(f) + R(θ_i) v_i, sample k = i − 1, from the last Update's boxes.
void OffsetFormulation::RefreshQuantityBases(const IsmpcTick&, QuantityBases* bases) const {
  const int C = config_.control_samples, F = config_.max_footsteps;
  const SampleBoxes& sb = boxes();
  for (int k = 0; k < C; ++k) {
    const double c = sb.cos[k], s = sb.sin[k];
    for (int a = 0; a < 2; ++a) {
      AffineExpression& e = bases->zmp(k + 1, a);
      Eigen::VectorXd& w = e.mutable_coefficients();
      w[0] = a == 0 ? c : s;
      w[1] = a == 0 ? -s : c;
      for (int slot = 0; slot < F; ++slot) w[2 + slot] = sb.SlotWeight(slot, k);
      e.set_constant(sb.data_centre(a, k));
    }
  }
}

}  // namespace steplab::ismpc
