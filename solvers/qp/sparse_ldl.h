// LDLᵀ factorisation of a sparse symmetric matrix without pivoting, for
// quasi-definite matrices (the regularised KKT systems of sparse_ipm_solver.h)
// and for positive-definiteness checks.
//
// Analyze() runs once per sparsity pattern: AMD fill-reducing ordering
// (SuiteSparse AMD, Amestoy–Davis–Duff), the permuted upper-triangular pattern
// and the elimination tree / column counts (SuiteSparse LDL, Davis 2005).
// Factor() is the numeric factorisation, repeated as values change; it and
// Solve() allocate nothing. A quasi-definite matrix [H Aᵀ; A −D] with H, D
// positive definite has an LDLᵀ factorisation for every symmetric permutation
// (Vanderbei 1995), so no pivoting is needed; the signs of the pivots give the
// inertia (Sylvester), which callers use to detect a non-convex Hessian.
#ifndef STEPLAB_QP_SPARSE_LDL_H_
#define STEPLAB_QP_SPARSE_LDL_H_

#include <memory>
#include <vector>

namespace steplab::qp {

class SparseLdl {
 public:
  // The pattern of the UPPER triangle of an N×N symmetric matrix in CSC
  // (col_ptr has N + 1 entries); every diagonal entry must be present.
  // Throws std::invalid_argument otherwise. With `likely_nonzero` (a flag
  // per entry of row_idx), the ordering is that of the flagged entries (a
  // pattern whose values hold many exact zeros factors with far less work
  // under it) if at least 10 % of the entries are not flagged, unless it
  // makes the symbolic factor of the whole pattern more than 4× larger (and
  // above 2²¹ entries); every matrix of the pattern can still be factorised.
  void Analyze(int N, const std::vector<int>& col_ptr, const std::vector<int>& row_idx,
               const std::vector<unsigned char>* likely_nonzero = nullptr);

  // Numeric factorisation from values in the order of Analyze's row_idx.
  // Returns false on a zero (or non-finite) pivot.
  bool Factor(const double* values);

  // Numeric factorisation with dynamic regularisation for quasi-definite
  // matrices: sign[j] (original ordering) is the expected sign of pivot j;
  // a pivot with sign[j]·d < eps is replaced by sign[j]·delta (as in
  // Clarabel's and QDLDL's signed factorisations). Returns the number of
  // pivots replaced, or −1 on a non-finite pivot.
  int FactorSigned(const double* values, const signed char* sign, double eps, double delta);

  // AnalyzeNonzeros(values) and FactorSigned(values, …) in one up-looking
  // pass (each row's pattern is found, and the elimination tree of the
  // nonzeros grown, just before the row is factorised): for a matrix
  // factorised once per pattern of nonzeros (the masked KKT systems of the
  // active-set solver). Invalidates AnalyzeNonzeros' patterns.
  int FactorSignedNonzeros(const double* values, const signed char* sign, double eps,
                           double delta);

  // Of the last FactorSigned(Nonzeros), per expected sign (+1, −1): the pivots
  // replaced, and those among them of the other sign beyond roundoff
  // (sign·d < −1e-9 × (|a_kk| + Σ_i |l_ki y_i|), the terms d is computed
  // from), as opposed to tiny ones. Without replacements the pivot signs
  // are the inertia (Sylvester); a wrong-sign pivot on the + side of a
  // KKT matrix [H Aᵀ; A −D] means H is indefinite on a subspace.
  int replaced_pivots(int sign) const { return replaced_[sign > 0 ? 0 : 1]; }
  int wrong_sign_pivots(int sign) const { return wrong_sign_[sign > 0 ? 0 : 1]; }

  // Row patterns of L for the matrices whose nonzeros lie where `values`
  // (as for Factor) is nonzero, and the permuted matrix reduced to those
  // entries: FactorSigned then skips the elimination-tree walks and reads
  // only those entries of its `values`. One up-looking pass over the
  // pattern (elimination tree and row patterns from the same walks; column
  // offsets are the whole pattern's); nothing when the nonzeros are the
  // last call's. Valid until the next Analyze or
  // Factor; a matrix with a nonzero outside them must not be factorised by
  // FactorSigned (its other entries are ignored).
  void AnalyzeNonzeros(const double* values);

  // Sign of the pivot that belongs to row/column j of the original ordering
  // (+1, -1; valid after a successful Factor) and the pivot itself.
  double Pivot(int j) const { return D_[pinv_[j]]; }

  // Solves L D Lᵀ x = b in place (b in the original ordering).
  void Solve(double* b);

  int size() const { return N_; }
  long factor_nonzeros() const { return N_ > 0 ? Lp_full_[N_] : 0; }  // symbolic (all patterns)
  long factor_entries() const;  // entries of the last factor (exact zeros skipped)

 private:
  int RowPattern(int k);
  int NonzeroRowPattern(int k, const double* values);
  int GrowReach(int k, int i, int top);
  int FactorSignedRows(const double* values, const signed char* sign, double eps, double delta,
                       bool nonzero_tree);
  bool SameNonzeros(const double* values) const;

  int N_ = 0;
  std::vector<int> perm_, pinv_;          // AMD ordering and its inverse
  std::vector<int> Cp_, Ci_, map_;        // permuted upper pattern; value k -> C index
  std::vector<double> Cx_;
  // Column offsets and elimination tree of L: of the whole pattern (_full_)
  // and the ones in use (the nonzeros' after AnalyzeNonzeros).
  std::vector<int> Lp_full_, Parent_full_;
  std::vector<int> Lp_, Parent_, Lnz_, Pattern_, Flag_;
  std::vector<double> D_, Y_, work_;
  std::unique_ptr<int[]> Li_;      // Lp_full_[N] entries (not initialised)
  std::unique_ptr<double[]> Lx_;
  std::vector<signed char> sign_perm_;
  std::vector<int> Rp_;
  std::unique_ptr<int[]> Ri_;  // row patterns (AnalyzeNonzeros), topological order
  std::vector<int> origin_;   // C index -> value index
  // AnalyzeNonzeros: the nonzero entries of C per column (row, value index).
  std::vector<int> Np_, Ni_, Ns_;
  bool have_rows_ = false;         // Rp_/Ri_/Np_ hold AnalyzeNonzeros' patterns
  bool tree_of_nonzeros_ = false;  // Parent_ is not the whole pattern's
  int replaced_[2] = {0, 0}, wrong_sign_[2] = {0, 0};  // last FactorSigned: + side, − side
};

}  // namespace steplab::qp

#endif  // STEPLAB_QP_SPARSE_LDL_H_
