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

void CheckPositive(double v, const std::string& where, const char* name) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw std::invalid_argument(where + ": " + name + " must be finite and > 0, got " +
                                std::to_string(v));
  }
}

bool Finite(const StepAdapterInput& in) {
  return in.stance.position.allFinite() && std::isfinite(in.stance.yaw_rad) &&
         std::isfinite(in.stance.t_impact_s) && std::isfinite(in.t_s) &&
         std::isfinite(in.double_support_fraction) && in.current_vrp.allFinite() &&
         in.end_of_ss_zmp.allFinite() && in.dcm.allFinite() && in.next_step_nominal.allFinite() &&
         in.dcm_eos_nominal.allFinite() && std::isfinite(in.next_impact_nominal_s);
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

void ValidateStepAdapterSettings(const StepAdapterSettings& s, const std::string& where) {
  CheckPositive(s.weight_step.x(), where, "weight_step x");
  CheckPositive(s.weight_step.y(), where, "weight_step y");
  CheckPositive(s.weight_offset.x(), where, "weight_offset x");
  CheckPositive(s.weight_offset.y(), where, "weight_offset y");
  CheckPositive(s.weight_timing, where, "weight_timing");
  if (!s.kinematic_half_box_m.allFinite() || s.kinematic_half_box_m.minCoeff() < 0.0) {
    throw std::invalid_argument(where + ": kinematic_box must be finite and >= 0 per axis");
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
  box_ = &problem_.AddLinearConstraint("kinematic_box", {step_block_},
                                       FromTriplets(2, 2, {{0, 0, 1.0}, {1, 1, 1.0}}),
                                       Eigen::VectorXd::Constant(2, -1.0),
                                       Eigen::VectorXd::Constant(2, 1.0));
  timing_ = &problem_.AddLinearConstraint("step_timing", {sigma_block_},
                                          FromTriplets(1, 1, {{0, 0, 1.0}}),
                                          Eigen::VectorXd::Constant(1, 1.0),
                                          Eigen::VectorXd::Constant(1, 2.0));
}

void StepAdapter::Update(const StepAdapterInput& in) {
  if (!Finite(in)) throw std::invalid_argument("StepAdapter: non-finite input");
  const double f = in.double_support_fraction;
  if (!(f >= 0.0 && f < 1.0)) {
    throw std::invalid_argument("StepAdapter: double_support_fraction must be in [0, 1)");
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
  const Eigen::Vector2d r1 =
      settings_.form == AdapterForm::kMeanZmp ? local(in.current_vrp) : r2;
  const Eigen::Vector2d m = 0.5 * (r1 + r2);
  const Eigen::Vector2d r_nom = local(in.next_step_nominal);
  const Eigen::Vector2d gamma_nom = rotation_.transpose() * (in.dcm_eos_nominal - in.next_step_nominal);
  const double t_nom = in.next_impact_nominal_s - in.t_s;

  // Timing window.
  const double e = in.t_s - in.stance.t_impact_s;
  const double t_lo = std::max(settings_.t_min_s - e, f * e / (1.0 - f));
  const double t_hi = settings_.t_max_s - e;
  result_.timing_fixed = t_lo > t_hi;
  if (result_.timing_fixed) {
    result_.sigma_min = result_.sigma_max = std::exp(omega_ * t_nom);
  } else {
    result_.sigma_min = std::exp(omega_ * t_lo);
    result_.sigma_max = std::exp(omega_ * t_hi);
  }

  // Cost: α‖z − z_nom‖² = ½ zᵀ(2α)z − 2α z_nomᵀ z + α‖z_nom‖².
  const Eigen::Vector2d& a1 = settings_.weight_step;
  const Eigen::Vector2d& a2 = settings_.weight_offset;
  const double a3 = settings_.weight_timing;
  const double sigma_nom = std::exp(omega_ * t_nom);
  Eigen::VectorXd& q = cost_->mutable_linear();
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
  box_->mutable_lower() = r_nom - settings_.kinematic_half_box_m;
  box_->mutable_upper() = r_nom + settings_.kinematic_half_box_m;
  timing_->mutable_lower()(0) = result_.sigma_min;
  timing_->mutable_upper()(0) = result_.sigma_max;
}

const StepAdapterResult& StepAdapter::Solve(const StepAdapterInput& input) {
  Update(input);
  const auto start = std::chrono::steady_clock::now();
  solver_->Solve(problem_, &solution_);
  result_.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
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
  return result_;
}

}  // namespace steplab::dcm
