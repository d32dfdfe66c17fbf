#include "dcm/step_adapter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace steplab::dcm {
namespace {

using Triplet = Eigen::Triplet<double>;

model::SparseMatrix FromTriplets(int rows, int cols, const std::vector<Triplet>& t) {
  model::SparseMatrix m(rows, cols);
  m.setFromTriplets(t.begin(), t.end());
  m.makeCompressed();
  return m;
}

// Finite and > 0, or ≥ 0 with allow_zero.
void CheckSign(double v, bool allow_zero, const std::string& where, const char* name) {
  if (!std::isfinite(v) || v < 0.0 || (v == 0.0 && !allow_zero)) {
    throw std::invalid_argument(where + ": " + name + " must be finite and " +
                                (allow_zero ? ">= 0" : "> 0") + ", got " + std::to_string(v));
  }
}
void CheckPositive(double v, const std::string& where, const char* name) {
  CheckSign(v, false, where, name);
}
void CheckNonNegative(double v, const std::string& where, const char* name) {
  CheckSign(v, true, where, name);
}

bool Finite(const StepAdapterInput& in) {
  return in.stance.position.allFinite() && std::isfinite(in.stance.yaw_rad) &&
         std::isfinite(in.stance.t_impact_s) && std::isfinite(in.t_s) &&
         std::isfinite(in.double_support_fraction) && in.current_vrp.allFinite() &&
         in.end_of_ss_zmp.allFinite() && in.dcm.allFinite() && in.next_step_nominal.allFinite() &&
         in.dcm_eos_nominal.allFinite() && std::isfinite(in.next_impact_nominal_s) &&
         in.swing_position.allFinite() && (!in.swing_measured || in.swing_velocity.allFinite());
}

}  // namespace

const char* ToString(AdapterForm form) {
  return form == AdapterForm::kMeanZmp ? "mean_zmp" : "constant_zmp";
}

AdapterForm ParseAdapterForm(const std::string& name) {
  if (name == "mean_zmp") return AdapterForm::kMeanZmp;
  if (name == "constant_zmp") return AdapterForm::kConstantZmp;
  throw std::invalid_argument("unknown step adapter form '" + name +
                              "' (expected mean_zmp or constant_zmp)");
}

const char* ToString(KinematicRegion region) {
  return region == KinematicRegion::kStance ? "stance" : "nominal";
}

KinematicRegion ParseKinematicRegion(const std::string& name) {
  if (name == "stance") return KinematicRegion::kStance;
  if (name == "nominal") return KinematicRegion::kNominal;
  throw std::invalid_argument("unknown kinematic region '" + name +
                              "' (expected stance or nominal)");
}

void ValidateStepAdapterSettings(const StepAdapterSettings& s, const std::string& where) {
  CheckPositive(s.weight_step.x(), where, "weight_step x");
  CheckPositive(s.weight_step.y(), where, "weight_step y");
  CheckPositive(s.weight_offset.x(), where, "weight_offset x");
  CheckPositive(s.weight_offset.y(), where, "weight_offset y");
  CheckPositive(s.weight_timing, where, "weight_timing");
  if (!s.kinematic_half_box_m.allFinite() || s.kinematic_half_box_m.minCoeff() < 0.0) {
    throw std::invalid_argument(where + ": kinematic_box must be finite and >= 0 per axis");
  }
  CheckNonNegative(s.ell_m, where, "ell");
  CheckNonNegative(s.stance_box_m.x(), where, "stance box d_a,x");
  CheckNonNegative(s.stance_box_m.y(), where, "stance box d_a,y");
  CheckPositive(s.swing_limits.max_speed_mps, where, "swing max speed");
  CheckPositive(s.swing_limits.max_acceleration_mps2, where, "swing max acceleration");
  if (s.max_reach_solves < 1) {
    throw std::invalid_argument(where + ": max_reach_solves must be >= 1, got " +
                                std::to_string(s.max_reach_solves));
  }
  CheckPositive(s.t_min_s, where, "t_min");
  CheckPositive(s.t_max_s, where, "t_max");
  if (!(s.t_min_s < s.t_max_s)) {
    throw std::invalid_argument(where + ": t_min (" + std::to_string(s.t_min_s) +
                                " s) must be < t_max (" + std::to_string(s.t_max_s) + " s)");
  }
}

StepAdapter::StepAdapter(double omega, const StepAdapterSettings& settings,
                         std::unique_ptr<model::Solver> solver)
    : omega_(omega), settings_(settings), solver_(std::move(solver)) {
  CheckPositive(omega, "StepAdapter", "omega");
  ValidateStepAdapterSettings(settings);
  if (!solver_) throw std::invalid_argument("StepAdapter: null solver");
  if (!solver_->Supports(model::ProblemType::kQP)) {
    throw std::invalid_argument(std::string("StepAdapter: solver '") + solver_->name() +
                                "' does not solve QPs");
  }

  step_block_ = problem_.AddVariables("next_step_zmp", 2);
  offset_block_ = problem_.AddVariables("dcm_offset", 2);
  sigma_block_ = problem_.AddVariables("sigma", 1);
  const std::vector<model::BlockId> all = {step_block_, offset_block_, sigma_block_};

  // Cost (Eq. 22) as ½ zᵀ P z + qᵀ z + c with P = 2 diag(α₁, α₂, α₃).
  const Eigen::Vector2d& a1 = settings_.weight_step;
  const Eigen::Vector2d& a2 = settings_.weight_offset;
  const double a3 = settings_.weight_timing;
  const model::SparseMatrix P = FromTriplets(5, 5,
                                             {{0, 0, 2 * a1.x()},
                                              {1, 1, 2 * a1.y()},
                                              {2, 2, 2 * a2.x()},
                                              {3, 3, 2 * a2.y()},
                                              {4, 4, 2 * a3}});
  cost_ = &problem_.AddQuadraticCost("step_adapter_cost", all, P, Eigen::VectorXd::Zero(5));

  // Eq. 21 per axis: r_T + γ_T + (m − ξ₀) σ = m. σ's coefficients are
  // structural entries (kept even when zero) updated every tick.
  const model::SparseMatrix A = FromTriplets(
      2, 5, {{0, 0, 1.0}, {1, 1, 1.0}, {0, 2, 1.0}, {1, 3, 1.0}, {0, 4, 1.0}, {1, 4, 1.0}});
  identity_ = &problem_.AddLinearConstraint("dcm_eos_identity", all, A, Eigen::VectorXd::Zero(2),
                                            Eigen::VectorXd::Zero(2));
  const model::SparseMatrix& a = identity_->A();
  for (int k = a.outerIndexPtr()[4]; k < a.outerIndexPtr()[5]; ++k) {
    sigma_value_index_[a.innerIndexPtr()[k]] = k;
  }

  // Eq. 24 as rows.
  box_ = &problem_.AddLinearConstraint(
      "kinematic_box", {step_block_}, FromTriplets(2, 2, {{0, 0, 1.0}, {1, 1, 1.0}}),
      Eigen::VectorXd::Constant(2, -1.0), Eigen::VectorXd::Constant(2, 1.0));
  timing_ = &problem_.AddLinearConstraint(
      "step_timing", {sigma_block_}, FromTriplets(1, 1, {{0, 0, 1.0}}),
      Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, 2.0));
  // The adapter owns the values of its terms: a user (tick hook) adds its own.
  problem_.SealTerms("the DCM step adapter (StepAdapter)");
}

void StepAdapter::Update(const StepAdapterInput& in) {
  if (!Finite(in)) throw std::invalid_argument("StepAdapter: non-finite input");
  const double f = in.double_support_fraction;
  if (!(f >= 0.0 && f < 1.0)) {
    throw std::invalid_argument("StepAdapter: double_support_fraction must be in [0, 1)");
  }
  if (settings_.swing_reach && !(f < 0.5)) {
    throw std::invalid_argument(
        "StepAdapter: double_support_fraction must be < 0.5 with swing_reach (no single support)");
  }
  // Stance frame.
  const double c = std::cos(in.stance.yaw_rad), s = std::sin(in.stance.yaw_rad);
  rotation_ << c, -s, s, c;
  origin_ = in.stance.position;
  t_s_ = in.t_s;
  auto local = [&](const Eigen::Vector2d& p) -> Eigen::Vector2d {
    return rotation_.transpose() * (p - origin_);
  };
  const Eigen::Vector2d xi0 = local(in.dcm);
  const Eigen::Vector2d r2 = local(in.end_of_ss_zmp);
  const Eigen::Vector2d r1 = settings_.form == AdapterForm::kMeanZmp ? local(in.current_vrp) : r2;
  const Eigen::Vector2d m = 0.5 * (r1 + r2);
  const Eigen::Vector2d r_nom = local(in.next_step_nominal);
  const Eigen::Vector2d gamma_nom =
      rotation_.transpose() * (in.dcm_eos_nominal - in.next_step_nominal);
  const double t_nom = in.next_impact_nominal_s - in.t_s;

  // Timing window; empty when the step was stretched to T_max: T = T_lo.
  const double e = in.t_s - in.stance.t_impact_s;
  const double t_lo = std::max(settings_.t_min_s - e, f * e / (1.0 - f));
  const double t_hi = std::max(settings_.t_max_s - e, t_lo);
  result_.window_empty = t_lo > settings_.t_max_s - e;
  result_.sigma_min = std::exp(omega_ * t_lo);
  result_.sigma_max = std::exp(omega_ * t_hi);

  // Kinematic region.
  Eigen::Vector2d r_lo, r_hi;
  if (settings_.kinematic_region == KinematicRegion::kStance) {
    const double ell =
        walk::Other(in.stance.foot) == walk::Foot::kLeft ? settings_.ell_m : -settings_.ell_m;
    const Eigen::Vector2d centre(0.0, ell);
    r_lo = centre - 0.5 * settings_.stance_box_m;
    r_hi = centre + 0.5 * settings_.stance_box_m;
  } else {
    r_lo = r_nom - settings_.kinematic_half_box_m;
    r_hi = r_nom + settings_.kinematic_half_box_m;
  }

  // Swing reach (a): the reach box at the latest touch-down, τ(T_hi).
  result_.reach_overrides_kinematic = false;
  if (settings_.swing_reach) {
    swing_p_ = local(in.swing_position);
    if (in.swing_measured) {
      swing_v_ = rotation_.transpose() * in.swing_velocity;
      reach_a_ = 1.0 - f;
      reach_b_ = -f * e;
    } else {
      swing_v_.setZero();
      reach_a_ = 1.0 - 2.0 * f;
      reach_b_ = (1.0 - 2.0 * f) * e;
    }
    const walk::ReachBox reach =
        walk::ReachAtRest(swing_v_, reach_a_ * t_hi + reach_b_, settings_.swing_limits);
    for (int i = 0; i < 2; ++i) {
      const double lo = swing_p_(i) + reach.lo_m(i), hi = swing_p_(i) + reach.hi_m(i);
      if (hi < r_lo(i) || lo > r_hi(i)) {  // disjoint: the reach end nearest the region
        r_lo(i) = r_hi(i) = hi < r_lo(i) ? hi : lo;
        result_.reach_overrides_kinematic = true;
      } else {
        r_lo(i) = std::max(r_lo(i), lo);
        r_hi(i) = std::min(r_hi(i), hi);
      }
    }
  }

  // Cost: α‖z − z_nom‖² = ½ zᵀ(2α)z − 2α z_nomᵀ z + α‖z_nom‖².
  const Eigen::Vector2d& a1 = settings_.weight_step;
  const Eigen::Vector2d& a2 = settings_.weight_offset;
  const double a3 = settings_.weight_timing;
  const double sigma_nom = std::exp(omega_ * t_nom);
  auto q = cost_->mutable_linear();
  q(0) = -2 * a1.x() * r_nom.x();
  q(1) = -2 * a1.y() * r_nom.y();
  q(2) = -2 * a2.x() * gamma_nom.x();
  q(3) = -2 * a2.y() * gamma_nom.y();
  q(4) = -2 * a3 * sigma_nom;
  cost_->set_constant(a1.dot(r_nom.cwiseAbs2()) + a2.dot(gamma_nom.cwiseAbs2()) +
                      a3 * sigma_nom * sigma_nom);

  // Eq. 21.
  double* values = identity_->mutable_values();
  values[sigma_value_index_[0]] = m.x() - xi0.x();
  values[sigma_value_index_[1]] = m.y() - xi0.y();
  identity_->mutable_lower() = m;
  identity_->mutable_upper() = m;

  // Eq. 24.
  box_->mutable_lower() = r_lo;
  box_->mutable_upper() = r_hi;
  timing_->mutable_lower()(0) = result_.sigma_min;
  timing_->mutable_upper()(0) = result_.sigma_max;
}

void StepAdapter::SolveOnce() {
  const auto start = std::chrono::steady_clock::now();
  solver_->Solve(problem_, &solution_);
  result_.solve_time_s +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ++result_.solves;
  result_.status = solution_.status;
  result_.solver_status = solution_.solver_status;
  if (solution_.x.size() == problem_.num_variables()) {
    const Eigen::Vector2d r_local = solution_.x.segment<2>(problem_.block(step_block_).offset);
    const Eigen::Vector2d g_local = solution_.x.segment<2>(problem_.block(offset_block_).offset);
    result_.sigma = solution_.x(problem_.block(sigma_block_).offset);
    result_.next_step = origin_ + rotation_ * r_local;
    result_.dcm_offset = rotation_ * g_local;
    result_.dcm_eos = result_.next_step + result_.dcm_offset;
    result_.remaining_time_s = result_.sigma > 0 ? std::log(result_.sigma) / omega_ : 0.0;
    result_.next_impact_s = t_s_ + result_.remaining_time_s;
  }
}

double StepAdapter::SwingTimeNeeded(const Eigen::Vector2d& next_step) const {
  const Eigen::Vector2d r_local = rotation_.transpose() * (next_step - origin_);
  return walk::TimeToRest(r_local - swing_p_, swing_v_, settings_.swing_limits);
}

double StepAdapter::ReachShortfall(const Eigen::Vector2d& next_step, double next_impact_s) const {
  if (!settings_.swing_reach) return 0.0;
  const double t_req = (SwingTimeNeeded(next_step) - reach_b_) / reach_a_;
  return std::max(0.0, t_req - (next_impact_s - t_s_));
}

const StepAdapterResult& StepAdapter::Solve(const StepAdapterInput& input) {
  Update(input);
  return SolveUpdated();
}

const StepAdapterResult& StepAdapter::SolveUpdated() {
  result_.solve_time_s = 0;
  result_.solves = 0;
  result_.reach_raised_timing = false;
  result_.swing_time_s = result_.swing_needed_s = result_.reach_shortfall_s = 0;
  // Swing reach (b): raise σ_lo until the touch-down leaves the swing the
  // time it needs for the solution's r_T (at most max_reach_solves solves).
  constexpr double kTimeTolerance = 1e-6;  // [s]
  double t_prev = 0, short_prev = 0;       // the previous solve's T and shortfall
  for (;;) {
    SolveOnce();
    if (!settings_.swing_reach || !model::IsSuccess(result_.status) ||
        !std::isfinite(result_.sigma) || result_.sigma <= 0.0) {
      break;
    }
    const double T = result_.remaining_time_s;
    result_.swing_time_s = reach_a_ * T + reach_b_;
    result_.swing_needed_s = SwingTimeNeeded(result_.next_step);
    const double t_req = (result_.swing_needed_s - reach_b_) / reach_a_;
    result_.reach_shortfall_s = std::max(0.0, t_req - T);
    if (result_.reach_shortfall_s <= kTimeTolerance ||
        result_.solves >= settings_.max_reach_solves) {
      break;
    }
    // The next T_lo: T_req of this solution, or further where the secant of
    // the shortfall g(T) = T_req − T through the last two solves has its root
    // (the plain raise converges only linearly: r_T moves with T).
    double t_next = t_req;
    const double slope = short_prev - result_.reach_shortfall_s;
    if (result_.solves > 1 && slope > 0.0) {
      const double secant = T + result_.reach_shortfall_s * (T - t_prev) / slope;
      t_next = std::max(t_next, std::min(secant, std::log(result_.sigma_max) / omega_));
    }
    t_prev = T;
    short_prev = result_.reach_shortfall_s;
    result_.sigma_min = std::max(result_.sigma_min, std::exp(omega_ * t_next));
    result_.sigma_max = std::max(result_.sigma_max, result_.sigma_min);  // cannot stop by T_hi
    result_.reach_raised_timing = true;
    timing_->mutable_lower()(0) = result_.sigma_min;
    timing_->mutable_upper()(0) = result_.sigma_max;
  }
  return result_;
}

}  // namespace steplab::dcm
