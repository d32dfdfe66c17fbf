#include "qp/sparse_ipm_solver.h"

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

constexpr double kMinScaling = 1e-4, kMaxScaling = 1e4;
constexpr double kStepFraction = 0.99;
// Primal residual (scaled data) below which an active side may take its
// slack step from complementarity (see NewtonDirection).
constexpr double kResidualFloor = 1e-8;
// Polish is tried once the residuals are within this factor of the tolerances.
constexpr double kPolishMerit = 1e8;
// Initial slacks at least kS0, multipliers kZ0 (scaled data; a smaller μ0
// than s = z = 1: ~10 % fewer iterations on IS-MPC, 3 more Maros–Meszaros
// problems solved within 10 s).
constexpr double kS0 = 1.0, kZ0 = 0.1;

// The corrector's complementarity target is at least this times the largest
// residual (scaled data).
constexpr double kCentringPerResidual = 1e-3;
// Share of an inequality row's W⁻¹ = s/z that its dual regularisation may
// reach (see SparseIpmSolver::RowRegularisation).
constexpr double kRowRegularisationShare = 1e-2;

double Seconds(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double ClipNorm(double v) {
  if (v < kMinScaling) return 1.0;
  return std::min(v, kMaxScaling);
}

}  // namespace

void SparseIpmSolver::Setup(const model::QpData& qp) {
  model::ValidateQpData(qp, "SparseIpmSolver::Setup");
  if (!qp.P.isCompressed() || !qp.A.isCompressed())
    throw std::invalid_argument("SparseIpmSolver::Setup: P and A must be compressed (makeCompressed)");
  const int n = qp.n(), m = qp.m(), N = n + m;
  n_ = n;
  m_ = m;
  P_outer_.assign(qp.P.outerIndexPtr(), qp.P.outerIndexPtr() + n + 1);
  P_inner_.assign(qp.P.innerIndexPtr(), qp.P.innerIndexPtr() + qp.P.nonZeros());
  A_outer_.assign(qp.A.outerIndexPtr(), qp.A.outerIndexPtr() + n + 1);
  A_inner_.assign(qp.A.innerIndexPtr(), qp.A.innerIndexPtr() + qp.A.nonZeros());
  Aw_ = qp.A;

  // Which rows stay in the KKT system: by the row types of `qp` and the
  // number of entries (see the header). Free rows with many entries stay
  // too (masked), so that they may become constrained later.
  const int nnzP = static_cast<int>(P_inner_.size()), nnzA = static_cast<int>(A_inner_.size());
  std::vector<int> row_ptr(m + 1, 0);
  for (int k = 0; k < nnzA; ++k) ++row_ptr[A_inner_[k] + 1];
  for (int i = 0; i < m; ++i) row_ptr[i + 1] += row_ptr[i];
  eliminated_.assign(m, 0);
  kept_rows_.clear();
  const int max_entries = settings_.eliminate_max_row_entries;
  for (int i = 0; i < m; ++i) {
    const int entries = row_ptr[i + 1] - row_ptr[i];
    const bool equal = !IsInfiniteBound(qp.l[i]) && qp.l[i] == qp.u[i];
    if (max_entries > 0 && entries <= max_entries && (!equal || entries <= 1))
      eliminated_[i] = 1;
    else
      kept_rows_.push_back(i);
  }
  const int mk = static_cast<int>(kept_rows_.size()), Nr = n + mk;
  // Eliminated rows, row-wise (columns ascending).
  E_ptr_.assign(m + 1, 0);
  for (int k = 0; k < nnzA; ++k)
    if (eliminated_[A_inner_[k]]) ++E_ptr_[A_inner_[k] + 1];
  for (int i = 0; i < m; ++i) E_ptr_[i + 1] += E_ptr_[i];
  E_col_.assign(E_ptr_[m], 0);
  E_val_.assign(E_ptr_[m], 0);
  {
    std::vector<int> next(E_ptr_.begin(), E_ptr_.end() - 1);
    for (int j = 0; j < n; ++j)
      for (int k = A_outer_[j]; k < A_outer_[j + 1]; ++k) {
        const int i = A_inner_[k];
        if (!eliminated_[i]) continue;
        E_col_[next[i]] = j;
        E_val_[next[i]++] = k;
      }
  }
  // Columns j < n: P(:, j), the diagonal and the entries (a, j), a ≤ j, of
  // A_EᵀA_E; column n + r: kept row r of A and the diagonal.
  std::vector<std::vector<int>> columns(n);
  for (int j = 0; j < n; ++j) {
    columns[j].push_back(j);
    for (int k = P_outer_[j]; k < P_outer_[j + 1]; ++k) columns[j].push_back(P_inner_[k]);
  }
  for (int i = 0; i < m; ++i)
    for (int p = E_ptr_[i]; p < E_ptr_[i + 1]; ++p)
      for (int q = p; q < E_ptr_[i + 1]; ++q) columns[E_col_[q]].push_back(E_col_[p]);
  K_ptr_.assign(Nr + 1, 0);
  K_idx_.clear();
  for (int j = 0; j < n; ++j) {
    std::vector<int>& c = columns[j];
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    K_idx_.insert(K_idx_.end(), c.begin(), c.end());
    K_ptr_[j + 1] = static_cast<int>(K_idx_.size());
  }
  auto position = [&](int i, int j) {  // of entry (i, j), i ≤ j < n
    return static_cast<int>(std::lower_bound(K_idx_.begin() + K_ptr_[j],
                                             K_idx_.begin() + K_ptr_[j + 1], i) -
                            K_idx_.begin());
  };
  K_diag_.assign(n + m, -1);
  K_of_P_.assign(nnzP, 0);
  K_of_A_.assign(nnzA, -1);
  for (int j = 0; j < n; ++j) {
    K_diag_[j] = position(j, j);
    for (int k = P_outer_[j]; k < P_outer_[j + 1]; ++k) K_of_P_[k] = position(P_inner_[k], j);
  }
  E_pair_ptr_.assign(m + 1, 0);
  E_pair_pos_.clear();
  for (int i = 0; i < m; ++i) {
    for (int p = E_ptr_[i]; p < E_ptr_[i + 1]; ++p)
      for (int q = p; q < E_ptr_[i + 1]; ++q) E_pair_pos_.push_back(position(E_col_[p], E_col_[q]));
    E_pair_ptr_[i + 1] = static_cast<int>(E_pair_pos_.size());
  }
  // Kept rows: row-wise entries of A, then the diagonal.
  std::vector<int> slot(m, -1);
  for (int r = 0; r < mk; ++r) slot[kept_rows_[r]] = r;
  const int base = static_cast<int>(K_idx_.size());
  std::vector<int> next(mk);
  int offset = base;
  for (int r = 0; r < mk; ++r) {
    const int i = kept_rows_[r];
    next[r] = offset;
    offset += row_ptr[i + 1] - row_ptr[i] + 1;
    K_ptr_[n + r + 1] = offset;
  }
  K_idx_.resize(offset);
  for (int j = 0; j < n; ++j)
    for (int k = A_outer_[j]; k < A_outer_[j + 1]; ++k) {
      const int r = slot[A_inner_[k]];
      if (r < 0) continue;
      K_of_A_[k] = next[r];
      K_idx_[next[r]++] = j;
    }
  for (int r = 0; r < mk; ++r) {
    K_diag_[n + kept_rows_[r]] = next[r];
    K_idx_[next[r]] = n + r;
  }
  K_val_.assign(K_idx_.size(), 0.0);
  // The entries of K that are nonzero for `qp`'s values (free rows count as
  // zero), for the ordering: a controller's pattern holds many exact zeros.
  std::vector<unsigned char> likely_nonzero(K_idx_.size(), 0);
  {
    const double* pv = qp.P.valuePtr();
    const double* av = qp.A.valuePtr();
    auto on = [&](int k) {
      const int i = A_inner_[k];
      return av[k] != 0.0 && !(IsInfiniteBound(qp.l[i]) && IsInfiniteBound(qp.u[i]));
    };
    for (int k = 0; k < nnzP; ++k)
      if (pv[k] != 0.0) likely_nonzero[K_of_P_[k]] = 1;
    for (int k = 0; k < nnzA; ++k)
      if (K_of_A_[k] >= 0 && on(k)) likely_nonzero[K_of_A_[k]] = 1;
    for (int i = 0; i < m; ++i) {
      int t = E_pair_ptr_[i];
      for (int p = E_ptr_[i]; p < E_ptr_[i + 1]; ++p)
        for (int q = p; q < E_ptr_[i + 1]; ++q, ++t)
          if (on(E_val_[p]) && on(E_val_[q])) likely_nonzero[E_pair_pos_[t]] = 1;
    }
  }
  kkt_.Analyze(Nr, K_ptr_, K_idx_, &likely_nonzero);
  kkt_sign_.assign(Nr, -1);
  std::fill(kkt_sign_.begin(), kkt_sign_.begin() + n, 1);
  red_.setZero(Nr);
  w_elim_.setZero(m);
  Ac_ptr_.assign(n + 1, 0);
  Ac_idx_.assign(nnzA, 0);
  Ac_src_.assign(nnzA, 0);
  Ac_val_.assign(nnzA, 0.0);
  Ec_ptr_.assign(m + 1, 0);
  Ec_col_.assign(E_ptr_[m], 0);
  Ec_val_.assign(E_ptr_[m], 0.0);
  Ac_ = CscView{m, n, Ac_ptr_.data(), Ac_idx_.data(), Ac_val_.data()};

  // P + ρ_c I for the convexity check.
  C_ptr_.assign(n + 1, 0);
  C_idx_.clear();
  C_of_P_.assign(nnzP, 0);
  C_diag_.assign(n, -1);
  for (int j = 0; j < n; ++j) {
    for (int k = P_outer_[j]; k < P_outer_[j + 1]; ++k) {
      const int i = P_inner_[k];
      if (i == j && C_diag_[j] >= 0) {
        C_of_P_[k] = C_diag_[j];
        continue;
      }
      C_of_P_[k] = static_cast<int>(C_idx_.size());
      if (i == j) C_diag_[j] = C_of_P_[k];
      C_idx_.push_back(i);
    }
    if (C_diag_[j] < 0) {
      C_diag_[j] = static_cast<int>(C_idx_.size());
      C_idx_.push_back(j);
    }
    C_ptr_[j + 1] = static_cast<int>(C_idx_.size());
  }
  C_val_.assign(C_idx_.size(), 0.0);
  if (nnzP > 0) psd_.Analyze(n, C_ptr_, C_idx_);
  psd_sign_.assign(n, 1);
  Pc_ptr_.assign(n + 1, 0);
  for (std::vector<int>* v : {&Pc_idx_, &Pc_src_, &Kpc_pos_, &Cpc_pos_}) v->assign(nnzP, 0);
  Pc_val_.assign(nnzP, 0.0);
  num_pc_ = -1;

  for (Eigen::VectorXd* v : {&D_, &col_norm_, &col_norm_p_, &col_norm_a_, &qs_, &x_, &dx_, &px_, &aty_, &rd_, &xu_, &pxu_,
                             &atyu_, &best_x_})
    v->setZero(n);
  for (Eigen::VectorXd* v : {&wref_, &E_, &row_norm_, &row_norm_a_, &ls_, &us_, &row_on_, &y_, &sl_, &zl_, &su_, &zu_,
                             &dy_, &dsl_, &dzl_, &dsu_, &dzu_, &ax_, &adx_, &rl_, &ru_, &w_,
                             &kdiag_true_, &rcl_, &rcu_, &yu_, &axu_, &best_y_, &tmp_m_})
    v->setZero(m);
  for (Eigen::VectorXd* v : {&rhs_, &sol_, &res_, &corr_, &kv_}) v->setZero(N);
  type_.assign(m, kFree);
  con_rows_.assign(m, 0);
  elim_rows_.assign(m, 0);
  elim_free_rows_.assign(m, 0);
  Kac_pos_.assign(nnzA, 0);
  Kac_src_.assign(nnzA, 0);
  active_.assign(m, 0);
  pol_side_.assign(m, 0);
  pol_y_.setZero(m);
}

bool SparseIpmSolver::PatternMatches(const model::QpData& qp) const {
  return SamePattern(qp, n_, m_, P_outer_, P_inner_, A_outer_, A_inner_);
}

// The compact copy of P's nonzeros with qp's values. Along a controller's
// run the nonzeros stay where they were: one pass over P compares them with
// the copy while copying the values; the copy is rebuilt when they moved.
void SparseIpmSolver::CompactP(const model::QpData& qp) {
  const double* p_in = qp.P.valuePtr();
  const int nnzP = static_cast<int>(P_inner_.size());
  if (num_pc_ >= 0) {
    int c = 0;
    bool same = true;
    for (int k = 0; k < nnzP; ++k) {
      if (p_in[k] == 0.0) continue;
      if (c == num_pc_ || Pc_src_[c] != k) {
        same = false;
        break;
      }
      Pc_val_[c++] = p_in[k];
    }
    if (same && c == num_pc_) return;
  }
  int c = 0;
  for (int j = 0; j < n_; ++j) {
    Pc_ptr_[j] = c;
    for (int k = P_outer_[j]; k < P_outer_[j + 1]; ++k) {
      if (p_in[k] == 0.0) continue;
      Pc_idx_[c] = P_inner_[k];
      Pc_src_[c] = k;
      Kpc_pos_[c] = K_of_P_[k];
      Cpc_pos_[c] = C_of_P_[k];
      Pc_val_[c++] = p_in[k];
    }
  }
  Pc_ptr_[n_] = c;
  num_pc_ = c;
}

// out = P̄ x, P̄ symmetric given by the compact copy of its upper triangle
// (the sums of qp_kernels' SymmetricUpperProduct without the zero terms).
void SparseIpmSolver::ProductP(const double* x, double* out) const {
  const int* ptr = Pc_ptr_.data();
  const int* idx = Pc_idx_.data();
  const double* val = Pc_val_.data();
  // out[j] gets column j's terms first (in a register: the other columns'
  // entries in it come later), then the later columns' (i = j) terms.
  for (int j = 0; j < n_; ++j) {
    const double xj = x[j];
    double oj = 0.0;
    for (int k = ptr[j]; k < ptr[j + 1]; ++k) {
      const int i = idx[k];
      if (i == j) {
        oj += val[k] * xj;
      } else {
        out[i] += val[k] * xj;
        oj += val[k] * x[i];
      }
    }
    out[j] = oj;
  }
}

// Row types; Ac_ = the nonzeros of A in rows that are not free (exact
// zeros and free rows cost nothing from here on); Ruiz equilibration of P
// and Ac_; the scaled values back into Aw_ (zero elsewhere), the eliminated
// rows row-wise (Ec_), the scaled bounds.
void SparseIpmSolver::Scale(const model::QpData& qp) {
  const int n = n_, m = m_;
  num_pairs_ = 0;
  for (int i = 0; i < m; ++i) {
    const bool lo = !IsInfiniteBound(qp.l[i]), up = !IsInfiniteBound(qp.u[i]);
    if (lo && up && qp.l[i] == qp.u[i]) {
      type_[i] = kEqual;
    } else if (lo && up) {
      type_[i] = kBoth;
      num_pairs_ += 2;
    } else if (lo) {
      type_[i] = kLower;
      ++num_pairs_;
    } else if (up) {
      type_[i] = kUpper;
      ++num_pairs_;
    } else {
      type_[i] = kFree;
    }
    row_on_[i] = type_[i] == kFree ? 0.0 : 1.0;
  }
  // The rows the iterations visit (free rows keep zero slacks, multipliers
  // and directions) and the eliminated ones by kind.
  num_con_ = num_elim_ = num_elim_free_ = 0;
  for (int i = 0; i < m; ++i) {
    if (type_[i] != kFree) {
      con_rows_[num_con_++] = i;
      if (eliminated_[i]) elim_rows_[num_elim_++] = i;
      continue;
    }
    if (eliminated_[i]) elim_free_rows_[num_elim_free_++] = i;
    w_elim_[i] = 0;
    res_[n + i] = 0.0;  // SolveKkt's refinement leaves free rows out
    for (Eigen::VectorXd* v : {&y_, &sl_, &zl_, &su_, &zu_, &dy_, &dsl_, &dzl_, &dsu_, &dzu_,
                               &rl_, &ru_, &w_, &rcl_, &rcu_})
      (*v)[i] = 0.0;
    kdiag_true_[i] = -1.0;
  }
  CompactP(qp);
  double* pv = Pc_val_.data();
  const int* p_ptr = Pc_ptr_.data();
  const int* p_idx = Pc_idx_.data();
  const double* a_in = qp.A.valuePtr();
  int c = 0;
  for (int j = 0; j < n; ++j) {
    Ac_ptr_[j] = c;
    for (int k = A_outer_[j]; k < A_outer_[j + 1]; ++k) {
      const int i = A_inner_[k];
      if (a_in[k] == 0.0 || type_[i] == kFree) continue;
      Ac_idx_[c] = i;
      Ac_src_[c] = k;
      Ac_val_[c++] = a_in[k];
    }
  }
  Ac_ptr_[n] = c;
  num_kac_ = 0;
  for (int k = 0; k < c; ++k) {
    const int pos = K_of_A_[Ac_src_[k]];
    if (pos < 0) continue;
    Kac_pos_[num_kac_] = pos;
    Kac_src_[num_kac_++] = k;
  }
  double* av = Ac_val_.data();
  // Ruiz equilibration of [P Aᵀ; A 0]: D, E divided by the square roots of
  // the column / row ∞-norms, repeated. Each pass over the entries scales
  // them by the last factors and measures the norms for the next (P's part
  // of the column norms apart: the cost scaling needs it); the maxima are
  // kept in registers where no other entry can write them.
  D_.setOnes();
  E_.setOnes();
  const int* a_ptr = Ac_ptr_.data();
  const int* a_idx = Ac_idx_.data();
  double* cp = col_norm_p_.data();  // of P's entries
  double* ca = col_norm_a_.data();  // of A's entries
  double* rn = row_norm_a_.data();
  double* fc = col_norm_.data();    // factors of the columns, rows
  double* fr = row_norm_.data();
  auto pass = [&](bool scale) {
    col_norm_a_.setZero();
    row_norm_a_.setZero();
    for (int j = 0; j < n; ++j) {
      const double fj = scale ? fc[j] : 1.0;
      double cpj = 0.0;  // no other column writes cp[j] before column j ends
      for (int k = p_ptr[j]; k < p_ptr[j + 1]; ++k) {
        const int i = p_idx[k];
        if (scale) pv[k] *= fc[i] * fj;
        const double a = std::abs(pv[k]);
        cpj = std::max(cpj, a);
        if (i != j) cp[i] = std::max(cp[i], a);
      }
      cp[j] = cpj;
      double caj = 0.0;
      for (int k = a_ptr[j]; k < a_ptr[j + 1]; ++k) {
        const int i = a_idx[k];
        if (scale) av[k] *= fr[i] * fj;
        const double a = std::abs(av[k]);
        caj = std::max(caj, a);
        rn[i] = std::max(rn[i], a);
      }
      ca[j] = caj;
    }
  };
  if (settings_.scaling_iterations > 0) pass(false);
  for (int it = 0; it < settings_.scaling_iterations; ++it) {
    // 1/√ClipNorm, in packets (square root and division are exact-rounded
    // either way); a free row has no entries in Ac_: factor 1, E = 1.
    for (int j = 0; j < n; ++j) fc[j] = ClipNorm(std::max(cp[j], ca[j]));
    for (int i = 0; i < m; ++i) fr[i] = ClipNorm(rn[i]);
    col_norm_.array() = col_norm_.array().sqrt().inverse();
    row_norm_.array() = row_norm_.array().sqrt().inverse();
    pass(true);
    D_.array() *= col_norm_.array();
    for (int c = 0; c < num_con_; ++c) E_[con_rows_[c]] *= fr[con_rows_[c]];
  }
  // Cost scaling: 1 / max(mean column norm of P, ‖Dq‖∞).
  cost_scale_ = 1.0;
  if (settings_.scaling_iterations > 0) {
    double qmax = 0.0;
    for (int j = 0; j < n; ++j) qmax = std::max(qmax, std::abs(D_[j] * qp.q[j]));
    const double s = std::max(col_norm_p_.mean(), qmax);
    cost_scale_ = 1.0 / ClipNorm(s);
  }
  for (int k = 0; k < num_pc_; ++k) pv[k] *= cost_scale_;
  qs_ = cost_scale_ * D_.cwiseProduct(qp.q);

  double* aw = Aw_.valuePtr();
  std::fill(aw, aw + A_inner_.size(), 0.0);
  for (int k = 0; k < c; ++k) aw[Ac_src_[k]] = av[k];
  c = 0;
  for (int i = 0; i < m; ++i) {
    Ec_ptr_[i] = c;
    for (int p = E_ptr_[i]; p < E_ptr_[i + 1]; ++p) {
      if (aw[E_val_[p]] == 0.0) continue;
      Ec_col_[c] = E_col_[p];
      Ec_val_[c++] = aw[E_val_[p]];
    }
  }
  Ec_ptr_[m] = c;
  for (int i = 0; i < m; ++i) {
    ls_[i] = !IsInfiniteBound(qp.l[i]) ? E_[i] * qp.l[i] : 0.0;
    us_[i] = !IsInfiniteBound(qp.u[i]) ? E_[i] * qp.u[i] : 0.0;
  }
}

bool SparseIpmSolver::CheckConvexity(QpResult* result) {
  if (P_inner_.empty()) return true;
  const double* pv = Pc_val_.data();
  double diag_max = 1e-300;
  for (int j = 0; j < n_; ++j)
    for (int k = Pc_ptr_[j]; k < Pc_ptr_[j + 1]; ++k)
      if (Pc_idx_[k] == j) diag_max = std::max(diag_max, std::abs(pv[k]));
  const double rho = 1e-7 * std::max(diag_max, 1e-8);
  std::fill(C_val_.begin(), C_val_.end(), 0.0);
  for (int k = 0; k < num_pc_; ++k) C_val_[Cpc_pos_[k]] += pv[k];
  for (int j = 0; j < n_; ++j) C_val_[C_diag_[j]] += rho;
  // First over the nonzeros only (P's stored zeros cost nothing: pivots
  // d ≤ 0 count as replaced); a failure is confirmed, and located, by the
  // factorisation of the whole pattern.
  psd_.AnalyzeNonzeros(C_val_.data());
  if (psd_.FactorSigned(C_val_.data(), psd_sign_.data(), std::numeric_limits<double>::denorm_min(),
                        -1.0) == 0)
    return true;
  bool ok = psd_.Factor(C_val_.data());
  int bad = -1;
  for (int j = 0; ok && j < n_; ++j)
    if (!(psd_.Pivot(j) > 0)) {
      ok = false;
      bad = j;
    }
  if (ok) return true;
  std::ostringstream s;
  s << "P is not positive semidefinite: the LDL' factorisation of P + rho*I (scaled data, rho = "
    << rho << ") has a non-positive pivot";
  if (bad >= 0) s << " at variable " << bad;
  s << "; the sparse solver accepts convex QPs only";
  result->status = SolveStatus::kInvalidProblem;
  result->detail = "non-convex P";
  result->message = s.str();
  return false;
}

// K's values for this iterate; with `magnitudes`, a matrix that is nonzero
// wherever any iterate's K of this Solve may be (|values|, W = 1), for
// SparseLdl::AnalyzeNonzeros.
void SparseIpmSolver::FillKkt(double reg, bool magnitudes) {
  const double* pv = Pc_val_.data();
  const double* av = Aw_.valuePtr();
  auto v = [magnitudes](double a) { return magnitudes ? std::abs(a) : a; };
  std::fill(K_val_.begin(), K_val_.end(), 0.0);
  for (int k = 0; k < num_pc_; ++k) K_val_[Kpc_pos_[k]] += v(pv[k]);
  for (int t = 0; t < num_kac_; ++t) {  // kept rows' nonzeros
    const int c = Kac_src_[t];
    K_val_[Kac_pos_[t]] += v(Ac_val_[c]) * row_on_[Ac_idx_[c]];
  }
  for (int j = 0; j < n_; ++j) K_val_[K_diag_[j]] += reg;
  for (const int i : kept_rows_)
    K_val_[K_diag_[n_ + i]] += magnitudes ? 1.0 : kdiag_true_[i] - RowRegularisation(reg, i);
  for (int e = 0; e < num_elim_; ++e) {  // eliminated free rows: W̃ = 0 (Scale)
    const int i = elim_rows_[e];
    // W̃ = 1 / (W⁻¹ + δ); the pairs a_p a_q of the row into the (1,1) block.
    const double w =
        magnitudes ? row_on_[i] : row_on_[i] / (RowRegularisation(reg, i) - kdiag_true_[i]);
    w_elim_[i] = w;
    if (w == 0) continue;
    const int end = E_ptr_[i + 1];
    int t = E_pair_ptr_[i];
    for (int p = E_ptr_[i]; p < end; t += end - p, ++p) {
      const double wa = w * v(av[E_val_[p]]);
      if (wa == 0) continue;  // explicit zeros (patterns shared across ticks)
      for (int q = p; q < end; ++q) K_val_[E_pair_pos_[t + q - p]] += wa * v(av[E_val_[q]]);
    }
  }
}

// δ of row i: `reg` for equalities (W⁻¹ = 0), at most a small share of W⁻¹
// for inequalities, which are quasi-definite without it. A δ far above s/z
// (a strongly active row near the end) would change the row's equation
// a Δx − (s/z + δ) Δy = r by δ Δy, more than iterative refinement recovers:
// the primal residual then stalls while s → 0 (Maros–Meszaros LISWET, YAO).
double SparseIpmSolver::RowRegularisation(double reg, int i) const {
  const double w_inv = -kdiag_true_[i];
  return w_inv > 0 ? std::min(reg, kRowRegularisationShare * w_inv) : reg;
}

bool SparseIpmSolver::FactorKkt(double reg) {
  FillKkt(reg, false);
  const int replaced = kkt_.FactorSigned(K_val_.data(), kkt_sign_.data(), 1e-13, 1e-7);
  if (replaced < 0) return false;
  reg_used_ = reg;
  return true;
}

// rhs, sol in the full layout (x, then every row of A).
void SparseIpmSolver::SolveReduced(const double* rhs, double* sol) {
  const int n = n_;
  for (int j = 0; j < n; ++j) red_[j] = rhs[j];
  for (int e = 0; e < num_elim_; ++e) {
    const int i = elim_rows_[e];
    const double t = w_elim_[i] * rhs[n + i];
    if (t == 0) continue;
    for (int p = Ec_ptr_[i]; p < Ec_ptr_[i + 1]; ++p) red_[Ec_col_[p]] += Ec_val_[p] * t;
  }
  const int mk = static_cast<int>(kept_rows_.size());
  for (int r = 0; r < mk; ++r) red_[n + r] = rhs[n + kept_rows_[r]];
  kkt_.Solve(red_.data());
  for (int j = 0; j < n; ++j) sol[j] = red_[j];
  for (int e = 0; e < num_elim_free_; ++e) {  // free: −Δy = rhs
    const int i = elim_free_rows_[e];
    sol[n + i] = -rhs[n + i];
  }
  for (int e = 0; e < num_elim_; ++e) {
    const int i = elim_rows_[e];
    if (w_elim_[i] == 0) {  // masked (Polish): −Δy = rhs
      sol[n + i] = -rhs[n + i];
      continue;
    }
    double ax = 0;
    for (int p = Ec_ptr_[i]; p < Ec_ptr_[i + 1]; ++p) ax += Ec_val_[p] * red_[Ec_col_[p]];
    sol[n + i] = w_elim_[i] * (ax - rhs[n + i]);
  }
  for (int r = 0; r < mk; ++r) sol[n + kept_rows_[r]] = red_[n + r];
}

void SparseIpmSolver::SolveKkt(const double* rhs, double* sol, bool refine) {
  SolveReduced(rhs, sol);
  if (!refine) return;
  // Residual norm with row n + i divided by max(1, |K_ii|): rows of inactive
  // constraints (huge s/z) must not hide the error in the other rows. Free
  // rows are left out: their right-hand side, solution and residual stay 0
  // (Scale zeroes the residual; their rows of K are decoupled).
  const int* con = con_rows_.data();
  double* weight = wref_.data();
  for (int c = 0; c < num_con_; ++c) weight[con[c]] = 1.0 / std::max(1.0, -kdiag_true_[con[c]]);
  double rhs_norm = 0;
  for (int j = 0; j < n_; ++j) rhs_norm = std::max(rhs_norm, std::abs(rhs[j]));
  for (int c = 0; c < num_con_; ++c)
    rhs_norm = std::max(rhs_norm, std::abs(rhs[n_ + con[c]]) * weight[con[c]]);
  double last = std::numeric_limits<double>::infinity();
  for (int it = 0; it < settings_.refinement_iterations; ++it) {
    // kv = K_true sol.
    // (free rows have no entries in Ac_)
    ProductP(sol, kv_.data());
    if (masked_) {  // Polish: rows with row_on_ = 0 are left out
      for (int i = 0; i < m_; ++i) pol_y_[i] = row_on_[i] * sol[n_ + i];
      CscProducts(Ac_, sol, pol_y_.data(), tmp_m_.data(), res_.data());
      for (int i = 0; i < m_; ++i) tmp_m_[i] *= row_on_[i];
    } else {
      CscProducts(Ac_, sol, sol + n_, tmp_m_.data(), res_.data());
    }
    double norm = 0;
    for (int j = 0; j < n_; ++j) {
      res_[j] = rhs[j] - (kv_[j] + res_[j]);
      norm = std::max(norm, std::abs(res_[j]));
    }
    for (int c = 0; c < num_con_; ++c) {
      const int i = con[c], k = n_ + i;
      res_[k] = rhs[k] - (tmp_m_[i] + kdiag_true_[i] * sol[k]);
      norm = std::max(norm, std::abs(res_[k]) * weight[i]);
    }
    if (settings_.verbose >= 2) std::printf("   refine %d: %.3e (rhs %.3e)\n", it, norm, rhs_norm);
    const double tol = masked_ ? 1e-15 : settings_.refinement_tolerance;  // Polish: all it can
    if (norm <= tol * rhs_norm + 1e-15 || norm >= 0.9 * last) break;
    last = norm;
    SolveReduced(res_.data(), corr_.data());
    for (int j = 0; j < n_; ++j) sol[j] += corr_[j];
    for (int c = 0; c < num_con_; ++c) sol[n_ + con[c]] += corr_[n_ + con[c]];
  }
}

void SparseIpmSolver::Residuals() {
  for (int c = 0; c < num_con_; ++c) {
    const int i = con_rows_[c];
    if (type_[i] != kEqual) y_[i] = zu_[i] - zl_[i];
  }
  CscProducts(Ac_, x_.data(), y_.data(), ax_.data(), aty_.data());
  ProductP(x_.data(), px_.data());
  rd_ = px_ + qs_ + aty_;
  double comp = 0;
  for (int c = 0; c < num_con_; ++c) {
    const int i = con_rows_[c];
    rl_[i] = ru_[i] = 0;
    switch (type_[i]) {
      case kEqual: rl_[i] = ax_[i] - ls_[i]; break;
      case kLower: rl_[i] = ax_[i] - ls_[i] - sl_[i]; break;
      case kUpper: ru_[i] = us_[i] - ax_[i] - su_[i]; break;
      case kBoth:
        rl_[i] = ax_[i] - ls_[i] - sl_[i];
        ru_[i] = us_[i] - ax_[i] - su_[i];
        break;
      default: break;
    }
    comp += sl_[i] * zl_[i] + su_[i] * zu_[i];
  }
  mu_ = num_pairs_ > 0 ? comp / num_pairs_ : 0.0;
  if (settings_.verbose >= 3)
    for (int i = 0; i < m_; ++i)
      if (std::abs(rl_[i]) + std::abs(ru_[i]) > 1e-3)
        std::printf("  row %d type %d rl %.2e ru %.2e sl %.2e zl %.2e su %.2e zu %.2e\n", i,
                    type_[i], rl_[i], ru_[i], sl_[i], zl_[i], su_[i], zu_[i]);
}

// refine: iterative refinement of the KKT solve (not needed for the
// predictor, which only sets the centring and the second-order term).
void SparseIpmSolver::NewtonDirection(bool refine) {
  const int n = n_;
  for (int j = 0; j < n; ++j) rhs_[j] = -rd_[j];
  for (int c = 0; c < num_con_; ++c) {
    const int i = con_rows_[c];
    const unsigned char t = type_[i];
    double r = 0;
    if (t == kEqual) {
      r = -rl_[i];
    } else if (t != kFree) {
      double g = 0;
      if (t == kUpper || t == kBoth) g += (rcu_[i] - zu_[i] * ru_[i]) / su_[i];
      if (t == kLower || t == kBoth) g -= (rcl_[i] - zl_[i] * rl_[i]) / sl_[i];
      r = -g / w_[i];
    }
    rhs_[n + i] = r;
  }
  SolveKkt(rhs_.data(), sol_.data(), refine);
  for (int j = 0; j < n; ++j) dx_[j] = sol_[j];
  CscProduct(Ac_, dx_.data(), adx_.data());
  // Each side's (Δs, Δz) comes from the better-conditioned pair of its two
  // equations: an inactive side (s ≥ z) takes Δs = ±(AΔx) + r from the
  // primal row and Δz from complementarity z Δs + s Δz = r_c; an active side
  // (s < z, s → 0) takes Δz from the KKT solution's Δy (which keeps
  // P Δx + Aᵀ Δy = −r_d exact) and Δs = (r_c − s Δz) / z. Dividing by a
  // vanishing s, or taking Δs of a vanishing s from AΔx, would lose all
  // accuracy and block the step.
  for (int c = 0; c < num_con_; ++c) {
    const int i = con_rows_[c];
    const unsigned char t = type_[i];
    const double dy = sol_[n + i];
    dsl_[i] = dzl_[i] = dsu_[i] = dzu_[i] = 0;
    const bool has_l = t == kLower || t == kBoth, has_u = t == kUpper || t == kBoth;
    // Which side is inactive (takes its step from the primal row): a
    // one-sided row's side when s ≥ z; a two-sided row's side with the larger
    // s / z (the other side then follows from Δy = Δzu − Δzl).
    bool from_row_l = false, from_row_u = false;
    if (t == kBoth) {
      from_row_l = sl_[i] * zu_[i] >= su_[i] * zl_[i];
      from_row_u = !from_row_l;
    } else if (has_l) {
      from_row_l = sl_[i] >= zl_[i];
    } else if (has_u) {
      from_row_u = su_[i] >= zu_[i];
    }
    if (from_row_l) {
      dsl_[i] = adx_[i] + rl_[i];
      dzl_[i] = (rcl_[i] - zl_[i] * dsl_[i]) / sl_[i];
    }
    if (from_row_u) {
      dsu_[i] = ru_[i] - adx_[i];
      dzu_[i] = (rcu_[i] - zu_[i] * dsu_[i]) / su_[i];
    }
    // An active side: Δz from Δy; Δs from complementarity once its primal
    // residual is small against s (before that the primal row drives the
    // residual to zero), or when the primal row would take s below zero at
    // a full step: with s/z below the regularisation δ the row's Δs is off by
    // the KKT solve's error and blocks the step ever more (the step fell by
    // 100× per iteration on Maros–Meszaros QSCFXM1–3 and QSEBA).
    if (has_l && !from_row_l) {
      dzl_[i] = dzu_[i] - dy;
      const double row = adx_[i] + rl_[i];
      dsl_[i] = std::abs(rl_[i]) <= std::max(0.1 * sl_[i], kResidualFloor) || row < -sl_[i]
                    ? (rcl_[i] - sl_[i] * dzl_[i]) / zl_[i]
                    : row;
    }
    if (has_u && !from_row_u) {
      dzu_[i] = dy + dzl_[i];
      const double row = ru_[i] - adx_[i];
      dsu_[i] = std::abs(ru_[i]) <= std::max(0.1 * su_[i], kResidualFloor) || row < -su_[i]
                    ? (rcu_[i] - su_[i] * dzu_[i]) / zu_[i]
                    : row;
    }
    dy_[i] = t == kFree ? 0.0 : (t == kEqual ? dy : dzu_[i] - dzl_[i]);
  }
}

double SparseIpmSolver::StepToBoundary() const {
  double alpha = std::numeric_limits<double>::infinity();
  for (int c = 0; c < num_con_; ++c) {
    const int i = con_rows_[c];
    const unsigned char t = type_[i];
    if (t == kLower || t == kBoth) {
      if (dsl_[i] < 0) alpha = std::min(alpha, -sl_[i] / dsl_[i]);
      if (dzl_[i] < 0) alpha = std::min(alpha, -zl_[i] / dzl_[i]);
    }
    if (t == kUpper || t == kBoth) {
      if (dsu_[i] < 0) alpha = std::min(alpha, -su_[i] / dsu_[i]);
      if (dzu_[i] < 0) alpha = std::min(alpha, -zu_[i] / dzu_[i]);
    }
  }
  return alpha;
}

// The unscaled point from the scaled one (x = D x̄, y = E ȳ / c).
void SparseIpmSolver::Unscale(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  xu_ = D_.cwiseProduct(x);
  yu_ = E_.cwiseProduct(y) / cost_scale_;
}

bool SparseIpmSolver::Converged(const model::QpResiduals& res, const ResidualScales& sc) const {
  const SparseIpmSettings& s = settings_;
  return res.primal <= s.eps_abs + s.eps_rel * sc.primal &&
         res.dual <= s.eps_abs + s.eps_rel * sc.dual && res.gap <= s.eps_abs + s.eps_rel * sc.gap;
}

// Solution polishing (as in OSQP, Stellato et al. 2020 §5.2): the active
// set guessed from the iterate (side i active when z_i > s_i) turned into
// equalities, the inactive rows dropped, the equality-constrained QP solved
// with the same factorisation pattern. Accepted only if the unscaled
// residuals of its solution meet the tolerances; the iterate is not touched.
bool SparseIpmSolver::Polish(const model::QpData& qp, model::QpResiduals* res,
                             ResidualScales* scales) {
  constexpr int kRounds = 3;  // the guess, then rows fixed by violation or sign
  for (int i = 0; i < m_; ++i) pol_side_[i] = active_[i];
  bool ok = false;
  for (int round = 0; round < kRounds; ++round) {
    for (int j = 0; j < n_; ++j) rhs_[j] = -qs_[j];
    for (int i = 0; i < m_; ++i) {
      const bool on = type_[i] == kEqual || pol_side_[i] != 0;
      row_on_[i] = on ? 1.0 : 0.0;
      kdiag_true_[i] = on ? 0.0 : -1.0;
      rhs_[n_ + i] = !on ? 0.0 : (type_[i] == kEqual || pol_side_[i] < 0 ? ls_[i] : us_[i]);
    }
    masked_ = true;
    bool factored = false;
    for (double reg = settings_.regularisation; !factored && reg < 1e-3; reg *= 100)
      factored = FactorKkt(reg);
    if (factored) SolveKkt(rhs_.data(), sol_.data());
    masked_ = false;
    if (!factored) break;
    // The polished ȳ (zero on dropped rows), the residuals on the original
    // data; multipliers of the wrong sign drop their row next round.
    bool changed = false;
    for (int i = 0; i < m_; ++i) {
      double y = type_[i] == kFree || (type_[i] != kEqual && pol_side_[i] == 0) ? 0.0 : sol_[n_ + i];
      if (type_[i] != kEqual && y * pol_side_[i] < 0) {
        y = 0;
        pol_side_[i] = 0;
        changed = true;
      }
      pol_y_[i] = y;
    }
    xu_ = D_.cwiseProduct(sol_.head(n_));
    yu_ = E_.cwiseProduct(pol_y_) / cost_scale_;
    *res = ComputeResiduals(qp, xu_, yu_, &axu_, &pxu_, &atyu_, scales);
    if (settings_.verbose)
      std::printf("polish %d: prim %.2e  dual %.2e  gap %.2e\n", round, res->primal, res->dual,
                  res->gap);
    if (!changed && Converged(*res, *scales)) {
      ok = true;
      break;
    }
    // Further rounds only when the guess was nearly right.
    const SparseIpmSettings& s = settings_;
    if (std::max({res->primal / (s.eps_abs + s.eps_rel * scales->primal),
                  res->dual / (s.eps_abs + s.eps_rel * scales->dual),
                  res->gap / (s.eps_abs + s.eps_rel * scales->gap)}) > 1e4)
      break;
    // Dropped rows the polished x violates become active.
    for (int i = 0; i < m_; ++i) {
      if (type_[i] == kFree || type_[i] == kEqual || pol_side_[i] != 0) continue;
      if (!IsInfiniteBound(qp.u[i]) && axu_[i] > qp.u[i]) pol_side_[i] = 1, changed = true;
      if (!IsInfiniteBound(qp.l[i]) && axu_[i] < qp.l[i]) pol_side_[i] = -1, changed = true;
    }
    if (!changed) break;
  }
  for (int i = 0; i < m_; ++i) row_on_[i] = type_[i] == kFree ? 0.0 : 1.0;
  return ok;
}

// Farkas certificate for l ≤ Ax ≤ u in the scaled data: Āᵀȳ ≈ 0 and the
// support ūᵀȳ⁺ − l̄ᵀȳ⁻ < 0, for the iterate ȳ and for the last dual step.
bool SparseIpmSolver::PrimalInfeasible(const model::QpData& /*qp*/) {
  if (IsFarkasCertificate(y_, aty_.data())) return true;
  // The last dual direction (interior-point steps on an infeasible problem
  // stall or blow up along the certificate).
  return IsFarkasCertificate(dy_, nullptr);
}

// atv: Āᵀv, or null to compute it (into kv_) once the support test passes.
bool SparseIpmSolver::IsFarkasCertificate(const Eigen::VectorXd& v, const double* atv) {
  const double eps = settings_.eps_infeasible;
  const double nv = v.lpNorm<Eigen::Infinity>();
  if (!(nv > 0)) return false;
  if (atv != nullptr)  // the cheaper test first (it fails on most iterates)
    for (int j = 0; j < n_; ++j)
      if (!(std::abs(atv[j]) <= eps * nv)) return false;
  double support = 0;
  for (int i = 0; i < m_; ++i) {
    const unsigned char t = type_[i];
    if (v[i] > 0) {
      if (t == kUpper || t == kBoth || t == kEqual) support += us_[i] * v[i];
      else return false;
    } else if (v[i] < 0) {
      if (t == kLower || t == kBoth || t == kEqual) support += ls_[i] * v[i];
      else return false;
    }
  }
  if (!(support < -eps * nv)) return false;
  if (atv != nullptr) return true;
  CscTransposeProduct(Ac_, v.data(), kv_.data());
  for (int j = 0; j < n_; ++j)
    if (!(std::abs(kv_[j]) <= eps * nv)) return false;
  return true;
}

// Recession direction of the scaled problem: P̄d ≈ 0, q̄ᵀd < 0, Ād in the
// recession cone of [l̄, ū], for the last primal step d.
bool SparseIpmSolver::DualInfeasible(const model::QpData& /*qp*/) {
  const double eps = settings_.eps_infeasible;
  const double nd = dx_.lpNorm<Eigen::Infinity>();
  if (!(nd > 0)) return false;
  if (qs_.dot(dx_) >= -eps * nd) return false;
  for (int i = 0; i < m_; ++i) {
    const unsigned char t = type_[i];
    if ((t == kUpper || t == kBoth || t == kEqual) && adx_[i] > eps * nd) return false;
    if ((t == kLower || t == kBoth || t == kEqual) && adx_[i] < -eps * nd) return false;
  }
  ProductP(dx_.data(), kv_.data());
  for (int j = 0; j < n_; ++j)
    if (std::abs(kv_[j]) > eps * nd) return false;
  return true;
}

SolveStatus SparseIpmSolver::Solve(const model::QpData& qp, QpResult* result) {
  const auto start = Clock::now();
  if (!is_setup()) throw std::invalid_argument("SparseIpmSolver::Solve: call Setup first");
  if (!PatternMatches(qp))
    throw std::invalid_argument(
        "SparseIpmSolver::Solve: the QP's dimensions or sparsity pattern differ from Setup's");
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
  if (!CheckQpValues(qp, result)) return finish(result->status, result->detail);
  Scale(qp);
  FillKkt(1.0, true);  // this Solve's nonzeros of K
  kkt_.AnalyzeNonzeros(K_val_.data());
  if (settings_.check_convexity && !CheckConvexity(result))
    return finish(result->status, result->detail);

  const SparseIpmSettings& s = settings_;
  const double reg0 = s.regularisation;
  auto factor = [&]() {
    double reg = reg0;
    for (int attempt = 0; attempt < 6; ++attempt, reg *= 100)
      if (FactorKkt(reg)) return true;
    return false;
  };

  // Initial point: minimise ½xᵀPx + qᵀx + ½‖A_I x − t‖² s.t. A_E x = b,
  // t the finite bound or the middle of a two-sided row; then push the
  // slacks to at least kS0 with multipliers kZ0.
  for (int i = 0; i < m_; ++i) kdiag_true_[i] = type_[i] == kEqual ? 0.0 : -1.0;
  if (!factor()) {
    result->x.setZero();
    result->y.setZero();
    return finish(SolveStatus::kNumericalFailure, "KKT factorisation failed at the start");
  }
  rhs_.head(n_) = -qs_;
  for (int i = 0; i < m_; ++i) {
    double t = 0;
    switch (type_[i]) {
      case kEqual: case kLower: t = ls_[i]; break;
      case kUpper: t = us_[i]; break;
      case kBoth: t = 0.5 * (ls_[i] + us_[i]); break;
      default: break;
    }
    rhs_[n_ + i] = t;
  }
  SolveKkt(rhs_.data(), sol_.data());
  x_ = sol_.head(n_);
  CscProduct(Ac_, x_.data(), ax_.data());
  for (int i = 0; i < m_; ++i) {
    const unsigned char t = type_[i];
    sl_[i] = zl_[i] = su_[i] = zu_[i] = 0;
    y_[i] = t == kEqual ? sol_[n_ + i] : 0.0;
    if (t == kLower || t == kBoth) {
      sl_[i] = std::max(ax_[i] - ls_[i], kS0);
      zl_[i] = kZ0;
    }
    if (t == kUpper || t == kBoth) {
      su_[i] = std::max(us_[i] - ax_[i], kS0);
      zu_[i] = kZ0;
    }
  }

  std::fill(active_.begin(), active_.end(), 0);
  polish_failed_ = false;
  SolveStatus status = SolveStatus::kIterationLimit;
  const char* detail = "iteration limit reached";
  int stalled = 0;
  model::QpResiduals res;
  ResidualScales scales;
  int iter = 0;
  double best_merit = std::numeric_limits<double>::infinity();
  best_x_ = xu_;  // sized; overwritten at the first iterate
  best_y_ = yu_;
  for (;; ++iter) {
    Residuals();
    Unscale(x_, y_);
    res = ResidualsFromScaledProducts(qp, xu_, yu_, D_, E_, cost_scale_, ax_, px_, aty_, &scales);
    const double merit = std::max({res.primal / (s.eps_abs + s.eps_rel * scales.primal),
                                   res.dual / (s.eps_abs + s.eps_rel * scales.dual),
                                   res.gap / (s.eps_abs + s.eps_rel * scales.gap)});
    if (!std::isfinite(merit)) {
      status = SolveStatus::kNumericalFailure;
      detail = "non-finite iterate";
      break;
    }
    if (merit < best_merit) {  // the point returned if the method fails later
      best_merit = merit;
      best_x_ = xu_;
      best_y_ = yu_;
    }
    if (s.verbose)
      std::printf("ipm %3d  mu %.2e  prim %.2e  dual %.2e  gap %.2e  reg %.0e  step %.2e sigma %.1e |rd| %.1e |rp| %.1e\n",
                  iter, mu_, res.primal, res.dual, res.gap, reg_used_, last_alpha_, last_sigma_,
                  rd_.lpNorm<Eigen::Infinity>(),
                  std::max(rl_.lpNorm<Eigen::Infinity>(), ru_.lpNorm<Eigen::Infinity>()));
    // Converged on the products of the scaled data: confirmed on the original.
    if (Converged(res, scales)) {
      res = ComputeResiduals(qp, xu_, yu_, &axu_, &pxu_, &atyu_, &scales);
      if (Converged(res, scales)) {
        status = SolveStatus::kSolved;
        detail = "converged";
        break;
      }
    }
    // Polish once the guessed active set stays the same for two iterates.
    bool same = iter > 0;
    for (int c = 0; c < num_con_; ++c) {
      const int i = con_rows_[c];
      const unsigned char t = type_[i];
      const signed char a = (t == kLower || t == kBoth) && zl_[i] > sl_[i]   ? -1
                            : (t == kUpper || t == kBoth) && zu_[i] > su_[i] ? 1
                                                                              : 0;
      if (a != active_[i]) same = false;
      active_[i] = a;
    }
    if (s.polish && same && !polish_failed_ && merit <= kPolishMerit) {
      model::QpResiduals pres;
      ResidualScales pscales;
      if (Polish(qp, &pres, &pscales)) {
        res = pres;
        scales = pscales;
        status = SolveStatus::kSolved;
        detail = "converged (polished)";
        break;
      }
      polish_failed_ = true;
      Unscale(x_, y_);
    } else if (!same) {
      polish_failed_ = false;
    }
    if (iter > 0 && PrimalInfeasible(qp)) {
      status = SolveStatus::kPrimalInfeasible;
      detail = "primal infeasibility certificate found";
      break;
    }
    if (iter > 0 && DualInfeasible(qp)) {
      status = SolveStatus::kDualInfeasible;
      detail = "dual infeasibility (recession direction) found";
      break;
    }
    if (iter >= s.max_iter) break;
    if (s.time_limit_s > 0 && Seconds(start) > s.time_limit_s) {
      status = SolveStatus::kTimeLimit;
      detail = "time limit reached";
      break;
    }
    // Newton matrix for this iterate.
    for (int c = 0; c < num_con_; ++c) {
      const int i = con_rows_[c];
      const unsigned char t = type_[i];
      double w = 0;
      if (t == kLower || t == kBoth) w += zl_[i] / sl_[i];
      if (t == kUpper || t == kBoth) w += zu_[i] / su_[i];
      w_[i] = w;
      kdiag_true_[i] = t == kEqual ? 0.0 : -1.0 / w;
    }
    if (!factor()) {
      status = SolveStatus::kNumericalFailure;
      detail = "KKT factorisation failed";
      break;
    }
    double alpha = 1.0;
    if (num_pairs_ == 0) {
      rcl_.setZero();
      rcu_.setZero();
      NewtonDirection(true);
    } else {
      // Predictor (affine scaling) direction.
      rcl_ = -sl_.cwiseProduct(zl_);
      rcu_ = -su_.cwiseProduct(zu_);
      NewtonDirection(false);
      const double a_aff = std::min(1.0, StepToBoundary());
      double comp = 0;
      for (int c = 0; c < num_con_; ++c) {
        const int i = con_rows_[c];
        comp += (sl_[i] + a_aff * dsl_[i]) * (zl_[i] + a_aff * dzl_[i]) +
                (su_[i] + a_aff * dsu_[i]) * (zu_[i] + a_aff * dzu_[i]);
      }
      const double mu_aff = comp / num_pairs_;
      const double ratio = mu_ > 0 ? std::max(0.0, mu_aff / mu_) : 0.0;
      const double sigma = std::min(1.0, ratio * ratio * ratio);
      // Target complementarity σμ, but not far below the residuals: μ
      // collapsing while r_d stays (Maros–Meszaros QBEACONF: μ 1e-30 at
      // ‖r_d‖ 1e-6) leaves nothing to drive r_d down.
      const double sigma_mu =
          std::max(sigma * mu_, kCentringPerResidual * std::max({rd_.lpNorm<Eigen::Infinity>(),
                                                                 rl_.lpNorm<Eigen::Infinity>(),
                                                                 ru_.lpNorm<Eigen::Infinity>()}));
      // Corrector: centring plus the second-order term.
      for (int c = 0; c < num_con_; ++c) {
        const int i = con_rows_[c];
        const unsigned char t = type_[i];
        rcl_[i] = (t == kLower || t == kBoth)
                      ? sigma_mu - sl_[i] * zl_[i] - dsl_[i] * dzl_[i] : 0.0;
        rcu_[i] = (t == kUpper || t == kBoth)
                      ? sigma_mu - su_[i] * zu_[i] - dsu_[i] * dzu_[i] : 0.0;
      }
      last_sigma_ = sigma;
      NewtonDirection(true);
      alpha = std::min(1.0, kStepFraction * StepToBoundary());
    }
    last_alpha_ = alpha;
    x_ += alpha * dx_;
    sl_ += alpha * dsl_;
    zl_ += alpha * dzl_;
    su_ += alpha * dsu_;
    zu_ += alpha * dzu_;
    for (int i = 0; i < m_; ++i)
      if (type_[i] == kEqual) y_[i] += alpha * dy_[i];
    stalled = alpha < 1e-10 ? stalled + 1 : 0;
    if (stalled >= 5) {
      if (PrimalInfeasible(qp)) {
        status = SolveStatus::kPrimalInfeasible;
        detail = "primal infeasibility certificate found";
        break;
      }
      status = SolveStatus::kNumericalFailure;
      detail = "no progress (step length below 1e-10)";
      break;
    }
  }
  result->iterations = iter;
  const bool failed = status == SolveStatus::kIterationLimit ||
                      status == SolveStatus::kNumericalFailure || status == SolveStatus::kTimeLimit;
  if (failed && best_merit < std::numeric_limits<double>::infinity()) {
    xu_ = best_x_;
    yu_ = best_y_;
  }
  if (status != SolveStatus::kSolved)  // on the original data
    res = ComputeResiduals(qp, xu_, yu_, &axu_, &pxu_, &atyu_, &scales);
  if (status == SolveStatus::kIterationLimit || status == SolveStatus::kNumericalFailure ||
      status == SolveStatus::kTimeLimit) {
    const double loose = 1e3;
    if (res.primal <= loose * (s.eps_abs + s.eps_rel * scales.primal) &&
        res.dual <= loose * (s.eps_abs + s.eps_rel * scales.dual) &&
        res.gap <= loose * (s.eps_abs + s.eps_rel * scales.gap)) {
      detail = status == SolveStatus::kTimeLimit ? "time limit; acceptable accuracy"
                                                 : "stopped early; acceptable accuracy";
      status = SolveStatus::kSolvedInaccurate;
    }
  }
  result->x = xu_;
  result->y = yu_;
  if (status == SolveStatus::kPrimalInfeasible) {
    const double ny = result->y.lpNorm<Eigen::Infinity>();
    if (ny > 0) result->y /= ny;
  } else if (status == SolveStatus::kDualInfeasible) {
    result->x = D_.cwiseProduct(dx_);
    const double nx = result->x.lpNorm<Eigen::Infinity>();
    if (nx > 0) result->x /= nx;
  }
  result->residuals = res;
  result->objective = ObjectiveFromProduct(qp, xu_, pxu_);
  return finish(status, detail);
}

}  // namespace steplab::qp
