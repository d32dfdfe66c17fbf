#include "qp/dense_active_set_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "qp/qp_kernels.h"

namespace steplab::qp {
namespace {

using model::SolveStatus;

using qp::IsInfiniteBound;
using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();

enum RunStatus { kRunOk, kRunInfeasible, kRunLimit };

double Now() {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

}  // namespace

void DenseActiveSetSolver::Setup(const model::QpData& qp) {
  model::ValidateQpData(qp, "DenseActiveSetSolver::Setup");
  const int n = qp.n(), m = qp.m();
  if (n > settings_.max_variables)
    throw std::invalid_argument("DenseActiveSetSolver::Setup: n = " + std::to_string(n) +
                                " exceeds max_variables = " +
                                std::to_string(settings_.max_variables) +
                                " (use the sparse solver for large QPs)");
  n_ = n;
  m_ = m;
  for (Eigen::MatrixXd* M : {&G_, &L_, &J0_, &J_, &R_}) M->setZero(n, n);
  Ad_.setZero(n, m);
  for (Eigen::VectorXd* v : {&a_, &x_, &x_center_, &d_, &z_, &r_, &np_, &rpx_, &raty_})
    v->setZero(n);
  u_.setZero(n + 1);
  for (Eigen::VectorXd* v : {&ax_, &az_, &y_, &rax_}) v->setZero(m);
  active_.assign(n + 1, Side{0, 1.0});
  warm_.assign(n + 1, Side{0, 1.0});
  is_active_lo_.assign(m, 0);
  is_active_up_.assign(m, 0);
  q_ = 0;
  num_warm_ = 0;
}

void DenseActiveSetSolver::SetWarmStartFromDuals(const Eigen::VectorXd& y) {
  if (!is_setup() || y.size() != m_)
    throw std::invalid_argument("DenseActiveSetSolver::SetWarmStartFromDuals: y must have m entries");
  num_warm_ = 0;
  for (int i = 0; i < m_ && num_warm_ < n_; ++i)
    if (y[i] != 0) warm_[num_warm_++] = Side{i, y[i] < 0 ? 1.0 : -1.0};
}

bool DenseActiveSetSolver::Factorise() {
  const int n = n_;
  for (int j = 0; j < n; ++j) {
    double s = G_(j, j);
    for (int k = 0; k < j; ++k) s -= L_(j, k) * L_(j, k);
    if (!(s > 0)) return false;
    const double ljj = std::sqrt(s);
    L_(j, j) = ljj;
    for (int i = j + 1; i < n; ++i) {
      double t = G_(i, j);
      for (int k = 0; k < j; ++k) t -= L_(i, k) * L_(j, k);
      L_(i, j) = t / ljj;
    }
  }
  // J0 = L⁻ᵀ (upper triangular): solve Lᵀ J0 = I column by column.
  J0_.setZero();
  for (int c = 0; c < n; ++c)
    for (int i = c; i >= 0; --i) {
      double v = (i == c) ? 1.0 : 0.0;
      for (int k = i + 1; k <= c; ++k) v -= L_(k, i) * J0_(k, c);
      J0_(i, c) = v / L_(i, i);
    }
  return true;
}

double DenseActiveSetSolver::Slack(const Side& s, const model::QpData& qp) const {
  return s.sign > 0 ? ax_[s.row] - qp.l[s.row] : qp.u[s.row] - ax_[s.row];
}

bool DenseActiveSetSolver::Violated(const Side& s, const model::QpData& qp, double* slack) const {
  const int i = s.row;
  const bool lower = s.sign > 0;
  if (lower ? IsInfiniteBound(qp.l[i]) : IsInfiniteBound(qp.u[i])) return false;
  if (lower ? is_active_lo_[i] : is_active_up_[i]) return false;
  if (qp.l[i] == qp.u[i]) return false;  // equalities are handled first
  *slack = Slack(s, qp);
  return *slack < -1e-3 * settings_.eps_abs;
}

void DenseActiveSetSolver::AddConstraint(const Side& s, double u_plus) {
  const int n = n_, q = q_;
  // Rotate d[q..n-1] into d[q], applying the rotations to J's columns.
  for (int j = n - 1; j > q; --j) {
    const double a = d_[j - 1], b = d_[j];
    if (b == 0.0) continue;
    const double h = std::hypot(a, b), c = a / h, sn = b / h;
    d_[j - 1] = h;
    d_[j] = 0.0;
    for (int k = 0; k < n; ++k) {
      const double p = J_(k, j - 1), t = J_(k, j);
      J_(k, j - 1) = c * p + sn * t;
      J_(k, j) = -sn * p + c * t;
    }
  }
  for (int k = 0; k <= q; ++k) R_(k, q) = d_[k];
  active_[q] = s;
  u_[q] = u_plus;
  (s.sign > 0 ? is_active_lo_ : is_active_up_)[s.row] = 1;
  ++q_;
}

void DenseActiveSetSolver::DropConstraint(int k) {
  const int n = n_, q = q_;
  const Side gone = active_[k];
  (gone.sign > 0 ? is_active_lo_ : is_active_up_)[gone.row] = 0;
  for (int c = k; c < q - 1; ++c) {
    active_[c] = active_[c + 1];
    u_[c] = u_[c + 1];
    for (int i = 0; i < q; ++i) R_(i, c) = R_(i, c + 1);
  }
  // R is upper Hessenberg from column k on: restore it with rotations.
  for (int j = k; j < q - 1; ++j) {
    const double a = R_(j, j), b = R_(j + 1, j);
    if (b == 0.0) continue;
    const double h = std::hypot(a, b), c = a / h, sn = b / h;
    for (int col = j; col < q - 1; ++col) {
      const double p = R_(j, col), t = R_(j + 1, col);
      R_(j, col) = c * p + sn * t;
      R_(j + 1, col) = -sn * p + c * t;
    }
    R_(j + 1, j) = 0.0;
    for (int r = 0; r < n; ++r) {
      const double p = J_(r, j), t = J_(r, j + 1);
      J_(r, j) = c * p + sn * t;
      J_(r, j + 1) = -sn * p + c * t;
    }
  }
  for (int i = 0; i < q; ++i) R_(i, q - 1) = 0.0;
  --q_;
}

bool DenseActiveSetSolver::RunDual(const model::QpData& qp, int* iterations, bool* limit) {
  const int n = n_, m = m_;
  *limit = false;
  // Unconstrained minimum x = −G⁻¹a = −J0 J0ᵀ a.
  d_.noalias() = J0_.transpose() * a_;
  x_.noalias() = -J0_ * d_;
  J_ = J0_;
  q_ = 0;
  std::fill(is_active_lo_.begin(), is_active_lo_.end(), 0);
  std::fill(is_active_up_.begin(), is_active_up_.end(), 0);
  ax_.noalias() = Ad_.transpose() * x_;
  int eq_next = 0, warm_next = 0;
  const int num_warm = settings_.warm_start ? num_warm_ : 0;
  for (;;) {
    if (*iterations >= settings_.max_iter ||
        (settings_.time_limit_s > 0 && Now() > deadline_s_)) {
      *limit = true;
      return true;
    }
    // Choose the constraint to add: equalities, then the warm-start list,
    // then the most violated side.
    Side p{-1, 1.0};
    bool is_eq = false;
    double s_p = 0;
    while (eq_next < m && p.row < 0) {
      const int i = eq_next++;
      if (qp.l[i] == qp.u[i]) {
        const double s0 = ax_[i] - qp.l[i];
        p = Side{i, s0 > 0 ? -1.0 : 1.0};
        is_eq = true;
      }
    }
    while (p.row < 0 && warm_next < num_warm) {
      const Side w = warm_[warm_next++];
      double s;
      if (w.row < m && Violated(w, qp, &s)) p = w;
    }
    if (p.row < 0) {
      double worst = 0;
      for (int i = 0; i < m; ++i)
        for (double sign : {1.0, -1.0}) {
          double s;
          if (Violated(Side{i, sign}, qp, &s) && s < worst) {
            worst = s;
            p = Side{i, sign};
          }
        }
    }
    if (p.row < 0) return true;  // no violated constraint: optimal
    s_p = Slack(p, qp);
    double u_plus = 0;
    for (;;) {
      ++*iterations;
      np_ = p.sign * Ad_.col(p.row);
      d_.noalias() = J_.transpose() * np_;
      const int q = q_;
      z_.noalias() = J_.rightCols(n - q) * d_.tail(n - q);
      for (int j = q - 1; j >= 0; --j) {  // r = R⁻¹ d[0:q]
        double v = d_[j];
        for (int k = j + 1; k < q; ++k) v -= R_(j, k) * r_[k];
        r_[j] = v / R_(j, j);
      }
      double t1 = kInf;
      int drop = -1;
      for (int j = 0; j < q; ++j) {
        const Side& a = active_[j];
        if (qp.l[a.row] == qp.u[a.row]) continue;  // equalities stay
        if (r_[j] > 0 && u_[j] / r_[j] < t1) {
          t1 = u_[j] / r_[j];
          drop = j;
        }
      }
      const double dq = d_.tail(n - q).norm();
      const bool dependent = !(dq > 1e-12 * std::max(1.0, d_.norm()));
      if (dependent) {
        if (is_eq && std::abs(s_p) <= 1e-3 * settings_.eps_abs) break;  // consistent, redundant
        if (drop < 0) return false;  // no step possible: infeasible
        for (int j = 0; j < q; ++j) u_[j] -= t1 * r_[j];
        u_plus += t1;
        DropConstraint(drop);
        continue;
      }
      const double t2 = -s_p / z_.dot(np_);
      const double t = std::min(t1, t2);
      x_ += t * z_;
      az_.noalias() = Ad_.transpose() * z_;
      ax_ += t * az_;
      for (int j = 0; j < q; ++j) u_[j] -= t * r_[j];
      u_plus += t;
      if (t2 <= t1) {
        AddConstraint(p, u_plus);
        break;
      }
      DropConstraint(drop);
      s_p = Slack(p, qp);
      if (*iterations >= settings_.max_iter) {
        *limit = true;
        return true;
      }
    }
  }
}

SolveStatus DenseActiveSetSolver::Solve(const model::QpData& qp, QpResult* result) {
  const double start = Now();
  if (!is_setup()) throw std::invalid_argument("DenseActiveSetSolver::Solve: call Setup first");
  if (qp.n() != n_ || qp.m() != m_ || qp.P.rows() != n_ || qp.P.cols() != n_ ||
      qp.A.rows() != m_ || qp.A.cols() != n_ || qp.u.size() != m_)
    throw std::invalid_argument("DenseActiveSetSolver::Solve: dimensions differ from Setup's");
  deadline_s_ = start + settings_.time_limit_s;
  result->message.clear();
  result->iterations = 0;
  result->x.resize(n_);
  result->y.resize(m_);
  auto finish = [&](SolveStatus status, const char* detail) {
    result->status = status;
    result->detail = detail;
    result->solve_s = Now() - start;
    return status;
  };
  // Dense data; reject non-finite values.
  G_.setZero();
  double diag_max = 1.0;
  bool finite = qp.q.allFinite();
  for (int j = 0; j < n_; ++j)
    for (model::SparseMatrix::InnerIterator it(qp.P, j); it; ++it) {
      finite = finite && std::isfinite(it.value());
      if (it.row() == j) {
        G_(j, j) += it.value();
        diag_max = std::max(diag_max, std::abs(it.value()));
      } else {
        G_(it.row(), j) += it.value();
        G_(j, it.row()) += it.value();
      }
    }
  Ad_.setZero();
  for (int j = 0; j < n_; ++j)
    for (model::SparseMatrix::InnerIterator it(qp.A, j); it; ++it) {
      finite = finite && std::isfinite(it.value());
      Ad_(j, it.row()) += it.value();
    }
  for (int i = 0; i < m_; ++i)
    if (std::isnan(qp.l[i]) || std::isnan(qp.u[i]) || qp.l[i] > qp.u[i]) finite = false;
  if (!finite) {
    result->message = "P, q or A has a non-finite value, or l has NaN or l > u";
    return finish(SolveStatus::kInvalidProblem, "invalid values");
  }
  eps_reg_ = settings_.regularisation * diag_max;
  for (int j = 0; j < n_; ++j) G_(j, j) += eps_reg_;
  if (!Factorise()) {
    std::ostringstream s;
    s << "P is not positive semidefinite: the Cholesky factorisation of P + eps*I (eps = "
      << eps_reg_ << ") failed; the dense solver accepts convex QPs only";
    result->message = s.str();
    return finish(SolveStatus::kInvalidProblem, "non-convex P");
  }
  if (!settings_.warm_start) {
    x_center_.setZero();
    num_warm_ = 0;
  } else if (!x_center_.allFinite()) {
    x_center_.setZero();
  }
  int iterations = 0;
  SolveStatus status = SolveStatus::kIterationLimit;
  const char* detail = "proximal iteration limit reached";
  for (int k = 0; k < settings_.max_proximal_iter; ++k) {
    a_ = qp.q - eps_reg_ * x_center_;
    bool limit = false;
    const bool feasible = RunDual(qp, &iterations, &limit);
    if (!feasible) {
      status = SolveStatus::kPrimalInfeasible;
      detail = "no step can reduce a violated constraint";
      break;
    }
    if (limit) {
      const bool timed = settings_.time_limit_s > 0 && Now() > deadline_s_;
      status = timed ? SolveStatus::kTimeLimit : SolveStatus::kIterationLimit;
      detail = timed ? "time limit reached" : "active-set iteration limit reached";
      break;
    }
    // Next proximal centre; the active set is the warm start of the next run.
    num_warm_ = 0;
    for (int j = 0; j < q_; ++j)
      if (qp.l[active_[j].row] != qp.u[active_[j].row]) warm_[num_warm_++] = active_[j];
    z_ = x_ - x_center_;
    const double step = z_.lpNorm<Eigen::Infinity>();
    x_center_ = x_;
    if (settings_.verbose)
      std::printf("gi prox %3d  active %3d  iterations %5d  eps*|dx| %.2e\n", k, q_, iterations,
                  eps_reg_ * step);
    if (eps_reg_ * step <= 0.1 * settings_.eps_abs) {
      status = SolveStatus::kSolved;
      detail = "converged";
      break;
    }
    // A proximal step along a recession direction (P d = 0, qᵀd < 0, A d in
    // the recession cone of [l, u]) means the objective is unbounded.
    if (k >= 2) {
      const double nd = step;
      rpx_.noalias() = G_ * z_;
      rpx_ -= eps_reg_ * z_;
      az_.noalias() = Ad_.transpose() * z_;
      bool recession = qp.q.dot(z_) < -1e-9 * nd * std::max(1.0, qp.q.lpNorm<Eigen::Infinity>()) &&
                       rpx_.lpNorm<Eigen::Infinity>() <= 1e-9 * nd * diag_max;
      for (int i = 0; recession && i < m_; ++i) {
        const double tol = 1e-9 * nd * std::max(1.0, Ad_.col(i).lpNorm<Eigen::Infinity>());
        if (!IsInfiniteBound(qp.u[i]) && az_[i] > tol) recession = false;
        if (!IsInfiniteBound(qp.l[i]) && az_[i] < -tol) recession = false;
      }
      if (recession) {
        status = SolveStatus::kDualInfeasible;
        detail = "proximal steps follow a recession direction";
        break;
      }
    }
  }
  y_.setZero();
  for (int j = 0; j < q_; ++j) y_[active_[j].row] -= active_[j].sign * u_[j];
  result->iterations = iterations;
  result->x = x_;
  result->y = y_;
  ResidualScales scales;
  result->residuals = ComputeResiduals(qp, x_, y_, &rax_, &rpx_, &raty_, &scales);
  result->objective = ObjectiveFromProduct(qp, x_, rpx_);
  if (status == SolveStatus::kDualInfeasible) {
    result->x = z_ / z_.lpNorm<Eigen::Infinity>();
  }
  if (status == SolveStatus::kSolved) {
    const double tol = settings_.eps_abs;
    const auto& r = result->residuals;
    if (!(r.primal <= tol && r.dual <= tol && r.gap <= tol)) {
      status = SolveStatus::kSolvedInaccurate;
      detail = "active set optimal; residuals above eps_abs";
    }
  }
  return finish(status, detail);
}

}  // namespace steplab::qp
