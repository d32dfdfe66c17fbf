#include "ipopt/ipopt_nlp.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "model/qp_data.h"

namespace steplab::ipopt::internal {
namespace {

using Clock = std::chrono::steady_clock;

// Adds the seconds elapsed in its scope to *sink.
class ScopedTimer {
 public:
  explicit ScopedTimer(double* sink) : sink_(sink), start_(Clock::now()) {}
  ~ScopedTimer() { *sink_ += std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  double* sink_;
  Clock::time_point start_;
};

}  // namespace

void ProblemTnlp::Bind(model::Problem* problem, model::Solution* solution, bool warm,
                       bool exact_hessian) {
  problem_ = problem;
  solution_ = solution;
  warm_ = warm;
  exact_hessian_ = exact_hessian;
  finalized_ = false;
  update_s_ = 0;
  evaluation_s_ = 0;
  bind_s_ = 0;
  {
    ScopedTimer t(&bind_s_);
    SetUp();
  }
  update_s_ = bind_s_;
}

void ProblemTnlp::SetUp() {
  model::Problem* problem = problem_;
  if (set_up_for_ == problem && set_up_version_ == problem->structure_version()) return;
  const int n = problem->num_variables(), m = problem->nlp_num_rows();
  x_lower_.assign(n, 0.0);
  x_upper_.assign(n, 0.0);
  g_lower_.assign(m, 0.0);
  g_upper_.assign(m, 0.0);
  gradient_.assign(n, 0.0);
  g_.assign(m, 0.0);
  const int nnz = problem->NlpJacobianNonZeros();
  jac_values_.assign(nnz, 0.0);
  jac_rows_.assign(nnz, 0);
  jac_cols_.assign(nnz, 0);
  problem->NlpJacobianStructure(jac_rows_.data(), jac_cols_.data());
  set_up_for_ = problem;
  set_up_version_ = problem->structure_version();
}

bool ProblemTnlp::get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                               Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) {
  ScopedTimer t(&update_s_);
  n = problem_->num_variables();
  m = problem_->nlp_num_rows();
  nnz_jac_g = problem_->NlpJacobianNonZeros();
  nnz_h_lag = exact_hessian_ ? problem_->NlpHessianNonZeros() : 0;
  index_style = C_STYLE;
  return true;
}

bool ProblemTnlp::get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u,
                                  Ipopt::Index m, Ipopt::Number* g_l, Ipopt::Number* g_u) {
  ScopedTimer t(&update_s_);
  problem_->NlpVariableBounds(x_lower_.data(), x_upper_.data());
  problem_->NlpRowBounds(g_lower_.data(), g_upper_.data());
  std::copy_n(x_lower_.data(), n, x_l);
  std::copy_n(x_upper_.data(), n, x_u);
  std::copy_n(g_lower_.data(), m, g_l);
  std::copy_n(g_upper_.data(), m, g_u);
  return true;
}

bool ProblemTnlp::get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                                     Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m,
                                     bool init_lambda, Ipopt::Number* lambda) {
  ScopedTimer t(&update_s_);
  // Ipopt asks for multipliers only with warm_start_init_point = yes, which
  // the solver sets exactly when warm_ is true.
  if ((init_z || init_lambda) && !warm_) return false;
  if (init_x) {
    if (warm_)
      std::copy_n(solution_->x.data(), n, x);
    else
      problem_->NlpInitialPoint(x);
  }
  if (init_z) {
    for (int i = 0; i < n; ++i) {
      const double y = solution_->y_bounds[i];
      z_L[i] = y < 0 ? -y : 0.0;
      z_U[i] = y > 0 ? y : 0.0;
    }
  }
  if (init_lambda) std::copy_n(solution_->y_rows.data(), m, lambda);
  return true;
}

bool ProblemTnlp::eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) {
  ScopedTimer t(&evaluation_s_);
  obj_value = problem_->NlpObjective(x);
  return std::isfinite(obj_value);
}

bool ProblemTnlp::eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool,
                              Ipopt::Number* grad_f) {
  ScopedTimer t(&evaluation_s_);
  problem_->NlpGradient(x, grad_f);
  return true;
}

bool ProblemTnlp::eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index,
                         Ipopt::Number* g) {
  ScopedTimer t(&evaluation_s_);
  problem_->NlpConstraints(x, g);
  return true;
}

bool ProblemTnlp::eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index,
                             Ipopt::Index nele_jac, Ipopt::Index* iRow, Ipopt::Index* jCol,
                             Ipopt::Number* values) {
  if (values == nullptr) {
    ScopedTimer t(&update_s_);
    if (nele_jac != problem_->NlpJacobianNonZeros()) return false;
    problem_->NlpJacobianStructure(iRow, jCol);
    return true;
  }
  ScopedTimer t(&evaluation_s_);
  problem_->NlpJacobianValues(x, values);
  return true;
}

bool ProblemTnlp::eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number obj_factor,
                         Ipopt::Index, const Ipopt::Number* lambda, bool,
                         Ipopt::Index nele_hess, Ipopt::Index* iRow, Ipopt::Index* jCol,
                         Ipopt::Number* values) {
  if (!exact_hessian_) return false;
  if (values == nullptr) {
    ScopedTimer t(&update_s_);
    if (nele_hess != problem_->NlpHessianNonZeros()) return false;
    problem_->NlpHessianStructure(iRow, jCol);
    return true;
  }
  ScopedTimer t(&evaluation_s_);
  problem_->NlpHessianValues(x, obj_factor, lambda, values);
  return true;
}

bool ProblemTnlp::intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index, Ipopt::Number,
                                        Ipopt::Number, Ipopt::Number, Ipopt::Number,
                                        Ipopt::Number, Ipopt::Number, Ipopt::Number,
                                        Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                                        Ipopt::IpoptCalculatedQuantities*) {
  if (time_limit_s_ > 0 &&
      std::chrono::duration<double>(Clock::now() - start_).count() > time_limit_s_)
    timed_out_ = true;
  return !timed_out_;
}

void ProblemTnlp::finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                                    const Ipopt::Number* z_L, const Ipopt::Number* z_U,
                                    Ipopt::Index m, const Ipopt::Number*,
                                    const Ipopt::Number* lambda, Ipopt::Number /*obj_value*/,
                                    const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) {
  ScopedTimer t(&evaluation_s_);
  model::Solution& s = *solution_;
  s.x = Eigen::Map<const Eigen::VectorXd>(x, n);
  s.y_rows = Eigen::Map<const Eigen::VectorXd>(lambda, m);
  s.y_bounds.resize(n);
  for (int i = 0; i < n; ++i) s.y_bounds[i] = z_U[i] - z_L[i];
  // At the returned x (see ComputeResiduals); Ipopt's obj_value may belong to
  // the point before the projection into the original bounds.
  s.objective = problem_->NlpObjective(x);
  ComputeResiduals(x);
  finalized_ = true;
}

void ProblemTnlp::ComputeResiduals(const double* x) {
  model::Solution& s = *solution_;
  const int n = problem_->num_variables(), m = problem_->nlp_num_rows();
  problem_->NlpConstraints(x, g_.data());
  const double* g = g_.data();
  // Stationarity without the bound multipliers: r = ∇f + Jᵀ y_rows.
  problem_->NlpGradient(x, gradient_.data());
  problem_->NlpJacobianValues(x, jac_values_.data());
  for (size_t k = 0; k < jac_values_.size(); ++k)
    gradient_[jac_cols_[k]] += jac_values_[k] * s.y_rows[jac_rows_[k]];
  // A fixed variable's multiplier is whatever closes stationarity.
  for (int i = 0; i < n; ++i)
    if (x_lower_[i] == x_upper_[i]) s.y_bounds[i] = -gradient_[i];

  const bool convex_qp = problem_->type() != model::ProblemType::kNLP;
  double primal = 0, dual = 0, complementarity = 0, xt_grad = 0, support = 0;
  // One constraint value v in [lo, up] with multiplier y (y > 0: upper side).
  auto side = [&](double v, double lo, double up, double y) {
    const bool has_lo = !model::IsInfiniteBound(lo), has_up = !model::IsInfiniteBound(up);
    if (has_up && v > up) primal = std::max(primal, v - up);
    if (has_lo && v < lo) primal = std::max(primal, lo - v);
    if (y > 0 && has_up) {
      support += up * y;
      complementarity = std::max(complementarity, y * std::abs(up - v));
    }
    if (y < 0 && has_lo) {
      support += lo * y;
      complementarity = std::max(complementarity, -y * std::abs(v - lo));
    }
  };
  for (int i = 0; i < m; ++i) side(g[i], g_lower_[i], g_upper_[i], s.y_rows[i]);
  for (int i = 0; i < n; ++i) {
    side(x[i], x_lower_[i], x_upper_[i], s.y_bounds[i]);
    dual = std::max(dual, std::abs(gradient_[i] + s.y_bounds[i]));
  }
  if (convex_qp) {
    // xᵀ(Px + q) = xᵀ∇f = xᵀ(r − Jᵀy) and, for linear rows, xᵀJᵀy = gᵀy.
    for (int i = 0; i < n; ++i) xt_grad += x[i] * gradient_[i];
    for (int i = 0; i < m; ++i) xt_grad -= g[i] * s.y_rows[i];
  }
  s.primal_residual = primal;
  s.dual_residual = dual;
  // LP/QP: the duality gap |xᵀPx + qᵀx + support| of model::ComputeQpResiduals;
  // NLP: the largest complementarity product |y_i|·|c_i − bound_i|.
  s.duality_gap = convex_qp ? std::abs(xt_grad + support) : complementarity;
}

}  // namespace steplab::ipopt::internal
