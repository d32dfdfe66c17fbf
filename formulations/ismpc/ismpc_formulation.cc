#include "ismpc/ismpc_formulation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "ismpc/formulation_util.h"

namespace steplab::ismpc {
namespace {

using internal::FromPattern;
using internal::MapPairs;
using internal::ShiftGroups;
using internal::ShiftMap;
using internal::Triplets;
using model::kInfinity;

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

const IsmpcProblemConfig& Checked(const IsmpcProblemConfig& c) {
  if (c.control_samples < 1 || c.max_footsteps < 1 || !(c.delta_s > 0) || !(c.beta > 0)) {
    throw std::invalid_argument(
        "IsmpcProblem: need control_samples >= 1, max_footsteps >= 1, delta > 0, beta > 0");
  }
  return c;
}

}  // namespace

// ---- per-sample support boxes ----------------------------------------------

void SampleBoxes::Resize(int C) {
  cos.resize(C);
  sin.resize(C);
  wa.resize(C);
  wb.resize(C);
  slot_a.resize(C);
  slot_b.resize(C);
  data_centre.resize(2, C);
}

void SampleBoxes::Update(const IsmpcTick& tick) {
  const HorizonLayout& layout = *tick.layout;
  const walk::FootstepPlan& plan = *tick.plan;
  for (int k = 0; k < cos.size(); ++k) {
    const SampleSupport& s = layout.sample(k + 1);
    const bool single = s.foot_b == s.foot_a;
    if (k > 0 && s.yaw_rad == layout.sample(k).yaw_rad) {  // most samples: no trigonometry
      cos[k] = cos[k - 1];
      sin[k] = sin[k - 1];
    } else {
      cos[k] = std::cos(s.yaw_rad);
      sin[k] = std::sin(s.yaw_rad);
    }
    slot_a[k] = layout.slot(s.foot_a);
    slot_b[k] = single ? -1 : layout.slot(s.foot_b);
    wa[k] = single ? s.weight_a + s.weight_b : s.weight_a;
    wb[k] = single ? 0.0 : s.weight_b;
    Eigen::Vector2d cd = Eigen::Vector2d::Zero();
    if (slot_a[k] < 0) cd += wa[k] * plan.steps[s.foot_a].position;
    if (slot_b[k] < 0 && wb[k] != 0.0) cd += wb[k] * plan.steps[s.foot_b].position;
    data_centre.col(k) = cd;
  }
}

Eigen::Vector2d SampleBoxes::Centre(int k, const double* fx, const double* fy) const {
  Eigen::Vector2d c = data_centre.col(k);
  if (slot_a[k] >= 0) c += wa[k] * Eigen::Vector2d(fx[slot_a[k]], fy[slot_a[k]]);
  if (slot_b[k] >= 0) c += wb[k] * Eigen::Vector2d(fx[slot_b[k]], fy[slot_b[k]]);
  return c;
}

// ---- set-up ----------------------------------------------------------------

IsmpcFormulation::IsmpcFormulation(const IsmpcProblemConfig& config) : config_(Checked(config)) {
  const int C = config_.control_samples, F = config_.max_footsteps;
  boxes_.Resize(C);
  kin_lo_.resize(2 * F);
  kin_hi_.resize(2 * F);
  f_lo_.resize(F);
  f_hi_.resize(F);
  fx_ref_.resize(F);
  fy_ref_.resize(F);
  q_f_.resize(2 * F);
  kin_cos_.resize(F);
  kin_sin_.resize(F);
  f_guess_x_.resize(F);
  f_guess_y_.resize(F);
}

IsmpcFormulation::~IsmpcFormulation() = default;

void IsmpcFormulation::AddFootstepBlocks() {
  blocks_.footstep_x = problem_.AddVariables("footstep_x", config_.max_footsteps);
  blocks_.footstep_y = problem_.AddVariables("footstep_y", config_.max_footsteps);
}

void IsmpcFormulation::AddFootstepCost() {
  const int F = config_.max_footsteps;
  model::SparseMatrix Pf(2 * F, 2 * F);
  Pf.setIdentity();
  Pf *= 2.0 * config_.beta;
  footstep_cost_ =
      &problem_.AddQuadraticCost("footstep_tracking", {blocks_.footstep_x, blocks_.footstep_y}, Pf,
                                 Eigen::VectorXd::Zero(2 * F));
}

void IsmpcFormulation::AddKinematicRows() {
  const int F = config_.max_footsteps;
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
  kinematic_ = &problem_.AddLinearConstraint(
      "kinematic", {blocks_.footstep_x, blocks_.footstep_y}, FromPattern(2 * F, 2 * F, t),
      Eigen::VectorXd::Constant(2 * F, -kInfinity), Eigen::VectorXd::Constant(2 * F, kInfinity));
}

void IsmpcFormulation::FinishSetUp() {
  problem_.SealTerms(internal::kOwner);
  quantities_ = std::make_unique<Quantities>(*this);
}

// ---- extension -------------------------------------------------------------

Parameter& IsmpcFormulation::AddParameter(const std::string& name, double value) {
  if (name.empty()) throw std::invalid_argument("IsmpcProblem::AddParameter: empty name");
  for (const auto& p : parameters_) {
    if (p->name() == name) {
      throw std::invalid_argument("IsmpcProblem::AddParameter: duplicate parameter '" + name + "'");
    }
  }
  parameters_.push_back(std::make_unique<Parameter>(name, value));
  return *parameters_.back();
}

UserConstraint& IsmpcFormulation::AddLinearConstraint(const std::string& name,
                                                      const std::vector<Row>& rows, Bound lower,
                                                      Bound upper,
                                                      const UserConstraintOptions& options) {
  user_constraints_.push_back(std::make_unique<UserConstraint>(
      name, rows, std::move(lower), std::move(upper), options, quantities_.get(), &problem_));
  return *user_constraints_.back();
}

void IsmpcFormulation::SyncUserTerms() {
  if (!updated_) return;  // nothing to sync from yet: the rows stay unbounded
  for (const auto& c : user_constraints_) c->Sync(/*coefficients=*/false);
}

// ---- per tick --------------------------------------------------------------

void IsmpcFormulation::Update(const IsmpcTick& tick) {
  if (!tick.layout || !tick.plan || !tick.nominal || !tick.stability) {
    throw std::invalid_argument("IsmpcProblem::Update: incomplete tick data");
  }
  if (tick.layout->control_samples() != config_.control_samples ||
      tick.layout->max_adaptable() > config_.max_footsteps) {
    throw std::invalid_argument("IsmpcProblem::Update: layout does not match the problem");
  }
  boxes_.Update(tick);
  updated_ = true;
  UpdateKinematic(tick);
  UpdateFootstepCost(tick);
  UpdateTerms(tick);
  quantities_->Refresh(tick);
  for (const auto& c : user_constraints_) c->Sync(/*coefficients=*/true);
}

void IsmpcFormulation::UpdateKinematic(const IsmpcTick& tick) {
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
  internal::WriteValues(kin, [&](int row, int col) {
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

void IsmpcFormulation::UpdateFootstepCost(const IsmpcTick& tick) {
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

void IsmpcFormulation::SetInitialGuess(const IsmpcTick& tick, const Eigen::VectorXd& ux,
                                       const Eigen::VectorXd& uy) {
  const int C = config_.control_samples, F = config_.max_footsteps;
  if (ux.size() != C || uy.size() != C) {
    throw std::invalid_argument("IsmpcProblem::SetInitialGuess: need C = " + std::to_string(C) +
                                " ZMP velocities per axis");
  }
  const HorizonLayout& layout = *tick.layout;
  for (int s = 0; s < F; ++s) {
    const int j = std::min(layout.first_adaptable() + s, tick.plan->size() - 1);
    f_guess_x_[s] = tick.plan->steps[j].position.x();
    f_guess_y_[s] = tick.plan->steps[j].position.y();
  }
  problem_.SetInitialValues(blocks_.footstep_x, f_guess_x_);
  problem_.SetInitialValues(blocks_.footstep_y, f_guess_y_);
  SetZmpGuess(tick, ux, uy, f_guess_x_, f_guess_y_);
}

void IsmpcFormulation::ZmpVelocities(const model::Solution& solution, const IsmpcTick& tick,
                                     Eigen::VectorXd* ux, Eigen::VectorXd* uy) const {
  const int C = config_.control_samples;
  if (solution.x.size() != problem_.num_variables()) {
    throw std::invalid_argument("IsmpcProblem::ZmpVelocities: the solution has " +
                                std::to_string(solution.x.size()) + " variables, the problem " +
                                std::to_string(problem_.num_variables()));
  }
  if (ux->size() != C) ux->resize(C);
  if (uy->size() != C) uy->resize(C);
  ReadZmpVelocities(solution.x, tick, ux, uy);
}

// ---- warm start ------------------------------------------------------------

void IsmpcFormulation::ShiftSolutionBySample(int slot_shift, model::Solution* solution) const {
  const model::Problem& p = problem_;
  if (solution->y_rows.size() != p.num_linear_rows() ||
      solution->y_bounds.size() != p.num_variables())
    return;
  const int F = config_.max_footsteps;
  ShiftZmpDuals(&solution->y_rows, &solution->y_bounds);
  ShiftGroups(&solution->y_rows, p.linear_row_offset("kinematic"), 2, F, slot_shift, false);
  for (model::BlockId block : {blocks_.footstep_x, blocks_.footstep_y})
    ShiftGroups(&solution->y_bounds, p.block(block).offset, 1, F, slot_shift, false);
}

void IsmpcFormulation::ChangeSolutionFrame(const FrameChange& change,
                                           model::Solution* solution) const {
  const model::Problem& p = problem_;
  const int n = p.num_variables();
  const bool primal = solution->x.size() == n;
  const bool duals = solution->y_rows.size() == p.num_linear_rows() &&
                     solution->y_bounds.size() == n && change.rotates();
  // A translation leaves every dual as it is.
  if (!primal && !duals) return;
  const int F = config_.max_footsteps;
  auto point = [&](const Eigen::Vector2d& q) { return change.Point(q); };
  auto vector = [&](const Eigen::Vector2d& v) { return change.Vector(v); };
  const int fx = p.block(blocks_.footstep_x).offset, fy = p.block(blocks_.footstep_y).offset;
  if (primal) MapPairs(&solution->x, fx, fy, F, point);
  if (duals) {
    const int st = p.linear_row_offset("stability");
    MapPairs(&solution->y_rows, st, st + 1, 1, vector);
    MapPairs(&solution->y_bounds, fx, fy, F, vector);
  }
  ChangeZmpFrame(change, primal ? &solution->x : nullptr, duals ? &solution->y_rows : nullptr,
                 duals ? &solution->y_bounds : nullptr);
}

void IsmpcFormulation::SampleShiftMaps(int slot_shift, std::vector<int>* row_from,
                                       std::vector<int>* column_from) const {
  const model::Problem& p = problem_;
  const int F = config_.max_footsteps;
  const int rows = p.num_linear_rows(), n = p.num_variables();
  row_from->assign(rows + n, -1);
  column_from->resize(n);
  for (int j = 0; j < n; ++j) (*column_from)[j] = j;
  ZmpShiftMaps(row_from, column_from);
  const int kin = p.linear_row_offset("kinematic");
  ShiftMap(row_from, kin, 2, F, slot_shift, kin);
  const int st = p.linear_row_offset("stability");
  for (int i = 0; i < 2; ++i) (*row_from)[st + i] = st + i;
  for (model::BlockId block : {blocks_.footstep_x, blocks_.footstep_y}) {
    const int o = p.block(block).offset;
    ShiftMap(column_from, o, 1, F, slot_shift, o);
  }
  for (int j = 0; j < n; ++j) {  // bound rows follow their variables
    const int from = (*column_from)[j];
    (*row_from)[rows + j] = from >= 0 ? rows + from : -1;
  }
}

}  // namespace steplab::ismpc
