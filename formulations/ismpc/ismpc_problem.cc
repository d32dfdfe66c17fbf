#include "ismpc/ismpc_problem.h"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace steplab::ismpc {
namespace {

using model::kInfinity;
using model::SparseMatrix;
using Triplets = std::vector<Eigen::Triplet<double, int>>;

SparseMatrix FromPattern(int rows, int cols, const Triplets& t) {
  SparseMatrix A(rows, cols);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

// Writes value(row, col) into every structural entry of the term, in CSC order.
template <typename F>
void WriteValues(model::LinearConstraint& term, F value) {
  const SparseMatrix& A = term.A();
  double* v = term.mutable_values();
  int p = 0;
  for (int col = 0; col < A.outerSize(); ++col) {
    for (SparseMatrix::InnerIterator it(A, col); it; ++it) v[p++] = value(it.row(), col);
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
  dyn_rhs_ = Eigen::VectorXd::Zero(2 * C);
  z_guess_.resize(C);
  BuildStructure();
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
    p.AddQuadraticCost("zmp_velocity_effort", {blocks_.zmp_velocity_x, blocks_.zmp_velocity_y},
                       P, Eigen::VectorXd::Zero(2 * C));
    SparseMatrix Pf(2 * F, 2 * F);
    Pf.setIdentity();
    Pf *= 2.0 * config_.beta;
    p.AddQuadraticCost("footstep_tracking", {blocks_.footstep_x, blocks_.footstep_y}, Pf,
                       Eigen::VectorXd::Zero(2 * F));
  }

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
    p.AddLinearConstraint("zmp_box", {zx, zy, blocks_.footstep_x, blocks_.footstep_y},
                          FromPattern(2 * C, 2 * C + 2 * F, t),
                          Eigen::VectorXd::Constant(2 * C, -kInfinity),
                          Eigen::VectorXd::Constant(2 * C, kInfinity));
  }

  // Kinematic: rows 2s, 2s+1 for slot s; local columns [f_x | f_y].
  {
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
    p.AddLinearConstraint("kinematic", {blocks_.footstep_x, blocks_.footstep_y},
                          FromPattern(2 * F, 2 * F, t),
                          Eigen::VectorXd::Constant(2 * F, -kInfinity),
                          Eigen::VectorXd::Constant(2 * F, kInfinity));
  }

  // Stability: row 0 on u_x, row 1 on u_y.
  {
    Triplets t;
    for (int i = 0; i < C; ++i) {
      t.emplace_back(0, i, 1.0);
      t.emplace_back(1, C + i, 1.0);
    }
    p.AddLinearConstraint("stability", {blocks_.zmp_velocity_x, blocks_.zmp_velocity_y},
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
    p.AddLinearConstraint("zmp_dynamics",
                          {blocks_.zmp_velocity_x, blocks_.zmp_velocity_y, blocks_.zmp_x,
                           blocks_.zmp_y},
                          FromPattern(2 * C, 4 * C, t), dyn_rhs_, dyn_rhs_);
  }
}

void IsmpcProblem::Update(const IsmpcTick& tick) {
  if (!tick.layout || !tick.plan || !tick.nominal || !tick.stability) {
    throw std::invalid_argument("IsmpcProblem::Update: incomplete tick data");
  }
  if (tick.layout->control_samples() != config_.control_samples ||
      tick.layout->max_adaptable() > config_.max_footsteps) {
    throw std::invalid_argument("IsmpcProblem::Update: layout does not match the problem");
  }
  UpdateZmpBox(tick);
  UpdateKinematic(tick);
  UpdateFootstepCost(tick);

  const int C = config_.control_samples;
  model::LinearConstraint& st = problem_.linear_constraint("stability");
  const Eigen::VectorXd& c = tick.stability->coefficients();
  WriteValues(st, [&](int /*row*/, int col) { return c[col % C]; });
  st.mutable_lower() = tick.stability->rhs();
  st.mutable_upper() = tick.stability->rhs();

  if (config_.formulation == Formulation::kSparse) {
    model::LinearConstraint& dyn = problem_.linear_constraint("zmp_dynamics");
    dyn.mutable_lower()[0] = dyn.mutable_upper()[0] = tick.zmp.x();
    dyn.mutable_lower()[C] = dyn.mutable_upper()[C] = tick.zmp.y();
  }
}

void IsmpcProblem::UpdateZmpBox(const IsmpcTick& tick) {
  const int C = config_.control_samples, F = config_.max_footsteps;
  const HorizonLayout& layout = *tick.layout;
  const walk::FootstepPlan& plan = *tick.plan;
  const bool sparse = config_.formulation == Formulation::kSparse;
  const double d = config_.delta_s;
  for (int i = 1; i <= C; ++i) {
    const SampleSupport& s = layout.sample(i);
    const int k = i - 1;
    cos_[k] = std::cos(s.yaw_rad);
    sin_[k] = std::sin(s.yaw_rad);
    slot_a_[k] = layout.slot(s.foot_a);
    slot_b_[k] = s.foot_b == s.foot_a ? -1 : layout.slot(s.foot_b);
    wa_[k] = s.weight_a;
    wb_[k] = s.foot_b == s.foot_a ? 0.0 : s.weight_b;
    if (s.foot_b == s.foot_a) wa_[k] = s.weight_a + s.weight_b;
    Eigen::Vector2d cd = Eigen::Vector2d::Zero();
    if (slot_a_[k] < 0) cd += wa_[k] * plan.steps[s.foot_a].position;
    if (slot_b_[k] < 0 && wb_[k] != 0.0) cd += wb_[k] * plan.steps[s.foot_b].position;
    data_centre_.col(k) = cd;
  }
  model::LinearConstraint& box = problem_.linear_constraint("zmp_box");
  WriteValues(box, [&](int row, int col) {
    const int k = row / 2;
    const bool xr = (row % 2) == 0;  // x' row of the foot frame
    const double ca = cos_[k], sa = sin_[k];
    if (col < 2 * C) {
      const double scale = sparse ? 1.0 : d;
      const bool x_col = col < C;
      if (x_col) return scale * (xr ? ca : -sa);
      return scale * (xr ? sa : ca);
    }
    const int fcol = col - 2 * C;
    const bool x_col = fcol < F;
    const int slot = x_col ? fcol : fcol - F;
    double w = 0.0;
    if (slot_a_[k] == slot) w += wa_[k];
    if (slot_b_[k] == slot) w += wb_[k];
    if (w == 0.0) return 0.0;
    if (x_col) return -w * (xr ? ca : -sa);
    return -w * (xr ? sa : ca);
  });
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

void IsmpcProblem::UpdateKinematic(const IsmpcTick& tick) {
  const int F = config_.max_footsteps;
  const HorizonLayout& layout = *tick.layout;
  const walk::FootstepPlan& plan = *tick.plan;
  const int first = layout.first_adaptable(), used = layout.num_adaptable();
  const walk::RobotParams& robot = config_.robot;
  model::LinearConstraint& kin = problem_.linear_constraint("kinematic");
  // Rotation of the previous foot of slot s (data: the plan's yaw).
  auto prev_yaw = [&](int s) {
    const int j = first + s - 1;
    return j < plan.size() ? plan.steps[j].yaw_rad : 0.0;
  };
  WriteValues(kin, [&](int row, int col) {
    const int s = row / 2;
    const bool xr = (row % 2) == 0;
    const double th = prev_yaw(s), ca = std::cos(th), sa = std::sin(th);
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
    const double th = prev_yaw(s), ca = std::cos(th), sa = std::sin(th);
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
  problem_.quadratic_cost("footstep_tracking").SetLinear(q_f_, constant);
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
  problem_.SetInitialValues(blocks_.zmp_velocity_x, ux);
  problem_.SetInitialValues(blocks_.zmp_velocity_y, uy);
  const HorizonLayout& layout = *tick.layout;
  for (int s = 0; s < F; ++s) {
    const int j = std::min(layout.first_adaptable() + s, tick.plan->size() - 1);
    fx_ref_[s] = tick.plan->steps[j].position.x();
    fy_ref_[s] = tick.plan->steps[j].position.y();
  }
  problem_.SetInitialValues(blocks_.footstep_x, fx_ref_);
  problem_.SetInitialValues(blocks_.footstep_y, fy_ref_);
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

}  // namespace steplab::ismpc
