#include "ismpc/ismpc_problem.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace steplab::ismpc {
namespace {

using model::kInfinity;
using model::SparseMatrix;
using Triplets = std::vector<Eigen::Triplet<double, int>>;

// The owner named when a user reaches for one of the formulation's terms.
constexpr const char* kOwner = "the IS-MPC formulation (IsmpcProblem)";

SparseMatrix FromPattern(int rows, int cols, const Triplets& t) {
  SparseMatrix A(rows, cols);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

// Writes value(row, col) into every structural entry of `pattern`, in CSC
// order, to `values` (the term's own value array).
template <typename F>
void WriteCsc(const SparseMatrix& pattern, double* values, F value) {
  int p = 0;
  for (int col = 0; col < pattern.outerSize(); ++col) {
    for (SparseMatrix::InnerIterator it(pattern, col); it; ++it) values[p++] = value(it.row(), col);
  }
}
template <typename F>
void WriteValues(model::LinearConstraint& term, F value) {
  WriteCsc(term.A(), term.mutable_values(), value);
}

// Position of entry (row, col) in the CSC value array of m (set-up only).
int EntryIndex(const SparseMatrix& m, int row, int col) {
  const int* inner = m.innerIndexPtr();
  const int* begin = inner + m.outerIndexPtr()[col];
  const int* end = inner + m.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(begin, end, row);
  if (it == end || *it != row) {
    throw std::logic_error("IsmpcProblem: entry (" + std::to_string(row) + ", " +
                           std::to_string(col) + ") missing from the pattern");
  }
  return static_cast<int>(it - inner);
}

// Start of column col in m's value array, checked to hold rows 0..rows−1
// first (a column every sample's rows enter).
int FullColumnStart(const SparseMatrix& m, int col, int rows) {
  const int start = m.outerIndexPtr()[col];
  for (int r = 0; r < rows; ++r) {
    if (m.outerIndexPtr()[col + 1] - start <= r || m.innerIndexPtr()[start + r] != r) {
      throw std::logic_error("IsmpcProblem: column " + std::to_string(col) + " is not full");
    }
  }
  return start;
}

// (R(θ)ᵀ)_{ab}, axes a, b ∈ {0 (x), 1 (y)}.
double RotT(double c, double s, int a, int b) {
  if (a == b) return c;
  return a == 0 ? s : -s;
}

// [lo, hi] ∩ [reach_lo, reach_hi]; when they do not overlap, the reachable
// point nearest [lo, hi] (physics wins over the kinematic box).
void IntersectReach(double reach_lo, double reach_hi, double* lo, double* hi) {
  if (reach_hi < *lo) {
    *lo = *hi = reach_hi;
  } else if (reach_lo > *hi) {
    *lo = *hi = reach_lo;
  } else {
    *lo = std::max(*lo, reach_lo);
    *hi = std::min(*hi, reach_hi);
  }
}

}  // namespace

IsmpcProblem::IsmpcProblem(const IsmpcProblemConfig& config) : config_(config) {
  if (config_.control_samples < 1 || config_.max_footsteps < 1 || !(config_.delta_s > 0) ||
      !(config_.beta > 0)) {
    throw std::invalid_argument(
        "IsmpcProblem: need control_samples >= 1, max_footsteps >= 1, delta > 0, beta > 0");
  }
  const int C = config_.control_samples, F = config_.max_footsteps;
  cos_.resize(C);
  sin_.resize(C);
  wa_.resize(C);
  wb_.resize(C);
  slot_a_.resize(C);
  slot_b_.resize(C);
  data_centre_.resize(2, C);
  zmp_lo_.resize(2 * C);
  zmp_hi_.resize(2 * C);
  kin_lo_.resize(2 * F);
  kin_hi_.resize(2 * F);
  f_lo_.resize(F);
  f_hi_.resize(F);
  fx_ref_.resize(F);
  fy_ref_.resize(F);
  q_f_.resize(2 * F);
  kin_cos_.resize(F);
  kin_sin_.resize(F);
  dyn_rhs_ = Eigen::VectorXd::Zero(2 * C);
  z_guess_.resize(C);
  if (config_.formulation == Formulation::kOffset) {
    h_.resize(2, C);
    moves_.resize(C);
    bb_.resize(F, F);
    q_effort_.resize(2 * C + 2 * F);
    cb_.resize(F);
    v_guess_x_.resize(C);
    v_guess_y_.resize(C);
    BuildOffsetStructure();
  } else {
    BuildStructure();
  }
  problem_.SealTerms(kOwner);
  quantities_ = std::make_unique<Quantities>(*this);
}

Parameter& IsmpcProblem::AddParameter(const std::string& name, double value) {
  if (name.empty()) throw std::invalid_argument("IsmpcProblem::AddParameter: empty name");
  for (const auto& p : parameters_) {
    if (p->name() == name) {
      throw std::invalid_argument("IsmpcProblem::AddParameter: duplicate parameter '" + name + "'");
    }
  }
  parameters_.push_back(std::make_unique<Parameter>(name, value));
  return *parameters_.back();
}

UserConstraint& IsmpcProblem::AddLinearConstraint(const std::string& name,
                                                  const std::vector<Row>& rows, Bound lower,
                                                  Bound upper,
                                                  const UserConstraintOptions& options) {
  user_constraints_.push_back(std::make_unique<UserConstraint>(
      name, rows, std::move(lower), std::move(upper), options, quantities_.get(), &problem_));
  return *user_constraints_.back();
}

void IsmpcProblem::SyncUserTerms() {
  if (!updated_) return;  // nothing to sync from yet: the rows stay unbounded
  for (const auto& c : user_constraints_) c->Sync();
}

void IsmpcProblem::AddFootstepCost() {
  const int F = config_.max_footsteps;
  SparseMatrix Pf(2 * F, 2 * F);
  Pf.setIdentity();
  Pf *= 2.0 * config_.beta;
  footstep_cost_ =
      &problem_.AddQuadraticCost("footstep_tracking", {blocks_.footstep_x, blocks_.footstep_y}, Pf,
                                 Eigen::VectorXd::Zero(2 * F));
}

void IsmpcProblem::AddKinematicRows() {
  const int F = config_.max_footsteps;
  model::Problem& p = problem_;
  // Rows 2s, 2s+1 for slot s; local columns [f_x | f_y].
  Triplets t;
  for (int s = 0; s < F; ++s) {
    for (int r = 2 * s; r <= 2 * s + 1; ++r) {
      t.emplace_back(r, s, 1.0);
      t.emplace_back(r, F + s, 1.0);
      if (s >= 1) {
        t.emplace_back(r, s - 1, 1.0);
        t.emplace_back(r, F + s - 1, 1.0);
      }
    }
  }
  kinematic_ = &p.AddLinearConstraint("kinematic", {blocks_.footstep_x, blocks_.footstep_y},
                        FromPattern(2 * F, 2 * F, t), Eigen::VectorXd::Constant(2 * F, -kInfinity),
                        Eigen::VectorXd::Constant(2 * F, kInfinity));
}

void IsmpcProblem::BuildStructure() {
  const int C = config_.control_samples, F = config_.max_footsteps;
  const bool sparse = config_.formulation == Formulation::kSparse;
  model::Problem& p = problem_;
  blocks_.zmp_velocity_x = p.AddVariables("zmp_velocity_x", C);
  blocks_.zmp_velocity_y = p.AddVariables("zmp_velocity_y", C);
  blocks_.footstep_x = p.AddVariables("footstep_x", F);
  blocks_.footstep_y = p.AddVariables("footstep_y", F);
  if (sparse) {
    blocks_.zmp_x = p.AddVariables("zmp_x", C);
    blocks_.zmp_y = p.AddVariables("zmp_y", C);
  }

  // Costs.
  {
    SparseMatrix P(2 * C, 2 * C);
    P.setIdentity();
    P *= 2.0;
    p.AddQuadraticCost("zmp_velocity_effort", {blocks_.zmp_velocity_x, blocks_.zmp_velocity_y}, P,
                       Eigen::VectorXd::Zero(2 * C));
  }
  AddFootstepCost();

  // ZMP box: rows 2(i−1), 2(i−1)+1 for sample i = 1..C. Local columns:
  // [u_x | u_y | f_x | f_y] (condensed) or [z_x | z_y | f_x | f_y] (sparse).
  {
    Triplets t;
    for (int i = 1; i <= C; ++i) {
      for (int r = 2 * (i - 1); r <= 2 * (i - 1) + 1; ++r) {
        if (sparse) {
          t.emplace_back(r, i - 1, 1.0);
          t.emplace_back(r, C + i - 1, 1.0);
        } else {
          for (int l = 0; l < i; ++l) {
            t.emplace_back(r, l, 1.0);
            t.emplace_back(r, C + l, 1.0);
          }
        }
        for (int s = 0; s < 2 * F; ++s) t.emplace_back(r, 2 * C + s, 1.0);
      }
    }
    const model::BlockId zx = sparse ? blocks_.zmp_x : blocks_.zmp_velocity_x;
    const model::BlockId zy = sparse ? blocks_.zmp_y : blocks_.zmp_velocity_y;
    zmp_box_ = &p.AddLinearConstraint("zmp_box", {zx, zy, blocks_.footstep_x, blocks_.footstep_y},
                          FromPattern(2 * C, 2 * C + 2 * F, t),
                          Eigen::VectorXd::Constant(2 * C, -kInfinity),
                          Eigen::VectorXd::Constant(2 * C, kInfinity));
  }

  AddKinematicRows();

  // Stability: row 0 on u_x, row 1 on u_y.
  {
    Triplets t;
    for (int i = 0; i < C; ++i) {
      t.emplace_back(0, i, 1.0);
      t.emplace_back(1, C + i, 1.0);
    }
    stability_ = &p.AddLinearConstraint("stability", {blocks_.zmp_velocity_x, blocks_.zmp_velocity_y},
                          FromPattern(2, 2 * C, t), Eigen::Vector2d::Zero(),
                          Eigen::Vector2d::Zero());
  }

  // ZMP integration (sparse): local columns [u_x | u_y | z_x | z_y].
  if (sparse) {
    Triplets t;
    const double d = config_.delta_s;
    for (int axis = 0; axis < 2; ++axis) {
      for (int i = 0; i < C; ++i) {
        const int r = axis * C + i;
        t.emplace_back(r, axis * C + i, -d);
        t.emplace_back(r, 2 * C + axis * C + i, 1.0);
        if (i >= 1) t.emplace_back(r, 2 * C + axis * C + i - 1, -1.0);
      }
    }
    zmp_dynamics_ = &p.AddLinearConstraint(
        "zmp_dynamics",
        {blocks_.zmp_velocity_x, blocks_.zmp_velocity_y, blocks_.zmp_x, blocks_.zmp_y},
        FromPattern(2 * C, 4 * C, t), dyn_rhs_, dyn_rhs_);
  }
  IndexZmpBox();
}

// zmp_box local columns [z_x | z_y | f_x | f_y] (sparse) or [u_x | u_y | f_x |
// f_y] (condensed): column l of z/u holds sample l's two rows (sparse) or the
// rows of samples l..C−1 (condensed); a footstep column holds all 2C rows.
void IsmpcProblem::IndexZmpBox() {
  const int C = config_.control_samples, F = config_.max_footsteps;
  const SparseMatrix& A = zmp_box_->A();
  box_zx_start_.resize(C);
  box_zy_start_.resize(C);
  const int rows_per_column = config_.formulation == Formulation::kSparse ? 2 : 0;
  for (int l = 0; l < C; ++l) {
    box_zx_start_[l] = EntryIndex(A, 2 * l, l);
    box_zy_start_[l] = EntryIndex(A, 2 * l, C + l);
    const int rows = rows_per_column > 0 ? rows_per_column : 2 * (C - l);
    if (A.outerIndexPtr()[l + 1] - box_zx_start_[l] != rows ||
        A.outerIndexPtr()[C + l + 1] - box_zy_start_[l] != rows) {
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

// The offset effort's pattern (BuildOffsetStructure), local columns
// [v_x | v_y | f_x | f_y]. The diagonal κ(2, …, 2, 1) per axis is constant
// and written here; the v–f arrow starts at zero.
void IsmpcProblem::IndexOffsetEffort() {
  const int C = config_.control_samples, F = config_.max_footsteps, nv = 2 * C;
  const double d = config_.delta_s, kappa = 2.0 / (d * d);
  const SparseMatrix& P = offset_effort_->P();
  double* values = offset_effort_->mutable_hessian_values();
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
  // The stability rows, as UpdateOffsetTerms writes them: rows (0, 1) of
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

// Offset formulation: local columns [v_x | v_y | f_x | f_y] (C, C, F, F).
void IsmpcProblem::BuildOffsetStructure() {
  const int C = config_.control_samples, F = config_.max_footsteps;
  const int n = 2 * C + 2 * F, fx = 2 * C, fy = 2 * C + F;
  model::Problem& p = problem_;
  blocks_.zmp_offset_x = p.AddVariables("zmp_offset_x", C);
  blocks_.zmp_offset_y = p.AddVariables("zmp_offset_y", C);
  blocks_.footstep_x = p.AddVariables("footstep_x", F);
  blocks_.footstep_y = p.AddVariables("footstep_y", F);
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
    offset_effort_ = &p.AddQuadraticCost("zmp_velocity_effort", vf, FromPattern(n, n, t),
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
  IndexOffsetEffort();
}

void IsmpcProblem::Update(const IsmpcTick& tick) {
  if (!tick.layout || !tick.plan || !tick.nominal || !tick.stability) {
    throw std::invalid_argument("IsmpcProblem::Update: incomplete tick data");
  }
  if (tick.layout->control_samples() != config_.control_samples ||
      tick.layout->max_adaptable() > config_.max_footsteps) {
    throw std::invalid_argument("IsmpcProblem::Update: layout does not match the problem");
  }
  UpdateSamples(tick);
  UpdateKinematic(tick);
  UpdateFootstepCost(tick);
  if (config_.formulation == Formulation::kOffset) {
    UpdateOffsetTerms(tick);
  } else {
    UpdateZmpBoxAndStability(tick);
  }
  quantities_->Refresh(tick);
  SyncUserTerms();
}

void IsmpcProblem::UpdateZmpBoxAndStability(const IsmpcTick& tick) {
  UpdateZmpBox(tick);

  // Stability: one entry per column, c_i on u_x,i then on u_y,i.
  const int C = config_.control_samples;
  const Eigen::VectorXd& c = tick.stability->coefficients();
  double* st = stability_->mutable_values();
  std::copy(c.data(), c.data() + C, st);
  std::copy(c.data(), c.data() + C, st + C);
  stability_->mutable_lower() = tick.stability->rhs();
  stability_->mutable_upper() = tick.stability->rhs();

  if (config_.formulation == Formulation::kSparse) {
    model::LinearConstraint& dyn = *zmp_dynamics_;
    dyn.mutable_lower()[0] = dyn.mutable_upper()[0] = tick.zmp.x();
    dyn.mutable_lower()[C] = dyn.mutable_upper()[C] = tick.zmp.y();
  }
}

void IsmpcProblem::UpdateSamples(const IsmpcTick& tick) {
  const HorizonLayout& layout = *tick.layout;
  const walk::FootstepPlan& plan = *tick.plan;
  for (int k = 0; k < config_.control_samples; ++k) {
    const SampleSupport& s = layout.sample(k + 1);
    const bool single = s.foot_b == s.foot_a;
    if (k > 0 && s.yaw_rad == layout.sample(k).yaw_rad) {  // most samples: no trigonometry
      cos_[k] = cos_[k - 1];
      sin_[k] = sin_[k - 1];
    } else {
      cos_[k] = std::cos(s.yaw_rad);
      sin_[k] = std::sin(s.yaw_rad);
    }
    slot_a_[k] = layout.slot(s.foot_a);
    slot_b_[k] = single ? -1 : layout.slot(s.foot_b);
    wa_[k] = single ? s.weight_a + s.weight_b : s.weight_a;
    wb_[k] = single ? 0.0 : s.weight_b;
    Eigen::Vector2d cd = Eigen::Vector2d::Zero();
    if (slot_a_[k] < 0) cd += wa_[k] * plan.steps[s.foot_a].position;
    if (slot_b_[k] < 0 && wb_[k] != 0.0) cd += wb_[k] * plan.steps[s.foot_b].position;
    data_centre_.col(k) = cd;
  }
  updated_ = true;
}

Eigen::Vector2d IsmpcProblem::BoxCentre(int k, const double* fx, const double* fy) const {
  Eigen::Vector2d c = data_centre_.col(k);
  if (slot_a_[k] >= 0) c += wa_[k] * Eigen::Vector2d(fx[slot_a_[k]], fy[slot_a_[k]]);
  if (slot_b_[k] >= 0) c += wb_[k] * Eigen::Vector2d(fx[slot_b_[k]], fy[slot_b_[k]]);
  return c;
}

// Rows 2k, 2k+1 (sample k + 1, box frame x', y'):
//   R(θ_k)ᵀ (p_z − w_a f_a − w_b f_b) within the bounds,
// so the ZMP columns get (cos, −sin) on x and (sin, cos) on y (times δ,
// condensed, in every column l ≤ k) and a slot's columns the same times −w.
// Only the slots of sample k are nonzero; the ones written last are zeroed
// first. A sample whose rotation, slots and weights are the ones last
// written (most of them from tick to tick) is skipped.
void IsmpcProblem::UpdateZmpBox(const IsmpcTick& tick) {
  const int C = config_.control_samples;
  const HorizonLayout& layout = *tick.layout;
  const bool sparse = config_.formulation == Formulation::kSparse;
  const double d = config_.delta_s;
  model::LinearConstraint& box = *zmp_box_;
  double* values = box.mutable_values(0, 0);  // marks nothing: each write range is marked
  for (int k = 0; k < C; ++k) {
    const double ca = cos_[k], sa = sin_[k];
    const bool same_rotation = ca == box_cos_[k] && sa == box_sin_[k];
    const bool same_slots = slot_a_[k] == box_slot_a_[k] && slot_b_[k] == box_slot_b_[k] &&
                            wa_[k] == box_wa_[k] && wb_[k] == box_wb_[k];
    if (same_rotation && same_slots) continue;  // sample k's entries are as written
    if (same_rotation) {
    } else if (sparse) {
      box.MarkValuesChanged(box_zx_start_[k], box_zx_start_[k] + 2);
      box.MarkValuesChanged(box_zy_start_[k], box_zy_start_[k] + 2);
      values[box_zx_start_[k]] = ca;
      values[box_zx_start_[k] + 1] = -sa;
      values[box_zy_start_[k]] = sa;
      values[box_zy_start_[k] + 1] = ca;
    } else {  // rows of sample k in columns l ≤ k
      for (int l = 0; l <= k; ++l) {
        const int ox = box_zx_start_[l] + 2 * (k - l), oy = box_zy_start_[l] + 2 * (k - l);
        box.MarkValuesChanged(ox, ox + 2);
        box.MarkValuesChanged(oy, oy + 2);
        values[ox] = d * ca;
        values[ox + 1] = d * -sa;
        values[oy] = d * sa;
        values[oy + 1] = d * ca;
      }
    }
    for (const int old : {box_slot_a_[k], box_slot_b_[k]}) {
      if (old < 0) continue;
      box.MarkValuesChanged(box_fx_start_[old] + 2 * k, box_fx_start_[old] + 2 * k + 2);
      box.MarkValuesChanged(box_fy_start_[old] + 2 * k, box_fy_start_[old] + 2 * k + 2);
      values[box_fx_start_[old] + 2 * k] = values[box_fx_start_[old] + 2 * k + 1] = 0.0;
      values[box_fy_start_[old] + 2 * k] = values[box_fy_start_[old] + 2 * k + 1] = 0.0;
    }
    for (const int slot : {slot_a_[k], slot_b_[k]}) {
      if (slot < 0) continue;
      const double w = SlotWeight(slot, k);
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
    box_slot_a_[k] = slot_a_[k];
    box_slot_b_[k] = slot_b_[k];
    box_wa_[k] = wa_[k];
    box_wb_[k] = wb_[k];
  }
  for (int k = 0; k < C; ++k) {
    const double hx = layout.sample(k + 1).half_extent.x();
    const double hy = layout.sample(k + 1).half_extent.y();
    // Known part of R(θ)ᵀ(p_z − c) moved to the bounds.
    const Eigen::Vector2d v = sparse ? Eigen::Vector2d(-data_centre_.col(k))
                                     : Eigen::Vector2d(tick.zmp - data_centre_.col(k));
    const double vx = cos_[k] * v.x() + sin_[k] * v.y();
    const double vy = -sin_[k] * v.x() + cos_[k] * v.y();
    zmp_lo_[2 * k] = -hx - vx;
    zmp_hi_[2 * k] = hx - vx;
    zmp_lo_[2 * k + 1] = -hy - vy;
    zmp_hi_[2 * k + 1] = hy - vy;
  }
  box.mutable_lower() = zmp_lo_;
  box.mutable_upper() = zmp_hi_;
}

// With z_k the ZMP at sample k + 1 (z_{−1} = x_z^k), w_k[s] the weight of
// slot s in its box centre and d_k the data feet's part of it,
//   δ u_k = z_k − z_{k−1} = R_k v_k − R_{k−1} v_{k−1} + Σ_s b_k[s] f_s + h_k,
//   b_k = w_k − w_{k−1},  h_k = d_k − d_{k−1}   (R_{−1} v_{−1} = 0, w_{−1} = 0).
// Σ_k ‖u_k‖² = (1/δ²) Σ_k ‖J_k x + h_k‖² gives P = κ Σ J_kᵀJ_k, q = κ Σ J_kᵀh_k,
// constant κ/2 Σ ‖h_k‖², κ = 2/δ².
// b_k[s] is nonzero only for the (at most four) slots of samples k − 1 and
// k, so the sums over k visit those; the v–v diagonal is constant
// (IndexOffsetEffort) and the v_k–f entries are written only for the slots
// of samples k − 1..k + 1 (zero elsewhere), after zeroing last tick's.
void IsmpcProblem::UpdateOffsetTerms(const IsmpcTick& tick) {
  const int C = config_.control_samples, F = config_.max_footsteps, nv = 2 * C;
  const double d = config_.delta_s, kappa = 2.0 / (d * d);
  const Eigen::VectorXd& c = tick.stability->coefficients();
  for (int k = 0; k < C; ++k) {
    h_.col(k) = data_centre_.col(k) - (k > 0 ? Eigen::Vector2d(data_centre_.col(k - 1)) : tick.zmp);
    moves_[k] = k == 0 || slot_a_[k] != slot_a_[k - 1] || slot_b_[k] != slot_b_[k - 1] ||
                wa_[k] != wa_[k - 1] || wb_[k] != wb_[k - 1];  // else w_k = w_{k−1}: b_k = 0
  }
  // One pass over the samples for everything of sample k (every sum runs
  // over k in increasing order).
  bb_.setZero();                     // Σ_k b_k b_kᵀ
  cb_.setZero();                     // Σ_k c_k b_k (stability)
  q_effort_.tail(2 * F).setZero();   // Σ_k b_k h_kᵀ (f part of q, times κ below)
  double constant = 0.0, known_x = 0.0, known_y = 0.0;  // κ/2 Σ‖h_k‖², Σ c_k h_k
  double* P = offset_effort_->mutable_hessian_values();
  double* st = stability_->mutable_values();
  for (int k = 0; k < C; ++k) {
    const double ck = cos_[k], sk = sin_[k];
    if (moves_[k]) {  // the slots of samples k − 1 and k
      int slots[4], count = 0;
      for (const int s : {slot_a_[k], slot_b_[k], k > 0 ? slot_a_[k - 1] : -1,
                          k > 0 ? slot_b_[k - 1] : -1}) {
        if (s >= 0 && std::find(slots, slots + count, s) == slots + count) slots[count++] = s;
      }
      double b[4];
      for (int i = 0; i < count; ++i) b[i] = SlotWeightStep(slots[i], k);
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
                           cos_[k + 1] == vv_cos_[k + 1] && sin_[k + 1] == vv_sin_[k + 1];
    vv_cos_[k] = ck;  // pair k − 1 has read it
    vv_sin_[k] = sk;
    if (k + 1 < C && !same_pair) {
      const double c1 = cos_[k + 1], s1 = sin_[k + 1];
      auto coupling = [&](int a, int b) {
        return -kappa * (RotT(ck, sk, a, 0) * RotT(c1, s1, b, 0) +
                         RotT(ck, sk, a, 1) * RotT(c1, s1, b, 1));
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
      for (const int s : {slot_a_[j], slot_b_[j]}) {
        if (s >= 0 && std::find(written, written + count, s) == written + count) {
          written[count++] = s;
        }
      }
    }
    arrow_count_[k] = count;
    for (int i = 0; i < count; ++i) {
      const int s = written[i];
      const double db = SlotWeightStep(s, k) - (k + 1 < C ? SlotWeightStep(s, k + 1) : 0.0);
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
  offset_effort_->SetLinear(q_effort_, constant);
  problem_.SetVariableBounds(blocks_.zmp_offset_x, zmp_lo_.head(C), zmp_hi_.head(C));
  problem_.SetVariableBounds(blocks_.zmp_offset_y, zmp_lo_.tail(C), zmp_hi_.tail(C));
  for (int s = 0; s < F; ++s) st[2 * nv + s] = st[2 * nv + F + s] = cb_[s];
  stability_->mutable_lower()[0] = stability_->mutable_upper()[0] =
      d * tick.stability->rhs()[0] - known_x;
  stability_->mutable_lower()[1] = stability_->mutable_upper()[1] =
      d * tick.stability->rhs()[1] - known_y;
}

void IsmpcProblem::UpdateKinematic(const IsmpcTick& tick) {
  const int F = config_.max_footsteps;
  const HorizonLayout& layout = *tick.layout;
  const walk::FootstepPlan& plan = *tick.plan;
  const int first = layout.first_adaptable(), used = layout.num_adaptable();
  const walk::RobotParams& robot = config_.robot;
  model::LinearConstraint& kin = *kinematic_;
  // Rotation of the previous foot of slot s (data: the plan's yaw).
  for (int s = 0; s < F; ++s) {
    const int j = first + s - 1;
    const double th = j < plan.size() ? plan.steps[j].yaw_rad : 0.0;
    kin_cos_[s] = std::cos(th);
    kin_sin_[s] = std::sin(th);
  }
  WriteValues(kin, [&](int row, int col) {
    const int s = row / 2;
    const bool xr = (row % 2) == 0;
    const double ca = kin_cos_[s], sa = kin_sin_[s];
    const bool x_col = col < F;
    const int slot = x_col ? col : col - F;
    const double sign = slot == s ? 1.0 : -1.0;  // p_f^j − p_f^{j−1}
    if (x_col) return sign * (xr ? ca : -sa);
    return sign * (xr ? sa : ca);
  });
  for (int s = 0; s < F; ++s) {
    if (s >= used) {
      kin_lo_[2 * s] = kin_lo_[2 * s + 1] = -kInfinity;
      kin_hi_[2 * s] = kin_hi_[2 * s + 1] = kInfinity;
      continue;
    }
    const int j = first + s;
    const double ca = kin_cos_[s], sa = kin_sin_[s];
    const double ell = plan.steps[j].foot == walk::Foot::kLeft ? robot.ell_m : -robot.ell_m;
    // Offset (0, ±ℓ) plus, for slot 0, the data previous foot R(θ)ᵀ p_{j−1}.
    double ox = 0.0, oy = ell;
    if (s == 0) {
      const Eigen::Vector2d& q = plan.steps[j - 1].position;
      ox += ca * q.x() + sa * q.y();
      oy += -sa * q.x() + ca * q.y();
    }
    kin_lo_[2 * s] = ox - 0.5 * robot.d_ax_m;
    kin_hi_[2 * s] = ox + 0.5 * robot.d_ax_m;
    kin_lo_[2 * s + 1] = oy - 0.5 * robot.d_ay_m;
    kin_hi_[2 * s + 1] = oy + 0.5 * robot.d_ay_m;
    if (s == 0 && tick.reach.active && tick.reach.step == j) {
      for (int axis = 0; axis < 2; ++axis) {
        IntersectReach(tick.reach.lo_m[axis], tick.reach.hi_m[axis], &kin_lo_[axis],
                       &kin_hi_[axis]);
      }
    }
  }
  kin.mutable_lower() = kin_lo_;
  kin.mutable_upper() = kin_hi_;
}

void IsmpcProblem::UpdateFootstepCost(const IsmpcTick& tick) {
  const int F = config_.max_footsteps;
  const HorizonLayout& layout = *tick.layout;
  const walk::FootstepPlan& nominal = *tick.nominal;
  const int first = layout.first_adaptable(), used = layout.num_adaptable();
  double constant = 0.0;
  for (int s = 0; s < F; ++s) {
    const int j = std::min(first + s, nominal.size() - 1);
    const Eigen::Vector2d ref = nominal.steps[j].position;
    fx_ref_[s] = ref.x();
    fy_ref_[s] = ref.y();
    q_f_[s] = -2.0 * config_.beta * ref.x();
    q_f_[F + s] = -2.0 * config_.beta * ref.y();
    constant += config_.beta * ref.squaredNorm();
    f_lo_[s] = s < used ? -kInfinity : ref.x();
    f_hi_[s] = s < used ? kInfinity : ref.x();
  }
  footstep_cost_->SetLinear(q_f_, constant);
  problem_.SetVariableBounds(blocks_.footstep_x, f_lo_, f_hi_);
  for (int s = 0; s < F; ++s) {
    f_lo_[s] = s < used ? -kInfinity : fy_ref_[s];
    f_hi_[s] = s < used ? kInfinity : fy_ref_[s];
  }
  problem_.SetVariableBounds(blocks_.footstep_y, f_lo_, f_hi_);
}

void IsmpcProblem::SetInitialGuess(const IsmpcTick& tick, const Eigen::VectorXd& ux,
                                   const Eigen::VectorXd& uy) {
  const int C = config_.control_samples, F = config_.max_footsteps;
  if (ux.size() != C || uy.size() != C) {
    throw std::invalid_argument("IsmpcProblem::SetInitialGuess: need C = " + std::to_string(C) +
                                " ZMP velocities per axis");
  }
  const HorizonLayout& layout = *tick.layout;
  for (int s = 0; s < F; ++s) {
    const int j = std::min(layout.first_adaptable() + s, tick.plan->size() - 1);
    fx_ref_[s] = tick.plan->steps[j].position.x();
    fy_ref_[s] = tick.plan->steps[j].position.y();
  }
  problem_.SetInitialValues(blocks_.footstep_x, fx_ref_);
  problem_.SetInitialValues(blocks_.footstep_y, fy_ref_);
  if (config_.formulation == Formulation::kOffset) {
    if (!updated_) {
      throw std::logic_error("IsmpcProblem::SetInitialGuess: offset formulation before Update");
    }
    Eigen::Vector2d z = tick.zmp;
    for (int k = 0; k < C; ++k) {
      z += config_.delta_s * Eigen::Vector2d(ux[k], uy[k]);
      const Eigen::Vector2d e = z - BoxCentre(k, fx_ref_.data(), fy_ref_.data());
      v_guess_x_[k] = cos_[k] * e.x() + sin_[k] * e.y();
      v_guess_y_[k] = -sin_[k] * e.x() + cos_[k] * e.y();
    }
    problem_.SetInitialValues(blocks_.zmp_offset_x, v_guess_x_);
    problem_.SetInitialValues(blocks_.zmp_offset_y, v_guess_y_);
    return;
  }
  problem_.SetInitialValues(blocks_.zmp_velocity_x, ux);
  problem_.SetInitialValues(blocks_.zmp_velocity_y, uy);
  if (config_.formulation == Formulation::kSparse) {
    Eigen::VectorXd& z = z_guess_;
    double acc = tick.zmp.x();
    for (int i = 0; i < C; ++i) z[i] = (acc += config_.delta_s * ux[i]);
    problem_.SetInitialValues(blocks_.zmp_x, z);
    acc = tick.zmp.y();
    for (int i = 0; i < C; ++i) z[i] = (acc += config_.delta_s * uy[i]);
    problem_.SetInitialValues(blocks_.zmp_y, z);
  }
}

void IsmpcProblem::ZmpVelocities(const model::Solution& solution, const IsmpcTick& tick,
                                 Eigen::VectorXd* ux, Eigen::VectorXd* uy) const {
  const int C = config_.control_samples;
  if (solution.x.size() != problem_.num_variables()) {
    throw std::invalid_argument("IsmpcProblem::ZmpVelocities: the solution has " +
                                std::to_string(solution.x.size()) + " variables, the problem " +
                                std::to_string(problem_.num_variables()));
  }
  if (ux->size() != C) ux->resize(C);
  if (uy->size() != C) uy->resize(C);
  const Eigen::VectorXd& x = solution.x;
  if (config_.formulation != Formulation::kOffset) {
    *ux = x.segment(problem_.block(blocks_.zmp_velocity_x).offset, C);
    *uy = x.segment(problem_.block(blocks_.zmp_velocity_y).offset, C);
    return;
  }
  if (!updated_) {
    throw std::logic_error("IsmpcProblem::ZmpVelocities: offset formulation before Update");
  }
  const double* vx = x.data() + problem_.block(blocks_.zmp_offset_x).offset;
  const double* vy = x.data() + problem_.block(blocks_.zmp_offset_y).offset;
  const double* fx = x.data() + problem_.block(blocks_.footstep_x).offset;
  const double* fy = x.data() + problem_.block(blocks_.footstep_y).offset;
  Eigen::Vector2d previous = tick.zmp;
  for (int k = 0; k < C; ++k) {
    const Eigen::Vector2d z =
        BoxCentre(k, fx, fy) +
        Eigen::Vector2d(cos_[k] * vx[k] - sin_[k] * vy[k], sin_[k] * vx[k] + cos_[k] * vy[k]);
    (*ux)[k] = (z.x() - previous.x()) / config_.delta_s;
    (*uy)[k] = (z.y() - previous.y()) / config_.delta_s;
    previous = z;
  }
}

}  // namespace steplab::ismpc
