#include "qp/sparse_ldl.h"

#include <amd.h>
extern "C" {  // ldl.h has no C++ guard
#include <ldl.h>
}

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace steplab::qp {

namespace {

// Bound on the symbolic factor (all entries of the pattern: the memory of L)
// that the ordering of the likely nonzeros may cost: this factor times the
// one under the pattern's own ordering, or kSymbolicAllowance entries.
constexpr long kMaxSymbolicGrowth = 4;
constexpr long kSymbolicAllowance = 1L << 21;
// The second ordering is tried when at least this share of the entries is
// expected to be zero.
constexpr double kMinZeroShare = 0.1;
// A pivot of the wrong sign counts as such (wrong_sign_pivots) beyond this
// share of the magnitude of the terms it is computed from, |a_kk| +
// Σ|l_ki y_i|: its roundoff is ~N·1e-16 of that, so a pivot of the other
// sign beyond it is the matrix's inertia, not cancellation.
constexpr double kWrongSignTolerance = 1e-9;

void AmdOrder(int N, const std::vector<int>& col_ptr, const std::vector<int>& row_idx,
              std::vector<int>* perm) {
  if (N == 0) return;
  double control[AMD_CONTROL], info[AMD_INFO];
  amd_defaults(control);
  const int status = amd_order(N, col_ptr.data(), row_idx.data(), perm->data(), control, info);
  if (status != AMD_OK && status != AMD_OK_BUT_JUMBLED)
    throw std::invalid_argument("SparseLdl::Analyze: AMD ordering failed (status " +
                                std::to_string(status) + ")");
}

// Entries of L for the upper pattern (col_ptr, row_idx) permuted by pinv.
long SymbolicNonzeros(int N, const std::vector<int>& col_ptr, const std::vector<int>& row_idx,
                      const std::vector<int>& pinv) {
  std::vector<int> cp(N + 1, 0), ci(col_ptr[N]);
  for (int j = 0; j < N; ++j)
    for (int k = col_ptr[j]; k < col_ptr[j + 1]; ++k)
      ++cp[std::max(pinv[row_idx[k]], pinv[j]) + 1];
  for (int j = 0; j < N; ++j) cp[j + 1] += cp[j];
  std::vector<int> next(cp.begin(), cp.end() - 1);
  for (int j = 0; j < N; ++j)
    for (int k = col_ptr[j]; k < col_ptr[j + 1]; ++k) {
      const int a = pinv[row_idx[k]], b = pinv[j];
      ci[next[std::max(a, b)]++] = std::min(a, b);
    }
  std::vector<int> lp(N + 1), parent(N), lnz(N), flag(N);
  ldl_symbolic(N, cp.data(), ci.data(), lp.data(), parent.data(), lnz.data(), flag.data(), nullptr,
               nullptr);
  return lp[N];
}

}  // namespace

void SparseLdl::Analyze(int N, const std::vector<int>& col_ptr, const std::vector<int>& row_idx,
                        const std::vector<unsigned char>* likely_nonzero) {
  if (N < 0 || static_cast<int>(col_ptr.size()) != N + 1 ||
      static_cast<int>(row_idx.size()) < col_ptr[N])
    throw std::invalid_argument("SparseLdl::Analyze: inconsistent CSC pattern");
  N_ = N;
  const int nnz = col_ptr[N];
  std::vector<char> has_diag(N, 0);
  for (int j = 0; j < N; ++j)
    for (int k = col_ptr[j]; k < col_ptr[j + 1]; ++k) {
      const int i = row_idx[k];
      if (i < 0 || i > j)
        throw std::invalid_argument("SparseLdl::Analyze: entry (" + std::to_string(i) + "," +
                                    std::to_string(j) + ") is not in the upper triangle");
      if (i == j) has_diag[j] = 1;
    }
  for (int j = 0; j < N; ++j)
    if (!has_diag[j])
      throw std::invalid_argument("SparseLdl::Analyze: diagonal entry " + std::to_string(j) + " missing");

  // AMD ordering of the symmetric pattern (AMD symmetrises the upper pattern).
  perm_.assign(N, 0);
  pinv_.assign(N, 0);
  AmdOrder(N, col_ptr, row_idx, &perm_);
  for (int k = 0; k < N; ++k) pinv_[perm_[k]] = k;
  long zeros = 0;  // off-diagonal entries not flagged
  if (likely_nonzero != nullptr)
    for (int j = 0; j < N; ++j)
      for (int k = col_ptr[j]; k < col_ptr[j + 1]; ++k)
        zeros += row_idx[k] != j && !(*likely_nonzero)[k];
  if (likely_nonzero != nullptr && N > 0 && zeros >= kMinZeroShare * nnz) {
    // The ordering of the entries expected to be nonzero, if the whole
    // pattern's symbolic factor under it stays within kMaxSymbolicGrowth of
    // the one under the whole pattern's own ordering.
    std::vector<int> sub_ptr(N + 1, 0), sub_idx, sub_perm(N), sub_pinv(N);
    for (int j = 0; j < N; ++j) {
      for (int k = col_ptr[j]; k < col_ptr[j + 1]; ++k)
        if (row_idx[k] == j || (*likely_nonzero)[k]) sub_idx.push_back(row_idx[k]);
      sub_ptr[j + 1] = static_cast<int>(sub_idx.size());
    }
    AmdOrder(N, sub_ptr, sub_idx, &sub_perm);
    for (int k = 0; k < N; ++k) sub_pinv[sub_perm[k]] = k;
    const long own = SymbolicNonzeros(N, col_ptr, row_idx, pinv_);
    const long sub = SymbolicNonzeros(N, col_ptr, row_idx, sub_pinv);
    if (sub <= kMaxSymbolicGrowth * own || sub <= kSymbolicAllowance) {
      perm_ = sub_perm;
      pinv_ = sub_pinv;
    }
  }

  // Upper triangle of C = A(perm, perm): entry (i, j) goes to (min, max) of
  // (pinv[i], pinv[j]); count, place, then sort each column.
  Cp_.assign(N + 1, 0);
  for (int j = 0; j < N; ++j)
    for (int k = col_ptr[j]; k < col_ptr[j + 1]; ++k)
      ++Cp_[std::max(pinv_[row_idx[k]], pinv_[j]) + 1];
  for (int j = 0; j < N; ++j) Cp_[j + 1] += Cp_[j];
  std::vector<int> next(Cp_.begin(), Cp_.end() - 1);
  Ci_.assign(nnz, 0);
  map_.assign(nnz, 0);
  std::vector<int>& origin = origin_;
  origin.assign(nnz, 0);
  for (int j = 0; j < N; ++j)
    for (int k = col_ptr[j]; k < col_ptr[j + 1]; ++k) {
      const int a = pinv_[row_idx[k]], b = pinv_[j];
      const int pos = next[std::max(a, b)]++;
      Ci_[pos] = std::min(a, b);
      origin[pos] = k;
    }
  std::vector<int> order;
  for (int j = 0; j < N; ++j) {
    const int begin = Cp_[j], end = Cp_[j + 1];
    order.resize(end - begin);
    for (int t = 0; t < end - begin; ++t) order[t] = begin + t;
    std::sort(order.begin(), order.end(), [&](int x, int y) { return Ci_[x] < Ci_[y]; });
    std::vector<int> rows(end - begin), orig(end - begin);
    for (int t = 0; t < end - begin; ++t) {
      rows[t] = Ci_[order[t]];
      orig[t] = origin[order[t]];
    }
    for (int t = 0; t < end - begin; ++t) {
      Ci_[begin + t] = rows[t];
      origin[begin + t] = orig[t];
      map_[orig[t]] = begin + t;
    }
  }
  Cx_.assign(nnz, 0.0);

  // Symbolic factorisation (elimination tree, column counts) of C.
  Lp_full_.assign(N + 1, 0);
  Parent_full_.assign(N, 0);
  Lnz_.assign(N, 0);
  Flag_.assign(N, 0);
  Pattern_.assign(N, 0);
  ldl_symbolic(N, Cp_.data(), Ci_.data(), Lp_full_.data(), Parent_full_.data(), Lnz_.data(),
               Flag_.data(), nullptr, nullptr);
  Lp_ = Lp_full_;
  Parent_ = Parent_full_;
  // Sized for the whole pattern, left uninitialised: a factor of the
  // nonzeros touches only its own part (the whole pattern's symbolic factor
  // under the ordering of the nonzeros may be 10× larger).
  const std::size_t capacity = std::max(1, Lp_full_[N]);
  Li_.reset(new int[capacity]);
  Lx_.reset(new double[capacity]);
  D_.assign(N, 0.0);
  Y_.assign(N, 0.0);
  work_.assign(N, 0.0);
  sign_perm_.assign(N, 1);
  Rp_.assign(N + 1, 0);
  Ri_.reset(new int[capacity]);
  Np_.assign(N + 1, 0);
  Ni_.assign(nnz, 0);
  Ns_.assign(nnz, 0);
  have_rows_ = false;
  tree_of_nonzeros_ = false;
}

// Row k's pattern (the reach of the nonzeros of C(0:k−1, k) in the tree)
// into Pattern_[top, N) in topological order; returns top. The tree is
// Parent_ (the whole pattern's or AnalyzeNonzeros').
int SparseLdl::RowPattern(int k) {
  int top = N_;
  Flag_[k] = k;
  for (int p = Cp_[k]; p < Cp_[k + 1]; ++p) {
    if (Cx_[p] == 0.0) continue;
    int i = Ci_[p];
    int len = 0;
    for (; Flag_[i] != k; i = Parent_[i]) {
      Pattern_[len++] = i;
      Flag_[i] = k;
    }
    while (len > 0) Pattern_[--top] = Pattern_[--len];
  }
  return top;
}

// The nonzero entries of C per column, the elimination tree of them and
// each row's pattern in that tree, in one up-looking pass (the walk of
// ldl_symbolic that finds the tree is the reach RowPattern lists, so both
// come from the same walk). Column offsets are the whole pattern's
// (Lp_full_): the factor of a sub-pattern fits column by column in the
// whole pattern's under the same ordering. Values are read through origin_
// (a gather over the pattern instead of a scatter into Cx_ and a reread).
void SparseLdl::AnalyzeNonzeros(const double* values) {
  const int N = N_;
  if (have_rows_ && SameNonzeros(values)) return;  // as the last call: tree and patterns hold
  const int* __restrict stack = Pattern_.data();
  int* __restrict ri = Ri_.get();
  const int* __restrict ci = Ci_.data();
  const int* __restrict origin = origin_.data();
  int count = 0, rows = 0;
  for (int k = 0; k < N; ++k) {
    Np_[k] = count;
    Rp_[k] = rows;
    Parent_[k] = -1;
    Flag_[k] = k;
    int top = N;
    for (int p = Cp_[k]; p < Cp_[k + 1]; ++p) {
      const int s = origin[p];
      if (values[s] == 0.0) continue;
      Ni_[count] = ci[p];
      Ns_[count++] = s;
      top = GrowReach(k, ci[p], top);
    }
    for (; top < N; ++top) ri[rows++] = stack[top];
  }
  Np_[N] = count;
  Rp_[N] = rows;
  have_rows_ = true;
  tree_of_nonzeros_ = true;
}

// Row k's pattern among the nonzeros of `values`, growing their elimination
// tree (Parent_) as AnalyzeNonzeros does, with C(:, k)'s nonzeros added
// into Y_; returns top as RowPattern.
int SparseLdl::NonzeroRowPattern(int k, const double* values) {
  double* __restrict Y = Y_.data();
  int top = N_;
  Parent_[k] = -1;
  Flag_[k] = k;
  for (int p = Cp_[k]; p < Cp_[k + 1]; ++p) {
    const double v = values[origin_[p]];
    if (v == 0.0) continue;
    Y[Ci_[p]] += v;
    top = GrowReach(k, Ci_[p], top);
  }
  return top;
}

// The path from i up the tree of the nonzeros being built (Parent_ of the
// rows before k; a root found gets parent k) to a node row k has reached,
// pushed below Pattern_[top] in topological order; returns the new top.
int SparseLdl::GrowReach(int k, int i, int top) {
  int* __restrict parent = Parent_.data();
  int* __restrict flag = Flag_.data();
  int* __restrict stack = Pattern_.data();
  int len = 0;
  for (; flag[i] != k; i = parent[i]) {
    if (parent[i] == -1) parent[i] = k;
    stack[len++] = i;
    flag[i] = k;
  }
  while (len > 0) stack[--top] = stack[--len];
  return top;
}

// Whether the nonzeros of `values` are those of the last AnalyzeNonzeros.
bool SparseLdl::SameNonzeros(const double* values) const {
  int count = 0;
  const int end = Np_[N_];
  for (int k = 0; k < N_; ++k) {
    if (Np_[k] != count) return false;
    for (int p = Cp_[k]; p < Cp_[k + 1]; ++p) {
      const int s = origin_[p];
      if (values[s] == 0.0) continue;
      if (count >= end || Ns_[count] != s) return false;
      ++count;
    }
  }
  return count == end;
}

bool SparseLdl::Factor(const double* values) {
  if (tree_of_nonzeros_) {  // back to the whole pattern's tree
    std::copy(Parent_full_.begin(), Parent_full_.end(), Parent_.begin());
    have_rows_ = tree_of_nonzeros_ = false;
  }
  const int nnz = static_cast<int>(map_.size());
  for (int k = 0; k < nnz; ++k) Cx_[map_[k]] = values[k];
  const int done = ldl_numeric(N_, Cp_.data(), Ci_.data(), Cx_.data(), Lp_.data(), Parent_.data(),
                               Lnz_.data(), Li_.get(), Lx_.get(), D_.data(), Y_.data(),
                               Pattern_.data(), Flag_.data(), nullptr, nullptr);
  if (done != N_) return false;
  for (int j = 0; j < N_; ++j)
    if (!std::isfinite(D_[j])) return false;
  return true;
}

// Up-looking LDLᵀ (Davis, "Direct Methods for Sparse Linear Systems", SIAM
// 2006, §4.7; the algorithm of the LDL package) with a pivot safeguard.
// Entries that are exactly zero are left out of the row patterns: row k of L
// is the reach of the nonzeros of column k in the elimination tree of the
// full pattern, a superset of its true pattern (L(r, i) ≠ 0 makes r an
// ancestor of i), visited in a topological order of that tree, so the factor
// is the same and costs only what the nonzero structure needs. Lnz_[j]
// counts the entries column j really holds (at most Lp_[j+1] − Lp_[j]).
int SparseLdl::FactorSigned(const double* values, const signed char* sign, double eps,
                            double delta) {
  if (tree_of_nonzeros_ && !have_rows_) {  // FactorSignedNonzeros' tree: back to the whole one
    std::copy(Parent_full_.begin(), Parent_full_.end(), Parent_.begin());
    tree_of_nonzeros_ = false;
  }
  return FactorSignedRows(values, sign, eps, delta, /*nonzero_tree=*/false);
}

int SparseLdl::FactorSignedNonzeros(const double* values, const signed char* sign, double eps,
                                    double delta) {
  have_rows_ = false;  // the stored rows are overwritten by the tree of these nonzeros
  tree_of_nonzeros_ = true;
  return FactorSignedRows(values, sign, eps, delta, /*nonzero_tree=*/true);
}

int SparseLdl::FactorSignedRows(const double* values, const signed char* sign, double eps,
                                double delta, bool nonzero_tree) {
  const int N = N_;
  if (!have_rows_ && !nonzero_tree) {
    const int nnz = static_cast<int>(map_.size());
    for (int k = 0; k < nnz; ++k) Cx_[map_[k]] = values[k];
  }
  for (int j = 0; j < N; ++j) sign_perm_[pinv_[j]] = sign[j];
  int replaced = 0;
  for (int side = 0; side < 2; ++side) replaced_[side] = wrong_sign_[side] = 0;
  double* __restrict Y = Y_.data();
  double* __restrict Lx = Lx_.get();
  double* __restrict D = D_.data();
  int* __restrict Li = Li_.get();
  int* __restrict Lnz = Lnz_.data();
  const int* Lp = Lp_.data();
  for (int k = 0; k < N; ++k) {
    // Row k's pattern and column k: stored (AnalyzeNonzeros) or from the tree.
    const int* first = Pattern_.data() + N;
    const int* last = first;
    if (nonzero_tree) {
      first = Pattern_.data() + NonzeroRowPattern(k, values);
    } else if (have_rows_) {
      first = Ri_.get() + Rp_[k];
      last = Ri_.get() + Rp_[k + 1];
      for (int p = Np_[k]; p < Np_[k + 1]; ++p) Y[Ni_[p]] += values[Ns_[p]];
    } else {
      first = Pattern_.data() + RowPattern(k);
      for (int p = Cp_[k]; p < Cp_[k + 1]; ++p) Y[Ci_[p]] += Cx_[p];
    }
    Lnz[k] = 0;
    double dk = Y[k];
    double magnitude = std::abs(dk);  // of the terms dk is computed from (roundoff scale)
    Y[k] = 0.0;
    for (const int* it = first; it != last; ++it) {
      const int i = *it;
      const double yi = Y[i];
      Y[i] = 0.0;
      const int p1 = Lp[i], p2 = p1 + Lnz[i];
      for (int p = p1; p < p2; ++p) Y[Li[p]] -= Lx[p] * yi;
      const double lki = yi / D[i];
      dk -= lki * yi;
      magnitude += std::abs(lki * yi);
      Li[p2] = k;
      Lx[p2] = lki;
      ++Lnz[i];
    }
    if (!std::isfinite(dk)) return -1;
    if (sign_perm_[k] * dk < eps) {
      const int side = sign_perm_[k] > 0 ? 0 : 1;
      ++replaced_[side];
      if (sign_perm_[k] * dk < -kWrongSignTolerance * magnitude) ++wrong_sign_[side];
      dk = sign_perm_[k] * delta;
      ++replaced;
    }
    D[k] = dk;
  }
  return replaced;
}

long SparseLdl::factor_entries() const {
  long sum = 0;
  for (int j = 0; j < N_; ++j) sum += Lnz_[j];
  return sum;
}

// L y = b, D z = y, Lᵀ x = z over the entries each column holds (Lnz_).
void SparseLdl::Solve(double* b) {
  const int N = N_;
  double* __restrict x = work_.data();
  const int* __restrict Lp = Lp_.data();
  const int* __restrict Lnz = Lnz_.data();
  const int* __restrict Li = Li_.get();
  const double* __restrict Lx = Lx_.get();
  const double* __restrict D = D_.data();
  const int* __restrict pinv = pinv_.data();
  for (int j = 0; j < N; ++j) x[pinv[j]] = b[j];
  for (int j = 0; j < N; ++j) {  // no test for x_j = 0: it mispredicts more than it saves
    const double xj = x[j];
    for (int p = Lp[j], end = Lp[j] + Lnz[j]; p < end; ++p) x[Li[p]] -= Lx[p] * xj;
  }
  for (int j = N - 1; j >= 0; --j) {
    double xj = x[j] / D[j];
    for (int p = Lp[j], end = Lp[j] + Lnz[j]; p < end; ++p) xj -= Lx[p] * x[Li[p]];
    x[j] = xj;
  }
  for (int j = 0; j < N; ++j) b[j] = x[pinv[j]];
}

}  // namespace steplab::qp
