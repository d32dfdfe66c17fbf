#include "qp/primal_dual_active_set_solver.h"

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
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

constexpr double kInf = std::numeric_limits<double>::infinity();

// The static detail strings (QpResult::detail never allocates).
constexpr const char* kConverged = "pdas: active set repeated; residuals within eps_abs";
constexpr const char* kFallbackIter =
    "pdas: max_iter reached; solved by the sparse interior-point fallback";
constexpr const char* kFallbackCycle =
    "pdas: active set cycled; solved by the sparse interior-point fallback";
constexpr const char* kFallbackNonFinite =
    "pdas: non-finite KKT solution; solved by the sparse interior-point fallback";
constexpr const char* kFallbackBounds =
    "pdas: inconsistent variable bounds; solved by the sparse interior-point fallback";
constexpr const char* kFallbackResiduals =
    "pdas: residuals above eps_abs at the repeated set; solved by the sparse interior-point "
    "fallback";

}  // namespace

void PrimalDualActiveSetSolver::Setup(const model::QpData& qp) {
  model::ValidateQpData(qp, "PrimalDualActiveSetSolver::Setup");
  if (!qp.P.isCompressed() || !qp.A.isCompressed())
    throw std::invalid_argument("PrimalDualActiveSetSolver::Setup: P and A must be compressed");
  const int n = qp.n(), m = qp.m();
  n_ = -1;
  P_outer_.assign(qp.P.outerIndexPtr(), qp.P.outerIndexPtr() + n + 1);
  P_inner_.assign(qp.P.innerIndexPtr(), qp.P.innerIndexPtr() + qp.P.nonZeros());
  A_outer_.assign(qp.A.outerIndexPtr(), qp.A.outerIndexPtr() + n + 1);
  A_inner_.assign(qp.A.innerIndexPtr(), qp.A.innerIndexPtr() + qp.A.nonZeros());

  // Row kinds: entries per row; single-entry rows are variable bounds.
  std::vector<int> count(m, 0);
  for (int i : A_inner_) ++count[i];
  row_kind_.assign(m, kEmpty);
  row_var_.assign(m, -1);
  row_entry_.assign(m, -1);
  general_of_row_.assign(m, -1);
  row_of_general_.clear();
  for (int i = 0; i < m; ++i) {
    if (count[i] == 1) {
      row_kind_[i] = kBound;
    } else if (count[i] > 1) {
      row_kind_[i] = kGeneral;
      general_of_row_[i] = static_cast<int>(row_of_general_.size());
      row_of_general_.push_back(i);
    }
  }
  const int mg = static_cast<int>(row_of_general_.size());
  for (int j = 0; j < n; ++j)
    for (int e = A_outer_[j]; e < A_outer_[j + 1]; ++e)
      if (row_kind_[A_inner_[e]] == kBound) {
        row_var_[A_inner_[e]] = j;
        row_entry_[A_inner_[e]] = e;
      }
  var_rows_ptr_.assign(n + 1, 0);
  for (int i = 0; i < m; ++i)
    if (row_kind_[i] == kBound) ++var_rows_ptr_[row_var_[i] + 1];
  for (int j = 0; j < n; ++j) var_rows_ptr_[j + 1] += var_rows_ptr_[j];
  var_rows_.assign(var_rows_ptr_[n], 0);
  {
    std::vector<int> next(var_rows_ptr_.begin(), var_rows_ptr_.end() - 1);
    for (int i = 0; i < m; ++i)
      if (row_kind_[i] == kBound) var_rows_[next[row_var_[i]]++] = i;
  }

  // KKT pattern, upper triangle over (x, y_g): P's columns (diagonal added
  // where missing), then per general row its entries and its diagonal.
  const int N = n + mg;
  std::vector<std::vector<int>> col_rows(N), col_src(N);  // src: P index, −2 − A index, −1 diag
  for (int j = 0; j < n; ++j) {
    bool diag = false;
    for (int p = P_outer_[j]; p < P_outer_[j + 1]; ++p) {
      col_rows[j].push_back(P_inner_[p]);
      col_src[j].push_back(p);
      diag = diag || P_inner_[p] == j;
    }
    if (!diag) {
      col_rows[j].push_back(j);
      col_src[j].push_back(-1);
    }
  }
  for (int j = 0; j < n; ++j)
    for (int e = A_outer_[j]; e < A_outer_[j + 1]; ++e) {
      const int k = general_of_row_[A_inner_[e]];
      if (k < 0) continue;
      col_rows[n + k].push_back(j);
      col_src[n + k].push_back(-2 - e);
    }
  for (int k = 0; k < mg; ++k) {
    col_rows[n + k].push_back(n + k);
    col_src[n + k].push_back(-1);
  }
  K_ptr_.assign(N + 1, 0);
  K_idx_.clear();
  K_of_P_.assign(P_inner_.size(), -1);
  K_of_A_.assign(A_inner_.size(), -1);
  K_diag_.assign(N, -1);
  for (int c = 0; c < N; ++c) {
    for (std::size_t t = 0; t < col_rows[c].size(); ++t) {
      const int pos = static_cast<int>(K_idx_.size());
      const int r = col_rows[c][t], src = col_src[c][t];
      K_idx_.push_back(r);
      if (r == c) K_diag_[c] = pos;
      if (src >= 0) K_of_P_[src] = pos;
      if (src <= -2) K_of_A_[-2 - src] = pos;
    }
    K_ptr_[c + 1] = static_cast<int>(K_idx_.size());
  }
  K_val_.assign(K_idx_.size(), 0.0);
  K_sign_.assign(N, 1);
  for (int k = 0; k < mg; ++k) K_sign_[n + k] = -1;
  kkt_.Analyze(N, K_ptr_, K_idx_);

  // P + ρI for the convexity check: the first n columns of K.
  C_ptr_.assign(K_ptr_.begin(), K_ptr_.begin() + n + 1);
  C_idx_.assign(K_idx_.begin(), K_idx_.begin() + K_ptr_[n]);
  C_of_P_ = K_of_P_;
  C_diag_.assign(K_diag_.begin(), K_diag_.begin() + n);
  C_val_.assign(C_idx_.size(), 0.0);
  if (n > 0) psd_.Analyze(n, C_ptr_, C_idx_);
  psd_sign_.assign(n, 1);
  P_checked_.assign(P_inner_.size(), 0.0);
  P_checked_valid_ = false;

  lb_.resize(n);
  ub_.resize(n);
  lb_row_.assign(n, -1);
  ub_row_.assign(n, -1);
  var_side_.assign(n, 0);
  row_side_.assign(mg, 0);
  xfix_.setZero(n);
  final_side_.assign(m, 0);
  start_side_.assign(m, 0);
  shift_tmp_.assign(m, 0);
  start_ = kStartCold;
  rhs_.setZero(N);
  sol_.setZero(N);
  res_.setZero(N);
  corr_.setZero(N);
  x_.setZero(n);
  yg_.setZero(mg);
  z_.setZero(n);
  px_.setZero(n);
  aty_.setZero(n);
  y_full_.setZero(m);
  ax_.setZero(m);
  // The nonzero off-diagonal entries of P (CompactP, per Solve): their
  // indices and, per variable, the ones it is in (as row or column).
  P_col_.assign(P_inner_.size(), 0);
  for (int j = 0; j < n; ++j)
    for (int p = P_outer_[j]; p < P_outer_[j + 1]; ++p) P_col_[p] = j;
  pc_src_.assign(P_inner_.size(), 0);
  var_P_ptr_.assign(n + 1, 0);
  var_P_.assign(2 * P_inner_.size(), 0);
  var_P_next_.assign(n, 0);
  num_pc_ = 0;
  A_col_.assign(A_inner_.size(), 0);
  gen_ptr_.assign(mg + 1, 0);
  for (int j = 0; j < n; ++j)
    for (int e = A_outer_[j]; e < A_outer_[j + 1]; ++e) {
      A_col_[e] = j;
      if (general_of_row_[A_inner_[e]] >= 0) ++gen_ptr_[general_of_row_[A_inner_[e]] + 1];
    }
  for (int k = 0; k < mg; ++k) gen_ptr_[k + 1] += gen_ptr_[k];
  gen_e_.assign(gen_ptr_[mg], 0);
  {
    std::vector<int> next(gen_ptr_.begin(), gen_ptr_.end() - 1);
    for (int e = 0; e < static_cast<int>(A_inner_.size()); ++e) {
      const int k = general_of_row_[A_inner_[e]];
      if (k >= 0) gen_e_[next[k]++] = e;
    }
  }
  acc_.setZero(n);
  racc_.setZero(mg);
  changed_vars_.assign(n, 0);
  changed_rows_.assign(mg, 0);
  P_diag_.assign(n, -1);
  for (int j = 0; j < n; ++j)
    for (int p = P_outer_[j]; p < P_outer_[j + 1]; ++p)
      if (P_inner_[p] == j) P_diag_[j] = p;
  aty_r_.setZero(n);
  agx_.setZero(mg);
  history_.assign(std::max(1, settings_.max_iter) + 1, 0);
  fallback_.reset();
  fallback_setup_ = false;
  n_ = n;
  m_ = m;
  mg_ = mg;
}

bool PrimalDualActiveSetSolver::PatternMatches(const model::QpData& qp) const {
  return SamePattern(qp, n_, m_, P_outer_, P_inner_, A_outer_, A_inner_);
}

// As SparseIpmSolver::CheckConvexity (on the unscaled P), skipped while P's
// values are those last found convex; with check_convexity = 1 and not
// `forced` (by a KKT factorisation's inertia), skipped once any P of this
// structure was.
bool PrimalDualActiveSetSolver::CheckConvexity(const model::QpData& qp, QpResult* result,
                                               bool forced) {
  const double* pv = qp.P.valuePtr();
  const std::size_t nnz = P_inner_.size();
  if (nnz == 0) return true;
  if (settings_.check_convexity == 0) return true;
  if (P_checked_valid_ &&
      ((settings_.check_convexity == 1 && !forced) ||
       std::equal(P_checked_.begin(), P_checked_.end(), pv)))
    return true;
  double diag_max = 1e-300;
  for (int j = 0; j < n_; ++j)
    for (int k = P_outer_[j]; k < P_outer_[j + 1]; ++k)
      if (P_inner_[k] == j) diag_max = std::max(diag_max, std::abs(pv[k]));
  const double rho = 1e-7 * std::max(diag_max, 1e-8);
  std::fill(C_val_.begin(), C_val_.end(), 0.0);
  for (std::size_t k = 0; k < nnz; ++k) C_val_[C_of_P_[k]] += pv[k];
  for (int j = 0; j < n_; ++j) C_val_[C_diag_[j]] += rho;
  // First over the nonzeros only (as SparseIpmSolver::CheckConvexity: P's
  // stored zeros cost nothing; pivots d <= 0 count as replaced); a failure
  // is confirmed, and located, by the factorisation of the whole pattern.
  psd_.AnalyzeNonzeros(C_val_.data());
  if (psd_.FactorSigned(C_val_.data(), psd_sign_.data(), std::numeric_limits<double>::denorm_min(),
                        -1.0) == 0) {
    std::copy(pv, pv + nnz, P_checked_.begin());
    P_checked_valid_ = true;
    return true;
  }
  bool ok = psd_.Factor(C_val_.data());
  int bad = -1;
  for (int j = 0; ok && j < n_; ++j)
    if (!(psd_.Pivot(j) > 0)) {
      ok = false;
      bad = j;
    }
  if (ok) {
    std::copy(pv, pv + nnz, P_checked_.begin());
    P_checked_valid_ = true;
    return true;
  }
  P_checked_valid_ = false;
  std::ostringstream s;
  s << "P is not positive semidefinite: the LDL' factorisation of P + rho*I (rho = " << rho
    << ") has a non-positive pivot";
  if (bad >= 0) s << " at variable " << bad;
  s << "; the pdas solver accepts convex QPs only";
  result->status = SolveStatus::kInvalidProblem;
  result->detail = "non-convex P";
  result->message = s.str();
  return false;
}

// The tightest bound of each variable over its bound rows (a x in [l, u]
// with a ≠ 0 bounds x by l/a, u/a). False when some lb > ub.
bool PrimalDualActiveSetSolver::MergeBounds(const model::QpData& qp) {
  const double* av = qp.A.valuePtr();
  bool consistent = true;
  for (int j = 0; j < n_; ++j) {
    double lb = -kInf, ub = kInf;
    int lr = -1, ur = -1;
    for (int t = var_rows_ptr_[j]; t < var_rows_ptr_[j + 1]; ++t) {
      const int i = var_rows_[t];
      const double a = av[row_entry_[i]];
      if (a == 0.0) continue;  // 0 in [l, u] or not: the residuals tell
      const double lo = IsInfiniteBound(qp.l[i]) ? -kInf : qp.l[i];
      const double hi = IsInfiniteBound(qp.u[i]) ? kInf : qp.u[i];
      const double blo = a > 0 ? lo / a : hi / a;
      const double bhi = a > 0 ? hi / a : lo / a;
      if (blo > lb) {
        lb = blo;
        lr = i;
      }
      if (bhi < ub) {
        ub = bhi;
        ur = i;
      }
    }
    lb_[j] = lb;
    ub_[j] = ub;
    lb_row_[j] = lr;
    ub_row_[j] = ur;
    if (lb > ub) consistent = false;
  }
  return consistent;
}

// The first guess: fixed variables and equalities always; other sides from
// the warm start (a side per row of A, the layer's convention), a bound
// row's side mapped onto its variable (a x ≤ u bounds x above iff a > 0).
void PrimalDualActiveSetSolver::InitialSides(const model::QpData& qp) {
  const signed char* start = nullptr;
  if (settings_.warm_start && start_ != kStartCold)
    start = start_ == kStartGiven ? start_side_.data() : final_side_.data();
  const double* av = qp.A.valuePtr();
  for (int j = 0; j < n_; ++j) {
    signed char side = 0;
    if (lb_[j] == ub_[j]) {
      side = 2;
    } else if (start != nullptr) {
      for (int t = var_rows_ptr_[j]; t < var_rows_ptr_[j + 1] && side == 0; ++t) {
        const int i = var_rows_[t];
        const double a = av[row_entry_[i]];
        if (start[i] == 0 || a == 0.0) continue;
        const int x_side = a > 0 ? start[i] : -start[i];
        if (x_side > 0 && std::isfinite(ub_[j])) side = 1;
        if (x_side < 0 && std::isfinite(lb_[j])) side = -1;
      }
    }
    var_side_[j] = side;
  }
  for (int k = 0; k < mg_; ++k) {
    const int i = row_of_general_[k];
    const bool has_l = !IsInfiniteBound(qp.l[i]), has_u = !IsInfiniteBound(qp.u[i]);
    signed char side = 0;
    if (has_l && has_u && qp.l[i] == qp.u[i]) {
      side = 2;
    } else if (start != nullptr) {
      if (start[i] > 0 && has_u) side = 1;
      if (start[i] < 0 && has_l) side = -1;
    }
    row_side_[k] = side;
  }
}

// The nonzero off-diagonal entries of this Solve's P (a pattern shared by
// many QPs holds many exact zeros: 548 nonzeros of 3452 entries in the
// IS-MPC offset formulation at C = 100), listed once per Solve so that the
// iterations visit only them.
void PrimalDualActiveSetSolver::CompactP(const model::QpData& qp) {
  const double* pv = qp.P.valuePtr();
  const int n = n_;
  const int nnz = static_cast<int>(P_inner_.size());
  std::fill(var_P_ptr_.begin(), var_P_ptr_.end(), 0);
  int count = 0;
  for (int p = 0; p < nnz; ++p) {
    if (pv[p] == 0.0 || P_inner_[p] == P_col_[p]) continue;
    pc_src_[count++] = p;
    ++var_P_ptr_[P_inner_[p] + 1];
    ++var_P_ptr_[P_col_[p] + 1];
  }
  num_pc_ = count;
  for (int j = 0; j < n; ++j) var_P_ptr_[j + 1] += var_P_ptr_[j];
  std::copy(var_P_ptr_.begin(), var_P_ptr_.end() - 1, var_P_next_.begin());
  for (int t = 0; t < count; ++t) {
    const int p = pc_src_[t];
    var_P_[var_P_next_[P_inner_[p]]++] = p;
    var_P_[var_P_next_[P_col_[p]]++] = p;
  }
}

// K's values and the right-hand side for the current sides, in full (the
// first iteration of a Solve). acc_ = −q − Σ_{fixed j} P_{·j} x_j (for every
// variable) and racc_ = Σ_{fixed j} A_{k j} x_j (every general row) are kept
// for UpdateKkt.
void PrimalDualActiveSetSolver::FillKkt(const model::QpData& qp) {
  const double* pv = qp.P.valuePtr();
  const double* av = qp.A.valuePtr();
  const int n = n_;
  std::fill(K_val_.begin(), K_val_.end(), 0.0);
  for (int j = 0; j < n; ++j) {
    const signed char s = var_side_[j];
    xfix_[j] = s == 0 ? 0.0 : (s < 0 ? lb_[j] : ub_[j]);
    acc_[j] = -qp.q[j];
  }
  // P: masked where a fixed variable is involved; its products with the
  // fixed values move to the right-hand side.
  for (int t = 0; t < num_pc_; ++t) {
    const int p = pc_src_[t];
    const int i = P_inner_[p], j = P_col_[p];
    if (var_side_[i] == 0 && var_side_[j] == 0) {
      K_val_[K_of_P_[p]] = pv[p];
    } else {
      acc_[i] -= pv[p] * xfix_[j];
      acc_[j] -= pv[p] * xfix_[i];
    }
  }
  for (int j = 0; j < n; ++j)
    K_val_[K_diag_[j]] =
        var_side_[j] == 0 ? (P_diag_[j] >= 0 ? pv[P_diag_[j]] : 0.0) : 1.0;
  // General rows: active ones keep their entries on the free variables;
  // inactive ones are −y = 0.
  for (int k = 0; k < mg_; ++k) {
    racc_[k] = 0.0;
    K_val_[K_diag_[n + k]] = row_side_[k] == 0 ? -1.0 : 0.0;
  }
  for (int j = 0; j < n; ++j) {
    const bool j_free = var_side_[j] == 0;
    for (int e = A_outer_[j]; e < A_outer_[j + 1]; ++e) {
      const int pos = K_of_A_[e];
      if (pos < 0) continue;
      const int k = general_of_row_[A_inner_[e]];
      if (j_free) {
        if (row_side_[k] != 0) K_val_[pos] = av[e];
      } else {
        racc_[k] += av[e] * xfix_[j];
      }
    }
  }
  FillRhs(qp);
}

void PrimalDualActiveSetSolver::FillRhs(const model::QpData& qp) {
  const int n = n_;
  for (int j = 0; j < n; ++j) rhs_[j] = var_side_[j] == 0 ? acc_[j] : xfix_[j];
  for (int k = 0; k < mg_; ++k) {
    const int i = row_of_general_[k];
    const signed char s = row_side_[k];
    rhs_[n + k] = s == 0 ? 0.0 : (s < 0 ? qp.l[i] : qp.u[i]) - racc_[k];
  }
}

// The same after UpdateSides, touching only the entries of the variables
// and rows whose sides changed (their P and A entries, from the adjacency
// lists of Setup): O(changes × degree) instead of O(nnz(P) + nnz(A)).
void PrimalDualActiveSetSolver::UpdateKkt(const model::QpData& qp) {
  const double* pv = qp.P.valuePtr();
  const double* av = qp.A.valuePtr();
  const int n = n_;
  for (int c = 0; c < num_changed_vars_; ++c) {
    const int j = changed_vars_[c];
    const signed char s = var_side_[j];
    const double x_old = xfix_[j];
    const double x_new = s == 0 ? 0.0 : (s < 0 ? lb_[j] : ub_[j]);
    xfix_[j] = x_new;
    const double dx = x_new - x_old;
    const bool j_free = s == 0;
    for (int t = var_P_ptr_[j]; t < var_P_ptr_[j + 1]; ++t) {
      const int p = var_P_[t];
      const int i = P_inner_[p] == j ? P_col_[p] : P_inner_[p];  // the other variable
      K_val_[K_of_P_[p]] = j_free && var_side_[i] == 0 ? pv[p] : 0.0;
      acc_[i] -= pv[p] * dx;
    }
    K_val_[K_diag_[j]] = j_free ? (P_diag_[j] >= 0 ? pv[P_diag_[j]] : 0.0) : 1.0;
    for (int e = A_outer_[j]; e < A_outer_[j + 1]; ++e) {
      const int pos = K_of_A_[e];
      if (pos < 0) continue;
      const int k = general_of_row_[A_inner_[e]];
      K_val_[pos] = j_free && row_side_[k] != 0 ? av[e] : 0.0;
      racc_[k] += av[e] * dx;
    }
  }
  for (int c = 0; c < num_changed_rows_; ++c) {
    const int k = changed_rows_[c];
    const bool active = row_side_[k] != 0;
    for (int t = gen_ptr_[k]; t < gen_ptr_[k + 1]; ++t) {
      const int e = gen_e_[t];
      K_val_[K_of_A_[e]] = active && var_side_[A_col_[e]] == 0 ? av[e] : 0.0;
    }
    K_val_[K_diag_[n + k]] = active ? 0.0 : -1.0;
  }
  FillRhs(qp);
}

// One factorisation of the masked K (its nonzeros only: each guess has its
// own, so their elimination tree is grown during the factorisation) and a solve,
// refined against the unregularised K when pivots were replaced.
bool PrimalDualActiveSetSolver::SolveKkt() {
  const int replaced = kkt_.FactorSignedNonzeros(K_val_.data(), K_sign_.data(),
                                                 settings_.pivot_tolerance, settings_.pivot_delta);
  last_replaced_ = replaced;
  if (replaced < 0) return false;
  // Sylvester: the masked K (fixed variables +1, inactive rows −1) has n
  // positive and mg negative pivots iff P_FF is positive definite on the
  // null space of the active rows A_F (of full rank). The factor is that
  // of K + E with E ≥ 0 at replaced variable pivots and E ≤ 0 at replaced
  // row pivots, so a negative direction of P_FF there shows as a variable
  // pivot of the wrong sign, beyond roundoff (not merely tiny: semidefinite
  // P_FF), unless dependent active rows (replaced row pivots) absorb it.
  inertia_wrong_ = kkt_.wrong_sign_pivots(+1) > 0;
  sol_ = rhs_;
  kkt_.Solve(sol_.data());
  if (replaced > 0) {
    const int N = static_cast<int>(sol_.size());
    const double bound = 1e-14 * std::max(1.0, rhs_.lpNorm<Eigen::Infinity>());
    for (int it = 0; it < settings_.refinement_iterations; ++it) {
      res_ = rhs_;  // res = rhs − K sol (K symmetric, upper triangle stored)
      for (int c = 0; c < N; ++c)
        for (int p = K_ptr_[c]; p < K_ptr_[c + 1]; ++p) {
          const double v = K_val_[p];
          if (v == 0.0) continue;
          const int r = K_idx_[p];
          res_[r] -= v * sol_[c];
          if (r != c) res_[c] -= v * sol_[r];
        }
      if (!(res_.lpNorm<Eigen::Infinity>() > bound)) break;
      kkt_.Solve(res_.data());
      sol_ += res_;
    }
  }
  return sol_.allFinite();
}

// x, y_g from the KKT solution (exact bound values and zeros where the
// sides say so), z = −(Px + q + A_gᵀy_g) on the fixed variables, A_g x.
void PrimalDualActiveSetSolver::Multipliers(const model::QpData& qp) {
  const int n = n_;
  for (int j = 0; j < n; ++j) x_[j] = var_side_[j] == 0 ? sol_[j] : xfix_[j];
  for (int k = 0; k < mg_; ++k) yg_[k] = row_side_[k] == 0 ? 0.0 : sol_[n + k];
  {  // P x over the diagonal and the nonzero off-diagonal entries (CompactP)
    const double* pv = qp.P.valuePtr();
    for (int j = 0; j < n; ++j) px_[j] = P_diag_[j] >= 0 ? pv[P_diag_[j]] * x_[j] : 0.0;
    for (int t = 0; t < num_pc_; ++t) {
      const int p = pc_src_[t];
      const int i = P_inner_[p], j = P_col_[p];
      px_[i] += pv[p] * x_[j];
      px_[j] += pv[p] * x_[i];
    }
  }
  const double* av = qp.A.valuePtr();
  agx_.setZero();
  for (int j = 0; j < n; ++j) {
    double s = 0;
    for (int e = A_outer_[j]; e < A_outer_[j + 1]; ++e) {
      const int k = general_of_row_[A_inner_[e]];
      if (k < 0) continue;
      s += av[e] * yg_[k];
      agx_[k] += av[e] * x_[j];
    }
    aty_[j] = s;
    z_[j] = var_side_[j] == 0 ? 0.0 : -(px_[j] + qp.q[j] + s);
  }
}

// The semismooth Newton step on the sides: a side becomes active when its
// bound is violated (by more than 1e-2 eps_abs, so that a point on the
// bound does not toggle), stays active while its multiplier has the right
// sign. Returns whether any side changed.
bool PrimalDualActiveSetSolver::UpdateSides(const model::QpData& qp) {
  const double tol = 1e-2 * settings_.eps_abs;
  bool changed = false;
  changes_ = 0;
  num_changed_vars_ = num_changed_rows_ = 0;
  for (int j = 0; j < n_; ++j) {
    const signed char s = var_side_[j];
    if (s == 2) continue;
    signed char t = 0;
    if (std::isfinite(ub_[j]) && (s == 1 ? z_[j] > 0 : x_[j] > ub_[j] + tol)) t = 1;
    else if (std::isfinite(lb_[j]) && (s == -1 ? z_[j] < 0 : x_[j] < lb_[j] - tol)) t = -1;
    if (t != s) {
      var_side_[j] = t;
      changed = true;
      ++changes_;
      changed_vars_[num_changed_vars_++] = j;
    }
  }
  for (int k = 0; k < mg_; ++k) {
    const signed char s = row_side_[k];
    if (s == 2) continue;
    const int i = row_of_general_[k];
    const bool has_l = !IsInfiniteBound(qp.l[i]), has_u = !IsInfiniteBound(qp.u[i]);
    signed char t = 0;
    if (has_u && (s == 1 ? yg_[k] > 0 : agx_[k] > qp.u[i] + tol)) t = 1;
    else if (has_l && (s == -1 ? yg_[k] < 0 : agx_[k] < qp.l[i] - tol)) t = -1;
    if (t != s) {
      row_side_[k] = t;
      changed = true;
      ++changes_;
      changed_rows_[num_changed_rows_++] = k;
    }
  }
  return changed;
}

// FNV-1a over the sides (cycle detection).
std::uint64_t PrimalDualActiveSetSolver::SidesHash() const {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](signed char c) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  };
  for (signed char c : var_side_) mix(c);
  for (signed char c : row_side_) mix(c);
  return h;
}

// Sides per row of A from duals: sign of y_i where |y_i| > threshold.
void PrimalDualActiveSetSolver::SidesFromDuals(const Eigen::VectorXd& y, double threshold,
                                               std::vector<signed char>* side) const {
  for (int i = 0; i < m_; ++i) (*side)[i] = y[i] > threshold ? 1 : (y[i] < -threshold ? -1 : 0);
}

// x and y in the layer's layout (a fixed variable's multiplier on the row
// giving its active bound, divided by the row's coefficient), objective and
// residuals on the original data.
void PrimalDualActiveSetSolver::WriteResult(const model::QpData& qp, QpResult* result) {
  const double* av = qp.A.valuePtr();
  result->x = x_;
  y_full_.setZero();
  for (int k = 0; k < mg_; ++k) y_full_[row_of_general_[k]] = yg_[k];
  for (int j = 0; j < n_; ++j) {
    const signed char s = var_side_[j];
    if (s == 0 || z_[j] == 0.0) continue;
    const int row = s == 1 ? ub_row_[j] : (s == -1 ? lb_row_[j] : (z_[j] > 0 ? ub_row_[j]
                                                                                 : lb_row_[j]));
    if (row >= 0) y_full_[row] = z_[j] / av[row_entry_[row]];
  }
  result->y = y_full_;
  // Px is Multipliers' (same x); Ax and Aᵀy are cheap (A is short).
  SparseProduct(qp.A, av, x_.data(), ax_.data());
  SparseTransposeProduct(qp.A, av, y_full_.data(), aty_r_.data());
  ResidualScales scales;
  result->residuals = ResidualsFromProducts(qp, result->x, result->y, ax_, px_, aty_r_, &scales);
  result->objective = ObjectiveFromProduct(qp, result->x, px_);
}

SolveStatus PrimalDualActiveSetSolver::Fallback(const model::QpData& qp, QpResult* result,
                                                const char* detail, double remaining_s) {
  fell_back_ = true;
  ++fallbacks_;
  if (!fallback_) fallback_ = std::make_unique<SparseIpmSolver>();
  SparseIpmSettings s;
  s.eps_abs = settings_.eps_abs;
  s.time_limit_s = remaining_s;
  s.verbose = settings_.verbose > 1 ? 1 : 0;
  fallback_->set_settings(s);
  if (!fallback_setup_) {
    fallback_->Setup(qp);
    fallback_setup_ = true;
  }
  const int pdas_iterations = result->iterations;
  const SolveStatus status = fallback_->Solve(qp, result);
  result->iterations += pdas_iterations;
  result->detail = detail;
  if (settings_.verbose > 0) std::printf("pdas: %s (%s)\n", detail, model::ToString(status));
  if (model::IsSuccess(status)) {
    SidesFromDuals(result->y, 1e-7 * std::max(1.0, result->y.lpNorm<Eigen::Infinity>()),
                   &final_side_);
    start_ = kStartLast;
  } else {
    start_ = kStartCold;
  }
  return status;
}

void PrimalDualActiveSetSolver::SetWarmStartFromDuals(const Eigen::VectorXd& y) {
  if (!is_setup() || y.size() != m_)
    throw std::invalid_argument(
        "PrimalDualActiveSetSolver::SetWarmStartFromDuals: needs m duals after Setup");
  // Interior-point duals are never exactly zero: tiny ones count as inactive.
  SidesFromDuals(y, 1e-9 * std::max(1.0, y.lpNorm<Eigen::Infinity>()), &start_side_);
  start_ = kStartGiven;
}

void PrimalDualActiveSetSolver::SetWarmStartShift(const std::vector<int>& row_from,
                                                  const std::vector<int>& column_from) {
  if (!is_setup() || static_cast<int>(row_from.size()) != m_ ||
      static_cast<int>(column_from.size()) != n_)
    throw std::invalid_argument(
        "PrimalDualActiveSetSolver::SetWarmStartShift: row_from needs m entries, column_from n");
  for (int r : row_from)
    if (r < -1 || r >= m_)
      throw std::invalid_argument(
          "PrimalDualActiveSetSolver::SetWarmStartShift: row_from entries must be -1 or in [0, "
          "m)");
  for (int c : column_from)
    if (c < -1 || c >= n_)
      throw std::invalid_argument(
          "PrimalDualActiveSetSolver::SetWarmStartShift: column_from entries must be -1 or in "
          "[0, n)");
  if (start_ == kStartCold) return;  // nothing solved yet on this structure
  const std::vector<signed char>& from = start_ == kStartGiven ? start_side_ : final_side_;
  for (int i = 0; i < m_; ++i) shift_tmp_[i] = row_from[i] >= 0 ? from[row_from[i]] : 0;
  std::swap(start_side_, shift_tmp_);
  start_ = kStartGiven;
}

SolveStatus PrimalDualActiveSetSolver::Solve(const model::QpData& qp, QpResult* result) {
  const auto start = Clock::now();
  if (!is_setup()) throw std::invalid_argument("PrimalDualActiveSetSolver::Solve: call Setup first");
  if (!PatternMatches(qp))
    throw std::invalid_argument(
        "PrimalDualActiveSetSolver::Solve: the QP's dimensions or sparsity pattern differ from "
        "Setup's");
  fell_back_ = false;
  result->iterations = 0;
  result->message.clear();
  result->x.resize(n_);
  result->y.resize(m_);
  auto finish = [&](SolveStatus status, const char* detail) {
    result->status = status;
    result->detail = detail;
    result->solve_s = Seconds(start);
    return status;
  };
  const double time_limit = settings_.time_limit_s;
  auto remaining = [&]() { return time_limit > 0 ? std::max(1e-9, time_limit - Seconds(start)) : 0.0; };

  if (!CheckQpValues(qp, result)) {
    result->x.setZero();
    result->y.setZero();
    return finish(result->status, result->detail);
  }
  if (!CheckConvexity(qp, result, /*forced=*/false)) {
    result->x.setZero();
    result->y.setZero();
    return finish(result->status, result->detail);
  }
  const bool consistent = MergeBounds(qp);
  if (!consistent) {
    const SolveStatus s = Fallback(qp, result, kFallbackBounds, remaining());
    return finish(s, kFallbackBounds);
  }
  InitialSides(qp);
  CompactP(qp);
  if (static_cast<int>(history_.size()) < settings_.max_iter + 1)
    history_.assign(settings_.max_iter + 1, 0);  // only after a settings change

  const char* failure = kFallbackIter;
  bool converged = false;
  for (int it = 0; it < settings_.max_iter; ++it) {
    history_[it] = SidesHash();
    if (it == 0)
      FillKkt(qp);
    else
      UpdateKkt(qp);
    if (!SolveKkt()) {
      failure = kFallbackNonFinite;
      break;
    }
    ++result->iterations;
    if (inertia_wrong_ && settings_.check_convexity != 0 &&
        !CheckConvexity(qp, result, /*forced=*/true)) {
      result->x.setZero();
      result->y.setZero();
      return finish(result->status, result->detail);
    }
    Multipliers(qp);
    const bool changed = UpdateSides(qp);
    if (settings_.verbose > 0)
      std::printf("pdas it %2d: %d side changes, %d pivots replaced (%d variable ones negative)\n",
                  it, changes_, last_replaced_, kkt_.wrong_sign_pivots(+1));
    if (!changed) {
      converged = true;
      break;
    }
    const std::uint64_t h = SidesHash();
    bool repeated = false;
    for (int t = 0; t <= it && !repeated; ++t) repeated = history_[t] == h;
    if (repeated) {
      failure = kFallbackCycle;
      break;
    }
    if (time_limit > 0 && Seconds(start) > time_limit) {
      WriteResult(qp, result);
      return finish(SolveStatus::kTimeLimit, "pdas: time limit reached");
    }
  }
  if (converged) {
    WriteResult(qp, result);
    const model::QpResiduals& r = result->residuals;
    const double eps = settings_.eps_abs;
    if (settings_.verbose > 0)
      std::printf("pdas: repeated set, residuals primal %.2e dual %.2e gap %.2e\n", r.primal,
                  r.dual, r.gap);
    if (r.primal <= eps && r.dual <= eps && r.gap <= eps) {
      SidesFromDuals(result->y, 0.0, &final_side_);
      start_ = settings_.warm_start ? kStartLast : kStartCold;
      return finish(SolveStatus::kSolved, kConverged);
    }
    failure = kFallbackResiduals;
  }
  const SolveStatus s = Fallback(qp, result, failure, remaining());
  if (!settings_.warm_start) start_ = kStartCold;
  return finish(s, failure);
}

}  // namespace steplab::qp
