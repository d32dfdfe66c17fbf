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

double Now() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

}  // namespace

void DenseActiveSetSolver::Setup(const model::QpData& qp) {
  model::ValidateQpData(qp, "DenseActiveSetSolver::Setup");
  const int n = qp.n(), m = qp.m();
  if (n > settings_.max_variables)
    throw std::invalid_argument(
        "DenseActiveSetSolver::Setup: n = " + std::to_string(n) + " exceeds max_variables = " +
        std::to_string(settings_.max_variables) + " (use the sparse solver for large QPs)");
  n_ = n;
  m_ = m;
  for (Eigen::MatrixXd* M : {&L_, &R_, &BW_}) M->setZero(n, n);
  Ad_.setZero(n, m);
  B_.setZero(n, m);
  for (Eigen::VectorXd* v : {&a_, &at_, &x_, &x0_, &x_center_, &w_, &z_, &l_diag_, &rpx_, &raty_})
    v->setZero(n);
  for (Eigen::VectorXd* v : {&v_, &rt_, &r_, &u_, &u0_}) v->setZero(n + 1);
  for (Eigen::VectorXd* v : {&ax_, &az_, &y_, &rax_, &s0_lo_, &s0_up_, &farkas_y_}) v->setZero(m);
  active_.assign(n + 1, Side{0, 1.0});
  warm_.assign(n + 1, Side{0, 1.0});
  drop_mask_.assign(n + 1, 0);
  old_index_.assign(n + 1, 0);
  // DropSides' rotations: at most (sides dropped) × q per pass.
  rot_row_.assign(64 * (n + 1), 0);
  rot_c_.assign(64 * (n + 1), 0.0);
  rot_s_.assign(64 * (n + 1), 0.0);
  BW_shift_.setZero(n, n);
  shift_row_from_.assign(m, -1);
  row_to_.assign(m, -1);
  shift_col_from_.assign(n, -1);
  col_used_.assign(n, 0);
  shift_pending_ = false;
  reinstall_.assign(n + 1, Side{0, 1.0});
  is_active_lo_.assign(m, 0);
  is_active_up_.assign(m, 0);
  is_target_lo_.assign(m, 0);
  is_target_up_.assign(m, 0);
  b_valid_.assign(m, 0);
  // Pattern caches, sized for this structure (a later Solve with more
  // nonzeros still works, uncached).
  p_outer_.assign(n + 1, 0);
  p_inner_.assign(qp.P.nonZeros(), 0);
  p_values_.assign(qp.P.nonZeros(), 0.0);
  a_outer_.assign(n + 1, 0);
  a_inner_.assign(qp.A.nonZeros(), 0);
  a_values_.assign(qp.A.nonZeros(), 0.0);
  // Rows with one entry in the pattern (variable bounds) apart.
  std::vector<int> count(m, 0);
  for (int j = 0; j < n; ++j)
    for (model::SparseMatrix::InnerIterator it(qp.A, j); it; ++it) ++count[it.row()];
  single_col_.assign(m, -1);
  for (int j = 0; j < n; ++j)
    for (model::SparseMatrix::InnerIterator it(qp.A, j); it; ++it)
      if (count[it.row()] == 1) single_col_[it.row()] = j;
  multi_rows_.clear();
  multi_pos_.assign(m, -1);
  for (int i = 0; i < m; ++i)
    if (single_col_[i] < 0) {
      multi_pos_[i] = static_cast<int>(multi_rows_.size());
      multi_rows_.push_back(i);
    }
  Ad_multi_.setZero(n, static_cast<int>(multi_rows_.size()));
  multi_out_.setZero(static_cast<int>(multi_rows_.size()));
  single_value_.setZero(m);
  std::copy(qp.A.outerIndexPtr(), qp.A.outerIndexPtr() + n + 1, a_outer_.begin());
  std::copy(qp.A.innerIndexPtr(), qp.A.innerIndexPtr() + qp.A.nonZeros(), a_inner_.begin());
  pattern_cached_ = qp.A.isCompressed();
  a_cache_finite_ = false;
  split_valid_ = pattern_cached_;
  factor_valid_ = false;
  keep_active_ = false;
  install_target_ = false;
  q_ = 0;
  num_warm_ = 0;
}

void DenseActiveSetSolver::SetWarmStartFromDuals(const Eigen::VectorXd& y) {
  if (!is_setup() || y.size() != m_)
    throw std::invalid_argument(
        "DenseActiveSetSolver::SetWarmStartFromDuals: y must have m entries");
  num_warm_ = 0;
  install_target_ = true;
  for (int i = 0; i < m_ && num_warm_ < n_; ++i)
    if (y[i] != 0) warm_[num_warm_++] = Side{i, y[i] < 0 ? 1.0 : -1.0};
}

void DenseActiveSetSolver::SetWarmStartShift(const std::vector<int>& row_from,
                                             const std::vector<int>& column_from) {
  if (!is_setup() || static_cast<int>(row_from.size()) != m_ ||
      static_cast<int>(column_from.size()) != n_)
    throw std::invalid_argument(
        "DenseActiveSetSolver::SetWarmStartShift: row_from needs m entries, column_from n");
  for (int r : row_from)
    if (r < -1 || r >= m_)
      throw std::invalid_argument(
          "DenseActiveSetSolver::SetWarmStartShift: row_from entries must be -1 or in [0, m)");
  std::fill(col_used_.begin(), col_used_.end(), 0);
  for (int c : column_from) {
    if (c < -1 || c >= n_ || (c >= 0 && col_used_[c]))
      throw std::invalid_argument(
          "DenseActiveSetSolver::SetWarmStartShift: column_from entries must be -1 or distinct "
          "in [0, n)");
    if (c >= 0) col_used_[c] = 1;
  }
  std::copy(row_from.begin(), row_from.end(), shift_row_from_.begin());
  std::copy(column_from.begin(), column_from.end(), shift_col_from_.begin());
  shift_pending_ = true;
}

namespace {

// Whether the pattern (outer, inner) of M equals the cached one; copies it
// into the cache when it differs and fits. `cached` says whether the cache
// now holds M's pattern.
bool SamePattern(const model::SparseMatrix& M, std::vector<int>* outer, std::vector<int>* inner,
                 bool* cached) {
  const int cols = static_cast<int>(M.cols());
  const int nnz = static_cast<int>(M.nonZeros());
  const int* mo = M.outerIndexPtr();
  const int* mi = M.innerIndexPtr();
  bool same = *cached && static_cast<int>(outer->size()) == cols + 1 && (*outer)[cols] == nnz &&
              M.isCompressed();
  for (int j = 0; same && j <= cols; ++j) same = (*outer)[j] == mo[j];
  for (int k = 0; same && k < nnz; ++k) same = (*inner)[k] == mi[k];
  if (same) return true;
  *cached = M.isCompressed() && static_cast<int>(outer->size()) == cols + 1 &&
            static_cast<int>(inner->size()) >= nnz;
  if (*cached) {
    std::copy(mo, mo + cols + 1, outer->begin());
    std::copy(mi, mi + nnz, inner->begin());
  }
  return false;
}

}  // namespace

bool DenseActiveSetSolver::UpdateData(const model::QpData& qp, QpResult* result) {
  const int n = n_;
  bool finite = qp.q.allFinite();
  for (int i = 0; i < m_; ++i)
    if (std::isnan(qp.l[i]) || std::isnan(qp.u[i]) || qp.l[i] > qp.u[i] ||
        (model::IsInfiniteBound(qp.l[i]) && qp.l[i] > 0) ||
        (model::IsInfiniteBound(qp.u[i]) && qp.u[i] < 0))
      finite = false;
  // P: unchanged pattern and values keep the factorisation.
  bool p_cached = factor_valid_;
  const bool p_same = SamePattern(qp.P, &p_outer_, &p_inner_, &p_cached);
  const int p_nnz = static_cast<int>(qp.P.nonZeros());
  const double* pv = qp.P.valuePtr();
  bool p_changed = !p_same || !factor_valid_;
  for (int k = 0; k < p_nnz; ++k) {
    finite = finite && std::isfinite(pv[k]);
    if (!p_changed && pv[k] != p_values_[k]) p_changed = true;
  }
  // A: the dense copy is rewritten only where the values change; the
  // transformed normal of a changed row is recomputed when next used.
  const bool a_same = SamePattern(qp.A, &a_outer_, &a_inner_, &pattern_cached_);
  if (!a_same) {
    split_valid_ = false;  // the split follows Setup's pattern only
    Ad_.setZero();
    std::fill(b_valid_.begin(), b_valid_.end(), 0);
  }
  const int a_nnz = static_cast<int>(qp.A.nonZeros());
  const double* av = qp.A.valuePtr();
  bool a_finite = true;
  if (a_same) {
    // Compare with the cached values in storage order; touch the dense
    // copies only where a value changed. Unchanged values were checked
    // finite when cached (unless a_cache_finite_ says otherwise).
    if (!a_cache_finite_)
      for (int k = 0; k < a_nnz; ++k) a_finite = a_finite && std::isfinite(av[k]);
    for (int j = 0; j < n; ++j)
      for (int k = a_outer_[j]; k < a_outer_[j + 1]; ++k) {
        if (av[k] == a_values_[k]) continue;
        a_finite = a_finite && std::isfinite(av[k]);
        const int i = a_inner_[k];
        a_values_[k] = av[k];
        Ad_(j, i) = av[k];
        b_valid_[i] = 0;
        if (split_valid_) {
          if (single_col_[i] >= 0)
            single_value_[i] = av[k];
          else
            Ad_multi_(j, multi_pos_[i]) = av[k];
        }
      }
  } else {
    for (int j = 0; j < n; ++j)
      for (model::SparseMatrix::InnerIterator it(qp.A, j); it; ++it) {
        a_finite = a_finite && std::isfinite(it.value());
        Ad_(j, it.row()) += it.value();
      }
    if (pattern_cached_) std::copy(av, av + a_nnz, a_values_.begin());
  }
  a_cache_finite_ = a_finite;
  finite = finite && a_finite;
  if (!finite) {
    result->message = "P, q or A has a non-finite value, or l has NaN or l > u";
    factor_valid_ = false;
    return false;
  }
  if (!p_changed) return true;
  factor_valid_ = false;
  keep_active_ = false;
  std::fill(b_valid_.begin(), b_valid_.end(), 0);
  if (p_cached && p_nnz <= static_cast<int>(p_values_.size()))
    std::copy(pv, pv + p_nnz, p_values_.begin());
  diag_max_ = 1.0;
  diagonal_ = true;
  for (int j = 0; j < n; ++j)
    for (model::SparseMatrix::InnerIterator it(qp.P, j); it; ++it) {
      if (it.row() == j)
        diag_max_ = std::max(diag_max_, std::abs(it.value()));
      else if (it.value() != 0)
        diagonal_ = false;
    }
  // P itself when it is numerically positive definite, else P + εI.
  if (Factorise(qp.P, 0.0)) {
    eps_reg_ = 0;
  } else {
    eps_reg_ = settings_.regularisation * diag_max_;
    if (!Factorise(qp.P, eps_reg_)) {
      std::ostringstream s;
      s << "P is not positive semidefinite: the Cholesky factorisation of P + eps*I (eps = "
        << eps_reg_ << ") failed; the dense solver accepts convex QPs only";
      result->message = s.str();
      return false;
    }
  }
  factor_valid_ = p_cached;
  // Uncacheable pattern: factorise again next time.
  return true;
}

bool DenseActiveSetSolver::Factorise(const model::SparseMatrix& P, double eps) {
  const int n = n_;
  // Lower triangle of G = P + eps I (P is stored as its upper triangle).
  L_.setZero();
  for (int j = 0; j < n; ++j) L_(j, j) = eps;
  for (int j = 0; j < n; ++j)
    for (model::SparseMatrix::InnerIterator it(P, j); it; ++it) L_(j, it.row()) += it.value();
  const double tol = eps > 0 ? 0.0 : settings_.pd_tolerance;
  w_ = L_.diagonal();  // G_jj, for the pivot test
  if (!diagonal_) {
    // Blocked Cholesky in place (Eigen's LLT on a Ref); the pivots are
    // checked below.
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(L_);
    if (llt.info() != Eigen::Success) return false;
    for (int j = 0; j < n; ++j) {
      const double ljj = L_(j, j);
      if (!(ljj * ljj > tol * std::abs(w_[j])) || !(ljj > 0)) return false;
    }
    // Keep the upper triangle zero so that L_ reads as L.
    for (int j = 1; j < n; ++j) L_.col(j).head(j).setZero();
  } else {
    for (int j = 0; j < n; ++j) {
      if (!(L_(j, j) > 0) || !(L_(j, j) > tol * std::abs(w_[j]))) return false;
      L_(j, j) = std::sqrt(L_(j, j));
    }
  }
  l_diag_ = L_.diagonal();
  return true;
}

void DenseActiveSetSolver::SolveL(double* v) const {
  Eigen::Map<Eigen::VectorXd> x(v, n_);
  if (diagonal_) {
    x.array() /= l_diag_.array();
  } else {
    L_.triangularView<Eigen::Lower>().solveInPlace(x);
  }
}

void DenseActiveSetSolver::SolveLt(double* v) const {
  Eigen::Map<Eigen::VectorXd> x(v, n_);
  if (diagonal_) {
    x.array() /= l_diag_.array();
  } else {
    L_.triangularView<Eigen::Lower>().transpose().solveInPlace(x);
  }
}

const double* DenseActiveSetSolver::Normal(int row) {
  double* b = B_.col(row).data();
  if (!b_valid_[row]) {
    B_.col(row) = Ad_.col(row);
    SolveL(b);
    b_valid_[row] = 1;
  }
  return b;
}

bool DenseActiveSetSolver::RefreshActiveSet(const model::QpData& qp) {
  if (!keep_active_ || !settings_.warm_start) return false;
  // Sides whose row of A changed are taken out and put back with their new
  // normal; sides whose bound became infinite are taken out.
  int num_back = 0;
  for (int j = q_ - 1; j >= 0; --j) {
    const Side s = active_[j];
    const bool unbounded = s.sign > 0 ? IsInfiniteBound(qp.l[s.row]) : IsInfiniteBound(qp.u[s.row]);
    if (b_valid_[s.row] && !unbounded) continue;
    DropConstraint(j);
    if (!unbounded) reinstall_[num_back++] = s;
  }
  for (int k = num_back - 1; k >= 0; --k) TryAppend(reinstall_[k]);
  return true;
}

void DenseActiveSetSolver::ProductA(const double* x_raw, double* out_raw) {
  Eigen::Map<const Eigen::VectorXd> x(x_raw, n_);
  Eigen::Map<Eigen::VectorXd> out(out_raw, m_);
  if (!split_valid_) {
    out.noalias() = Ad_.transpose() * x;
    return;
  }
  multi_out_.noalias() = Ad_multi_.transpose() * x;
  for (int i = 0; i < m_; ++i) {
    const int j = single_col_[i];
    out[i] = j >= 0 ? single_value_[i] * x[j] : multi_out_[multi_pos_[i]];
  }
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

double DenseActiveSetSolver::Project(const double* b_raw, double sign, bool first_pass_done) {
  const int n = n_, q = q_;
  Eigen::Map<const Eigen::VectorXd> b(b_raw, n);
  w_ = sign * b;
  const double b_norm = w_.norm();
  if (!first_pass_done) rt_.head(q).setZero();
  r_.head(q).setZero();
  if (q == 0) return b_norm;
  const auto BW = BW_.leftCols(q);
  auto R = R_.topLeftCorner(q, q).triangularView<Eigen::Upper>();
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 0 && first_pass_done) {
      v_.head(q) = rt_.head(q);  // R⁻ᵀ B_Wᵀ w, given
    } else {
      v_.head(q).noalias() = BW.transpose() * w_;
      R.transpose().solveInPlace(v_.head(q));  // v ← R⁻ᵀ B_Wᵀ w
      rt_.head(q) += v_.head(q);
    }
    R.solveInPlace(v_.head(q));  // v ← R⁻¹ R⁻ᵀ B_Wᵀ w
    r_.head(q) += v_.head(q);
    w_.noalias() -= BW * v_.head(q);
    // Twice is enough (Kahan–Parlett): repeat only after heavy cancellation.
    const double w_norm = w_.norm();
    if (w_norm > 0.5 * b_norm) return w_norm;
  }
  return w_.norm();
}

void DenseActiveSetSolver::Append(const Side& s, double rho, double u_plus) {
  const int q = q_;
  R_.col(q).head(q) = rt_.head(q);
  R_(q, q) = rho;
  BW_.col(q) = s.sign * B_.col(s.row);
  active_[q] = s;
  u_[q] = u_plus;
  (s.sign > 0 ? is_active_lo_ : is_active_up_)[s.row] = 1;
  ++q_;
}

bool DenseActiveSetSolver::TryAppend(const Side& s) {
  if (q_ >= n_) return false;
  const double* b = Normal(s.row);
  const double b_norm = Eigen::Map<const Eigen::VectorXd>(b, n_).norm();
  const int q = q_;
  if (q > 0) {
    // No primal step follows: R's new column rt = R⁻ᵀ B_Wᵀ b and
    // ρ² = ‖b‖² − ‖rt‖² suffice unless cancellation is heavy. (A looser
    // test, ρ² > 1e-3‖b‖², cost a degenerate LP, QBRANDY, its solution.)
    rt_.head(q).noalias() = BW_.leftCols(q).transpose() * Eigen::Map<const Eigen::VectorXd>(b, n_);
    rt_.head(q) *= s.sign;
    R_.topLeftCorner(q, q).triangularView<Eigen::Upper>().transpose().solveInPlace(rt_.head(q));
    const double rho2 = b_norm * b_norm - rt_.head(q).squaredNorm();
    if (rho2 > 0.25 * b_norm * b_norm) {
      Append(s, std::sqrt(rho2), 0.0);
      return true;
    }
  }
  const double rho = Project(b, s.sign, /*first_pass_done=*/q > 0);
  if (!(rho > 1e-10 * std::max(1.0, b_norm))) return false;
  Append(s, rho, 0.0);
  return true;
}

void DenseActiveSetSolver::ComputeMultipliers(const model::QpData& qp) {
  // RᵀR u = β_W + B_Wᵀ ã, with β the bounds of the active sides.
  const int q = q_;
  if (q == 0) return;
  for (int j = 0; j < q; ++j) {
    const Side& s = active_[j];
    const double beta = s.sign > 0 ? qp.l[s.row] : -qp.u[s.row];
    u_[j] = beta;
  }
  u_.head(q).noalias() += BW_.leftCols(q).transpose() * at_;
  auto R = R_.topLeftCorner(q, q).triangularView<Eigen::Upper>();
  R.transpose().solveInPlace(u_.head(q));
  R.solveInPlace(u_.head(q));
}

void DenseActiveSetSolver::ComputePrimal() {
  // y = −ã + B_W u, x = L⁻ᵀ y.
  x_ = -at_;
  x_.noalias() += BW_.leftCols(q_) * u_.head(q_);
  SolveLt(x_.data());
}

void DenseActiveSetSolver::DropConstraint(int k) {
  for (int j = 0; j < q_; ++j) drop_mask_[j] = j == k ? 1 : 0;
  DropSides();
}

void DenseActiveSetSolver::DropNegativeMultipliers(const model::QpData& qp) {
  for (;;) {
    ComputeMultipliers(qp);
    int worst = -1;
    double u_min = 0;
    for (int j = 0; j < q_; ++j) {
      const int i = active_[j].row;
      if (qp.l[i] != qp.u[i] && u_[j] < u_min) {
        u_min = u_[j];
        worst = j;
      }
    }
    if (worst < 0) return;
    DropConstraint(worst);
  }
}

bool DenseActiveSetSolver::Homotopy(const model::QpData& qp, int* iterations) {
  const int m = m_;
  if (!x_.allFinite()) return false;
  // Start: the previous solution x0 with multipliers u0 ≥ 0 on the kept set
  // W is optimal for data (a0, β0, l0, u0) chosen to make it so; the data
  // then move linearly to the QP's, and W changes where a multiplier reaches
  // zero (drop) or an inactive side its bound (add).
  x0_ = x_;
  for (int j = 0; j < q_; ++j) {
    const int i = active_[j].row;
    u0_[j] = qp.l[i] == qp.u[i] ? u_[j] : std::max(u_[j], 0.0);
  }
  ProductA(x0_.data(), ax_.data());
  for (int i = 0; i < m; ++i) {
    s0_lo_[i] = IsInfiniteBound(qp.l[i]) ? kInf : std::max(0.0, ax_[i] - qp.l[i]);
    s0_up_[i] = IsInfiniteBound(qp.u[i]) ? kInf : std::max(0.0, qp.u[i] - ax_[i]);
  }
  const int max_changes = std::max(10, 2 * (n_ + m));
  for (int change = 0;; ++change) {
    ComputeMultipliers(qp);  // u_, x_, ax_: the end point for W
    ComputePrimal();
    ProductA(x_.data(), ax_.data());
    if (change >= max_changes || *iterations >= settings_.max_iter) return false;
    if (settings_.time_limit_s > 0 && Now() > deadline_s_) return false;
    double tau = 1.0;
    int drop = -1;
    Side add{-1, 1.0};
    for (int j = 0; j < q_; ++j) {
      const int i = active_[j].row;
      if (qp.l[i] == qp.u[i] || !(u_[j] < 0)) continue;
      const double t = u0_[j] / (u0_[j] - u_[j]);
      if (t < tau) {
        tau = t;
        drop = j;
      }
    }
    for (int i = 0; i < m; ++i) {
      if (qp.l[i] == qp.u[i]) continue;  // equalities: the method's loop
      if (!is_active_lo_[i] && s0_lo_[i] < kInf) {
        const double s1 = ax_[i] - qp.l[i];
        if (s1 < -1e-3 * settings_.eps_abs) {
          const double t = s0_lo_[i] / (s0_lo_[i] - s1);
          if (t < tau) {
            tau = t;
            drop = -1;
            add = Side{i, 1.0};
          }
        }
      }
      if (!is_active_up_[i] && s0_up_[i] < kInf) {
        const double s1 = qp.u[i] - ax_[i];
        if (s1 < -1e-3 * settings_.eps_abs) {
          const double t = s0_up_[i] / (s0_up_[i] - s1);
          if (t < tau) {
            tau = t;
            drop = -1;
            add = Side{i, -1.0};
          }
        }
      }
    }
    if (drop < 0 && add.row < 0) return true;  // the end point is optimal
    // Move to the blocking point.
    x0_ += tau * (x_ - x0_);
    for (int j = 0; j < q_; ++j) u0_[j] += tau * (u_[j] - u0_[j]);
    for (int i = 0; i < m; ++i) {
      if (s0_lo_[i] < kInf)
        s0_lo_[i] = std::max(0.0, s0_lo_[i] + tau * (ax_[i] - qp.l[i] - s0_lo_[i]));
      if (s0_up_[i] < kInf)
        s0_up_[i] = std::max(0.0, s0_up_[i] + tau * (qp.u[i] - ax_[i] - s0_up_[i]));
    }
    ++*iterations;
    if (drop >= 0) {
      const Side gone = active_[drop];
      for (int j = drop; j < q_ - 1; ++j) u0_[j] = u0_[j + 1];
      DropConstraint(drop);
      (gone.sign > 0 ? s0_lo_ : s0_up_)[gone.row] = 0.0;
      continue;
    }
    // Add: if its normal depends on W, first move multiplier weight onto it
    // (N u unchanged) until an inequality of W reaches zero, and drop that.
    const double* b = Normal(add.row);
    const double b_norm = Eigen::Map<const Eigen::VectorXd>(b, n_).norm();
    double rho = Project(b, add.sign);
    double u_add = 0;
    if (!(rho > 1e-12 * std::max(1.0, b_norm)) || q_ >= n_) {
      double t1 = kInf;
      int k = -1;
      for (int j = 0; j < q_; ++j) {
        const int i = active_[j].row;
        if (qp.l[i] != qp.u[i] && r_[j] > 0 && u0_[j] / r_[j] < t1) {
          t1 = u0_[j] / r_[j];
          k = j;
        }
      }
      if (k < 0) return false;  // the method's loop decides (infeasible)
      for (int j = 0; j < q_; ++j) u0_[j] -= t1 * r_[j];
      u_add = t1;
      const Side gone = active_[k];
      for (int j = k; j < q_ - 1; ++j) u0_[j] = u0_[j + 1];
      DropConstraint(k);
      (gone.sign > 0 ? s0_lo_ : s0_up_)[gone.row] = 0.0;
      rho = Project(b, add.sign);
      if (!(rho > 1e-12 * std::max(1.0, b_norm))) return false;
    }
    u0_[q_] = u_add;
    Append(add, rho, 0.0);
  }
}

bool DenseActiveSetSolver::Downdate(const double* d) {
  // RᵀR − ddᵀ = R̃ᵀR̃ (LINPACK dchdd's scheme): p = R⁻ᵀd, α = √(1 − ‖p‖²),
  // rotations chosen on (α, p_i) from the last index up, applied to R.
  const int q = q_;
  if (q == 0) return true;
  auto R = R_.topLeftCorner(q, q).triangularView<Eigen::Upper>();
  auto p = v_.head(q);
  for (int j = 0; j < q; ++j) p[j] = d[j];
  R.transpose().solveInPlace(p);
  const double p2 = p.squaredNorm();
  if (!(p2 < 1.0 - 1e-8)) return false;  // (nearly) singular after the downdate
  double alpha = std::sqrt(1.0 - p2);
  auto c = rt_.head(q);
  for (int i = q - 1; i >= 0; --i) {
    const double scale = alpha + std::abs(p[i]);
    const double a = alpha / scale, b = p[i] / scale, norm = std::sqrt(a * a + b * b);
    c[i] = a / norm;
    p[i] = b / norm;
    alpha = scale * norm;
  }
  // Column j takes rotations i = j..0 in turn (a chain through xx); kBlock
  // columns at a time keep kBlock independent chains in flight.
  constexpr int kBlock = 8;
  for (int j0 = 0; j0 < q; j0 += kBlock) {
    const int jb = std::min(kBlock, q - j0);
    double xx[kBlock] = {0, 0, 0, 0, 0, 0, 0, 0};
    double* col[kBlock];
    for (int b = 0; b < jb; ++b) col[b] = R_.col(j0 + b).data();
    for (int i = j0 + jb - 1; i >= 0; --i) {
      const double ci = c[i], si = p[i];
      for (int b = std::max(0, i - j0); b < jb; ++b) {
        const double r = col[b][i];
        const double t = ci * xx[b] + si * r;
        col[b][i] = ci * r - si * xx[b];
        xx[b] = t;
      }
    }
  }
  for (int j = 0; j < q; ++j)
    if (!(R_(j, j) != 0.0) || !std::isfinite(R_(j, j))) return false;
  return true;
}

bool DenseActiveSetSolver::ApplyShift(const model::QpData& qp) {
  shift_continued_ = 0;
  if (!keep_active_ || !settings_.warm_start || !diagonal_) return false;
  const int n = n_, m = m_;
  // G must read the same in the continued variables.
  std::fill(col_used_.begin(), col_used_.end(), 0);
  for (int j = 0; j < n; ++j) {
    const int from = shift_col_from_[j];
    if (from < 0) continue;
    if (l_diag_[j] != l_diag_[from]) return false;
    col_used_[from] = 1;
  }
  // Where each previous row went (the first row continuing it).
  std::fill(row_to_.begin(), row_to_.end(), -1);
  for (int i = 0; i < m; ++i) {
    const int from = shift_row_from_[i];
    if (from >= 0 && row_to_[from] < 0) row_to_[from] = i;
  }
  // 1. Sides that do not continue leave (still in the previous coordinates).
  int num_out = 0;
  for (int j = 0; j < q_; ++j) {
    drop_mask_[j] = row_to_[active_[j].row] < 0 ? 1 : 0;
    num_out += drop_mask_[j];
  }
  if (num_out > 0) DropSides();
  // 2. The variables that end: a downdate of R by their row of B_W each.
  const int q = q_;
  for (int j = 0; j < n; ++j) {
    if (col_used_[j]) continue;
    for (int k = 0; k < q; ++k) z_[k] = BW_(j, k);
    if (!Downdate(z_.data())) return false;
  }
  // 3. B_W in the new coordinates (new variables: zero), the sides renamed.
  for (int k = 0; k < q; ++k) {
    double* dst = BW_shift_.col(k).data();
    const double* src = BW_.col(k).data();
    for (int j = 0; j < n; ++j) {
      const int from = shift_col_from_[j];
      dst[j] = from >= 0 ? src[from] : 0.0;
    }
  }
  BW_.swap(BW_shift_);
  for (int k = 0; k < q; ++k) {
    const Side& s = active_[k];
    (s.sign > 0 ? is_active_lo_ : is_active_up_)[s.row] = 0;
  }
  for (int k = 0; k < q; ++k) {
    Side& s = active_[k];
    s.row = row_to_[s.row];
    (s.sign > 0 ? is_active_lo_ : is_active_up_)[s.row] = 1;
  }
  // 4. Checked, not trusted: a side whose new normal differs from its
  // continued one (or whose bound is gone) leaves too, to come back (if
  // named by the target or an equality) with its own normal. A kept side
  // keeps its continued normal, which R factorises exactly (within 1e-12
  // of the new one, checked again every solve).
  num_out = 0;
  for (int k = 0; k < q; ++k) {
    const Side& s = active_[k];
    const bool unbounded = s.sign > 0 ? IsInfiniteBound(qp.l[s.row]) : IsInfiniteBound(qp.u[s.row]);
    const Eigen::Map<const Eigen::VectorXd> b(Normal(s.row), n);
    const double scale = std::max(1.0, b.lpNorm<Eigen::Infinity>());
    const double diff = (BW_.col(k) - s.sign * b).lpNorm<Eigen::Infinity>();
    drop_mask_[k] = unbounded || !(diff <= 1e-12 * scale) ? 1 : 0;
    num_out += drop_mask_[k];
  }
  if (num_out > 0) DropSides();
  shift_continued_ = q_;
  // Equalities not in W (new, or changed) are appended as in a cold start.
  for (int i = 0; i < m; ++i)
    if (qp.l[i] == qp.u[i] && !is_active_lo_[i] && !is_active_up_[i]) TryAppend(Side{i, 1.0});
  return true;
}

bool DenseActiveSetSolver::IsWarmCandidate(const Side& w, const model::QpData& qp) const {
  if (w.row < 0 || w.row >= m_ || qp.l[w.row] == qp.u[w.row]) return false;
  return !(w.sign > 0 ? IsInfiniteBound(qp.l[w.row]) : IsInfiniteBound(qp.u[w.row]));
}

void DenseActiveSetSolver::InstallTarget(const model::QpData& qp) {
  for (int k = 0; k < num_warm_; ++k) {
    const Side& w = warm_[k];
    if (IsWarmCandidate(w, qp)) (w.sign > 0 ? is_target_lo_ : is_target_up_)[w.row] = 1;
  }
  // Out: the kept inequality sides the target does not name, all at once.
  int num_out = 0;
  for (int j = 0; j < q_; ++j) {
    const Side& s = active_[j];
    const bool keep =
        qp.l[s.row] == qp.u[s.row] || (s.sign > 0 ? is_target_lo_ : is_target_up_)[s.row];
    drop_mask_[j] = keep ? 0 : 1;
    num_out += keep ? 0 : 1;
  }
  if (num_out > 0) DropSides();
  // In: the target's sides not yet active, in the target's order.
  for (int k = 0; k < num_warm_; ++k) {
    const Side w = warm_[k];
    if (!IsWarmCandidate(w, qp)) continue;
    (w.sign > 0 ? is_target_lo_ : is_target_up_)[w.row] = 0;
    if (is_active_lo_[w.row] || is_active_up_[w.row]) continue;
    TryAppend(w);
  }
}

void DenseActiveSetSolver::DropSides() {
  // Compact the kept columns (column c of the result has entries in rows
  // 0..j_c, j_c its old index), then restore the triangle with rotations of
  // adjacent rows, bottom up in each column. In passes of at most
  // rot_c_.size() / q sides, the rotations' storage.
  for (bool pending = true; pending;) {
    const int q = q_;
    const int per_pass = std::max<int>(1, static_cast<int>(rot_c_.size()) / std::max(1, q));
    int c = 0, dropped = 0;
    pending = false;
    for (int j = 0; j < q; ++j) {
      if (drop_mask_[j] && dropped < per_pass) {
        const Side& gone = active_[j];
        (gone.sign > 0 ? is_active_lo_ : is_active_up_)[gone.row] = 0;
        ++dropped;
        continue;
      }
      drop_mask_[c] = drop_mask_[j];
      pending = pending || drop_mask_[j];
      if (c != j) {
        active_[c] = active_[j];
        u_[c] = u_[j];
        R_.col(c).head(j + 1) = R_.col(j).head(j + 1);
        BW_.col(c) = BW_.col(j);
      }
      old_index_[c++] = j;
    }
    const int q_new = c;
    // Column by column (contiguous): first the rotations of the columns on
    // its left, in order, then the new ones zeroing its subdiagonal.
    // kBlock columns at a time take the rotations of the columns before
    // them together (independent chains), then their own in turn.
    constexpr int kBlock = 4;
    int num_rot = 0;
    for (int c0 = 0; c0 < q_new; c0 += kBlock) {
      const int cb = std::min(kBlock, q_new - c0);
      double* x[kBlock];
      for (int b = 0; b < cb; ++b) x[b] = R_.col(c0 + b).data();
      const int before = num_rot;
      for (int k = 0; k < before; ++k) {
        const int r = rot_row_[k];
        const double cs = rot_c_[k], sn = rot_s_[k];
        for (int b = 0; b < cb; ++b) {
          const double p = x[b][r - 1], t = x[b][r];
          x[b][r - 1] = cs * p + sn * t;
          x[b][r] = -sn * p + cs * t;
        }
      }
      for (int b = 0; b < cb; ++b) {
        const int col = c0 + b;
        double* y = x[b];
        for (int k = before; k < num_rot; ++k) {
          const int r = rot_row_[k];
          const double p = y[r - 1], t = y[r];
          y[r - 1] = rot_c_[k] * p + rot_s_[k] * t;
          y[r] = -rot_s_[k] * p + rot_c_[k] * t;
        }
        for (int r = old_index_[col]; r > col; --r) {
          const double a = y[r - 1], bb = y[r];
          if (bb == 0.0) continue;
          const double h = std::sqrt(a * a + bb * bb);
          rot_row_[num_rot] = r;
          rot_c_[num_rot] = a / h;
          rot_s_[num_rot] = bb / h;
          ++num_rot;
          y[r - 1] = h;
          y[r] = 0.0;
        }
      }
    }
    for (int col = q_new; col < q; ++col) R_.col(col).head(q).setZero();
    for (int col = 0; col < q_new; ++col) R_.col(col).segment(col + 1, q - col - 1).setZero();
    q_ = q_new;
  }
}

bool DenseActiveSetSolver::RunDual(const model::QpData& qp, int* iterations, bool* limit) {
  const int m = m_;
  *limit = false;
  at_ = a_;
  SolveL(at_.data());
  const bool shift = shift_pending_;
  shift_pending_ = false;
  const bool kept = shift ? ApplyShift(qp) : RefreshActiveSet(qp);
  const bool target = install_target_ && settings_.warm_start;
  install_target_ = false;
  if (kept && target) {
    InstallTarget(qp);
  } else if (!kept) {
    // Install the equalities and the warm-start sides at once (no primal
    // steps), skipping dependent normals.
    q_ = 0;
    std::fill(is_active_lo_.begin(), is_active_lo_.end(), 0);
    std::fill(is_active_up_.begin(), is_active_up_.end(), 0);
    // (The method's loop reports a time limit reached here.)
    const bool timed = settings_.time_limit_s > 0;
    for (int i = 0; i < m; ++i) {
      if (qp.l[i] == qp.u[i]) TryAppend(Side{i, 1.0});
      if (timed && (i & 63) == 0 && Now() > deadline_s_) break;
    }
    const int num_warm = settings_.warm_start ? num_warm_ : 0;
    for (int k = 0; k < num_warm && !(timed && Now() > deadline_s_); ++k) {
      const Side w = warm_[k];
      if (w.row >= m || qp.l[w.row] == qp.u[w.row]) continue;
      if (w.sign > 0 ? IsInfiniteBound(qp.l[w.row]) : IsInfiniteBound(qp.u[w.row])) continue;
      if (is_active_lo_[w.row] || is_active_up_[w.row]) continue;
      TryAppend(w);
    }
  }
  keep_active_ = settings_.warm_start;
  // (After a shift the previous x is in the previous coordinates.)
  if (!(kept && !target && !shift && Homotopy(qp, iterations))) {
    // Dual feasibility: drop the inequality with the most negative
    // multiplier until none is left.
    DropNegativeMultipliers(qp);
    ComputePrimal();
    ProductA(x_.data(), ax_.data());
  }
  int eq_next = 0;
  for (;;) {
    if (*iterations >= settings_.max_iter || (settings_.time_limit_s > 0 && Now() > deadline_s_)) {
      *limit = true;
      return true;
    }
    // Choose the constraint to add: an equality left out as dependent that
    // is not satisfied, then the most violated side.
    Side p{-1, 1.0};
    bool is_eq = false;
    while (eq_next < m && p.row < 0) {
      const int i = eq_next++;
      if (qp.l[i] == qp.u[i] && !is_active_lo_[i] && !is_active_up_[i]) {
        const double s0 = ax_[i] - qp.l[i];
        if (std::abs(s0) > 1e-3 * settings_.eps_abs) {
          p = Side{i, s0 > 0 ? -1.0 : 1.0};
          is_eq = true;
        }
      }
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
    double s_p = Slack(p, qp);
    double u_plus = 0;
    for (;;) {
      ++*iterations;
      const double* b = Normal(p.row);
      const double b_norm = Eigen::Map<const Eigen::VectorXd>(b, n_).norm();
      const double rho = Project(b, p.sign);
      const int q = q_;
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
      const bool dependent = !(rho > 1e-12 * std::max(1.0, b_norm)) || q >= n_;
      if (dependent) {
        if (is_eq && std::abs(s_p) <= 1e-3 * settings_.eps_abs) break;  // consistent, redundant
        if (drop < 0) {  // no step possible: infeasible, if the ray proves it
          certified_ = IsFarkasCertificate(qp, p);
          return false;
        }
        for (int j = 0; j < q; ++j) u_[j] -= t1 * r_[j];
        u_plus += t1;
        DropConstraint(drop);
        continue;
      }
      // Primal step direction z = L⁻ᵀ w, with zᵀn_p = ‖w‖².
      const double t2 = -s_p / (rho * rho);
      const double t = std::min(t1, t2);
      z_ = w_;
      SolveLt(z_.data());
      x_ += t * z_;
      ProductA(z_.data(), az_.data());
      ax_ += t * az_;
      for (int j = 0; j < q; ++j) u_[j] -= t * r_[j];
      u_plus += t;
      if (t2 <= t1) {
        Append(p, rho, u_plus);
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

bool DenseActiveSetSolver::IsFarkasCertificate(const model::QpData& qp, const Side& p) {
  // Sides as sign·A_i x ≥ β_i with multipliers λ ≥ 0 (free on equalities):
  // λ_p = 1, λ_W = −r, and row duals y_i = −sign·λ (the layer's convention).
  farkas_y_.setZero();
  farkas_y_[p.row] -= p.sign;
  for (int j = 0; j < q_; ++j) farkas_y_[active_[j].row] += active_[j].sign * r_[j];
  const double eps = settings_.eps_infeasible;
  const double ny = farkas_y_.lpNorm<Eigen::Infinity>();
  farkas_norm_ = ny;
  farkas_support_ = kInf;
  farkas_aty_ = kInf;
  if (!(ny > 0) || !std::isfinite(ny)) return false;
  // Support uᵀy⁺ − lᵀy⁻ (as Σ_{y>0} u y + Σ_{y<0} l y).
  double support = 0;
  for (int i = 0; i < m_; ++i) {
    const double yi = farkas_y_[i];
    if (yi > 0) {
      if (IsInfiniteBound(qp.u[i])) return false;
      support += qp.u[i] * yi;
    } else if (yi < 0) {
      if (IsInfiniteBound(qp.l[i])) return false;
      support += qp.l[i] * yi;
    }
  }
  farkas_support_ = support;
  SparseTransposeProduct(qp.A, qp.A.valuePtr(), farkas_y_.data(), rpx_.data());
  farkas_aty_ = rpx_.lpNorm<Eigen::Infinity>();
  return support < -eps * ny && farkas_aty_ <= eps * ny;
}

SolveStatus DenseActiveSetSolver::Solve(const model::QpData& qp, QpResult* result) {
  const double start = Now();
  if (!is_setup()) throw std::invalid_argument("DenseActiveSetSolver::Solve: call Setup first");
  if (qp.n() != n_ || qp.m() != m_ || qp.P.rows() != n_ || qp.P.cols() != n_ || qp.A.rows() != m_ ||
      qp.A.cols() != n_ || qp.u.size() != m_)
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
  if (!UpdateData(qp, result)) {
    const bool non_convex = result->message.rfind("P is not", 0) == 0;
    return finish(SolveStatus::kInvalidProblem, non_convex ? "non-convex P" : "invalid values");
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
  // Positive definite P: one run. Otherwise proximal-point iterations.
  int max_runs = eps_reg_ > 0 ? settings_.max_proximal_iter : 1;
  int retries = 0;
  bool certified = false;
  for (int k = 0; k < max_runs; ++k) {
    if (eps_reg_ > 0) {
      a_ = qp.q - eps_reg_ * x_center_;
    } else {
      a_ = qp.q;
    }
    bool limit = false;
    const bool feasible = RunDual(qp, &iterations, &limit);
    if (!feasible && certified_) {
      status = SolveStatus::kPrimalInfeasible;
      detail = "Farkas certificate found (no step can reduce a violated constraint)";
      certified = true;
      break;
    }
    const bool timed_out = settings_.time_limit_s > 0 && Now() > deadline_s_;
    if (!feasible && (retries >= kMaxInfeasibleRetries || timed_out)) {
      status = SolveStatus::kNumericalFailure;
      detail = "infeasibility claimed without a valid Farkas certificate";
      std::ostringstream s;
      s << "the active-set method found no step for a violated constraint, but its ray y fails "
           "the Farkas test (|A'y|_inf = "
        << farkas_aty_ << ", u'y+ - l'y- = " << farkas_support_ << ", |y|_inf = " << farkas_norm_
        << ", eps_infeasible = " << settings_.eps_infeasible << ") after " << retries
        << " cold restart(s); the problem may be feasible (degenerate or ill-conditioned)";
      result->message = s.str();
      break;
    }
    if (!feasible) {
      // Unproven claim: start this proximal round again from scratch with a
      // larger ε (the proximal path also serves a positive definite P whose
      // single run failed), with the data's factorisation redone next solve.
      ++retries;
      eps_reg_ = eps_reg_ > 0 ? 100 * eps_reg_ : settings_.regularisation * diag_max_;
      if (!Factorise(qp.P, eps_reg_)) {
        status = SolveStatus::kNumericalFailure;
        detail = "refactorisation for a cold restart failed";
        break;
      }
      factor_valid_ = false;
      keep_active_ = false;
      num_warm_ = 0;
      std::fill(b_valid_.begin(), b_valid_.end(), 0);
      if (settings_.verbose)
        std::printf("gi prox %3d  uncertified infeasibility: cold restart, eps %.2e\n", k,
                    eps_reg_);
      max_runs = settings_.max_proximal_iter;
      k = -1;
      continue;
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
      SymmetricUpperProduct(qp.P, qp.P.valuePtr(), z_.data(), rpx_.data());  // P z
      SparseProduct(qp.A, qp.A.valuePtr(), z_.data(), az_.data());
      bool recession = qp.q.dot(z_) < -1e-9 * nd * std::max(1.0, qp.q.lpNorm<Eigen::Infinity>()) &&
                       rpx_.lpNorm<Eigen::Infinity>() <= 1e-9 * nd * diag_max_;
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
  if (certified) result->y = farkas_y_ / farkas_norm_;  // the certificate, ‖y‖∞ = 1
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
