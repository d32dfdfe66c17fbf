// steplab's dense convex QP solver: the dual active-set method of Goldfarb
// and Idnani ("A numerically stable dual method for solving strictly convex
// quadratic programs", Math. Programming 27, 1983), on Eigen dense matrices,
// for small QPs (the 5-variable step adapter, condensed MPC problems):
//
//   minimise ½xᵀPx + qᵀx + r   subject to   l ≤ Ax ≤ u
//
// Equality rows (l = u) are added first and never dropped; a two-sided row
// gives two inequality sides, a free row none.
//
// Factorisation (range-space form of the method). With G = L Lᵀ (Cholesky)
// and the active normals N, the solver keeps only the q×q triangular R with
// RᵀR = (L⁻¹N)ᵀ(L⁻¹N), i.e. the R of the QR factorisation of L⁻¹N whose Q is
// never formed, and the transformed normals b_i = L⁻¹A_iᵀ of the rows it has
// used. Projections onto the active normals are computed with R and one
// re-orthogonalisation when cancellation makes it necessary (corrected
// semi-normal equations), so that a change of the active set costs O(nq)
// plus one triangular solve with L (O(n) when P is diagonal) and one sparse
// product with A, instead of O(n²) rotations of a dense n×n matrix.
//
// Hessian. If the Cholesky factorisation of P itself succeeds with every
// pivot above pd_tolerance times its diagonal entry, G = P and one run of the
// method solves the problem. Otherwise G = P + εI with
// ε = regularisation · max(1, max_j |P_jj|); if that Cholesky fails too, P
// has an eigenvalue below −ε and the problem is rejected as non-convex
// (kInvalidProblem). To solve the problem with P itself (P only
// semidefinite, e.g. an LP), the regularised QP is solved in proximal-point
// iterations  x_{k+1} = argmin ½xᵀPx + qᵀx + ½ε‖x − x_k‖²  s.t. the constraints,
// each warm-started from the previous active set, until ε‖x_{k+1} − x_k‖∞
// (exactly the dual residual it leaves) is below eps_abs / 10.
//
// Infeasibility is reported only with a verified Farkas certificate: when no
// step can reduce a violated side p (its normal depends on the active ones,
// n_p = N r, with r ≤ 0 on the inequalities), the ray λ = (1 on p, −r on W)
// is turned into row duals y and checked on the original data,
// ‖Aᵀy‖∞ ≤ eps_infeasible·‖y‖∞ and uᵀy⁺ − lᵀy⁻ < −eps_infeasible·‖y‖∞ (a
// component of y against an infinite bound disqualifies it). A failed check
// (a degenerate, ill-conditioned G misjudging a dependency) restarts the run
// cold, in the proximal path with ε ×100 per retry (at most
// kMaxInfeasibleRetries), and otherwise gives kNumericalFailure.
//
// Caching across solves: L is kept while P's pattern and values are
// unchanged (compared entry by entry, O(nnz)), and b_i while row i of A is
// (O(nnz(A)) per solve); a controller whose P is constant between ticks pays
// for one factorisation.
//
// Warm start: the active set of the previous solve (or one given from duals)
// is installed at once -- its normals are appended to R in order (equalities
// first), skipping linearly dependent ones, the multipliers of the
// equality-constrained minimiser are computed, and the inequality with the
// most negative multiplier is dropped until all are nonnegative -- which is a
// dual-feasible start for the method; then the most violated constraint rule
// continues. A kept factorisation is reused rather than rebuilt: the kept set
// alone is followed parametrically (Homotopy); a set given from duals is
// reached from it by structural drops and appends (InstallTarget); a
// horizon shift (SetWarmStartShift) is applied to it first. Real time: after
// Setup, Solve allocates no heap memory.
#ifndef STEPLAB_QP_DENSE_ACTIVE_SET_SOLVER_H_
#define STEPLAB_QP_DENSE_ACTIVE_SET_SOLVER_H_

#include <Eigen/Dense>
#include <vector>

#include "model/qp_data.h"
#include "qp/qp_result.h"

namespace steplab::qp {

struct DenseActiveSetSettings {
  double eps_abs = 1e-6;         // primal feasibility and proximal (dual) tolerance
  int max_iter = 10000;          // active-set changes, over all proximal iterations
  int max_proximal_iter = 200;   // proximal-point iterations
  double regularisation = 1e-7;  // ε relative to max(1, max |P_jj|)
  double pd_tolerance = 1e-9;    // P itself is used when every Cholesky pivot > this · P_jj
  double eps_infeasible = 1e-9;  // tolerance of the Farkas certificate (original data)
  bool warm_start = true;        // start from the previous active set
  int max_variables = 3000;      // larger problems are rejected (dense n×n, n×m storage)
  double time_limit_s = 0.0;     // 0: no limit
  int verbose = 0;
};

class DenseActiveSetSolver {
 public:
  DenseActiveSetSolver() = default;
  explicit DenseActiveSetSolver(const DenseActiveSetSettings& s) : settings_(s) {}
  void set_settings(const DenseActiveSetSettings& s) { settings_ = s; }
  const DenseActiveSetSettings& settings() const { return settings_; }

  // Sizes the workspace for qp's dimensions. Throws std::invalid_argument on
  // inconsistent data (model::ValidateQpData) or n > max_variables.
  void Setup(const model::QpData& qp);
  bool is_setup() const { return n_ >= 0; }

  // Solves qp (same n and m as Setup, else std::invalid_argument).
  model::SolveStatus Solve(const model::QpData& qp, QpResult* result);

  // Replaces the remembered active set by the rows where |y_i| > 0 (side
  // from the sign, the layer's convention). y must have m entries.
  void SetWarmStartFromDuals(const Eigen::VectorXd& y);
  // The next Solve's problem continues the last one's, shifted (an MPC
  // horizon moved on by a sample): row i of the next problem continues row
  // row_from[i] of the last (−1: none; m entries, lowered rows), variable j
  // continues variable column_from[j] (−1: a new one; n entries, distinct).
  // When P is diagonal and reads the same on the continued variables, the
  // kept factorisation follows the shift instead of being rebuilt: the
  // continued active sides keep their place, R is downdated by the rows of
  // the variables that end (O(q²) each), and every continued side whose new
  // normal differs from its continued one is dropped (and re-appended when
  // the duals given to SetWarmStartFromDuals name it, or it is an
  // equality). Otherwise the next solve installs the given duals' (or its
  // own) active set from scratch. Throws std::invalid_argument on bad sizes.
  void SetWarmStartShift(const std::vector<int>& row_from, const std::vector<int>& column_from);
  void ClearWarmStart() {
    num_warm_ = 0;
    keep_active_ = false;
    install_target_ = false;
    shift_pending_ = false;
  }
  int active_set_size() const { return q_; }
  // Active sides the last solve's shift carried over with their
  // factorisation (0: it had no shift, or could not apply it).
  int shift_continued() const { return shift_continued_; }
  // Cold restarts after an infeasibility claim without a certificate.
  static constexpr int kMaxInfeasibleRetries = 3;

 private:
  struct Side {
    int row;
    double sign;  // +1: A_i x ≥ l_i (or equality), −1: −A_i x ≥ −u_i
  };
  // Copies P's and A's values into the dense workspace, refactorising G and
  // invalidating transformed normals only where the values changed. Returns
  // false (with result->message set) for non-finite data or non-convex P.
  bool UpdateData(const model::QpData& qp, QpResult* result);
  // L_ ← Cholesky factor of G = P + eps I; false if a pivot is not positive
  // (eps > 0) or not above pd_tolerance times its diagonal entry (eps = 0).
  bool Factorise(const model::SparseMatrix& P, double eps);
  void SolveL(double* v) const;   // v ← L⁻¹ v
  void SolveLt(double* v) const;  // v ← L⁻ᵀ v
  const double* Normal(int row);  // b_row = L⁻¹ A_rowᵀ (computed once per values)
  // One Goldfarb–Idnani run for gradient a_. Returns false if no step can
  // reduce a violated side; certified_ then says whether the ray passed
  // IsFarkasCertificate (y_ holds it).
  bool RunDual(const model::QpData& qp, int* iterations, bool* limit);
  // Fills y_ (row duals, the layer's sign convention) from the ray of a
  // violated side p whose normal is B_W r_ and checks the Farkas conditions
  // on qp's original data (rpx_ ← Aᵀy).
  bool IsFarkasCertificate(const model::QpData& qp, const Side& p);
  // v ← B_Wᵀ b, rt ← R⁻ᵀ v, r ← R⁻¹ rt, w ← b − B_W r (one correction if
  // cancellation). Returns ‖w‖. first_pass_done: rt_ already holds
  // R⁻ᵀ B_Wᵀ (sign·b).
  double Project(const double* b, double sign, bool first_pass_done = false);
  bool TryAppend(const Side& s);  // structural add (no primal step); false if dependent
  void Append(const Side& s, double rho, double u_plus);  // R column [rt_; rho]
  void ComputeMultipliers(const model::QpData& qp);  // u of the equality-constrained minimiser of W
  void ComputePrimal();                              // x from u
  void DropNegativeMultipliers(const model::QpData& qp);  // until u ≥ 0 on W's inequalities
  // Parametric warm start from the kept active set and the previous x (the
  // online active set strategy of qpOASES: Ferreau, Bock, Diehl, Int. J.
  // Robust Nonlinear Control 18, 2008): the QP data move linearly from ones
  // for which the previous point is optimal to the new ones, with an
  // active-set change wherever a multiplier reaches zero or a side its bound.
  // Returns false (W still a valid start) if it cannot finish.
  bool Homotopy(const model::QpData& qp, int* iterations);
  double Slack(const Side& s, const model::QpData& qp) const;
  void DropConstraint(int k);
  bool Violated(const Side& s, const model::QpData& qp, double* slack) const;

  DenseActiveSetSettings settings_;
  int n_ = -1, m_ = 0;
  double eps_reg_ = 0, diag_max_ = 1;
  bool factor_valid_ = false, diagonal_ = false, pattern_cached_ = false;
  // R_, BW_ and active_ still factorise the last active set for the current
  // L: the next run may start from it without re-installing it.
  bool keep_active_ = false;
  // warm_ was given (SetWarmStartFromDuals) as the next solve's starting
  // active set: reached from the kept one by structural drops and appends.
  bool install_target_ = false;
  bool IsWarmCandidate(const Side& w,
                       const model::QpData& qp) const;  // an inequality with a finite bound
  // The kept active set becomes warm_'s (its equalities stay): the sides it
  // does not name are dropped at once (DropSides), the missing ones appended
  // (skipping dependent normals). No primal steps.
  void InstallTarget(const model::QpData& qp);
  void DropSides();  // removes the sides j with drop_mask_[j] from W, R and BW_
  // SetWarmStartShift's maps, applied to the kept active set; false (the
  // caller installs from scratch) if they cannot be.
  bool shift_pending_ = false;
  int shift_continued_ = 0;
  std::vector<int> shift_row_from_, row_to_, shift_col_from_;
  std::vector<unsigned char> col_used_;
  Eigen::MatrixXd BW_shift_;  // B_W in the shifted coordinates, swapped with BW_
  bool ApplyShift(const model::QpData& qp);
  bool Downdate(const double* d);  // RᵀR ← RᵀR − ddᵀ (d: q entries); false if singular
  // Starts from the kept active set, its changed normals re-appended; false
  // if there is none to keep.
  bool RefreshActiveSet(const model::QpData& qp);
  Eigen::MatrixXd L_, R_, Ad_, B_;  // Ad_ column i = A_iᵀ, B_ column i = L⁻¹A_iᵀ
  Eigen::MatrixXd BW_;              // column j = sign_j · b_{row_j} of active side j
  // A x computed as a dense product over the rows with several entries in
  // Setup's pattern (Ad_multi_ column k = A_{multi_rows_[k]}ᵀ) and one
  // multiplication per single-entry row (variable bounds).
  Eigen::MatrixXd Ad_multi_;
  Eigen::VectorXd multi_out_, single_value_;
  std::vector<int> multi_rows_, multi_pos_, single_col_;  // single_col_ −1: several entries
  bool split_valid_ = false;
  void ProductA(const double* x, double* out);              // out = A x
  Eigen::VectorXd l_diag_;                                  // L's diagonal
  std::vector<int> p_outer_, p_inner_, a_outer_, a_inner_;  // cached patterns
  std::vector<double> p_values_, a_values_;
  bool a_cache_finite_ = false;  // a_values_ holds finite values only
  std::vector<unsigned char> b_valid_;
  Eigen::VectorXd a_, at_, x_, x_center_, w_, z_, v_, rt_, r_, u_, ax_, az_;
  Eigen::VectorXd x0_, u0_, s0_lo_, s0_up_;  // homotopy start point and slacks
  std::vector<Side> active_, warm_, reinstall_;
  std::vector<unsigned char> is_active_lo_, is_active_up_;
  std::vector<unsigned char> is_target_lo_, is_target_up_, drop_mask_;  // InstallTarget's marks
  std::vector<int> old_index_, rot_row_;  // DropSides' compaction and rotations (rows r−1, r)
  std::vector<double> rot_c_, rot_s_;
  int q_ = 0, num_warm_ = 0;
  // Residual work vectors.
  Eigen::VectorXd y_, rax_, rpx_, raty_;
  double deadline_s_ = 0;
  bool certified_ = false;
  Eigen::VectorXd farkas_y_;  // the last certificate checked (row duals)
  double farkas_aty_ = 0, farkas_support_ = 0, farkas_norm_ = 0;  // its test values
};

}  // namespace steplab::qp

// The model::Solver adapters (MakeSparseSolver, MakeDenseSolver).
#include "qp/qp_solvers.h"  // IWYU pragma: export

#endif  // STEPLAB_QP_DENSE_ACTIVE_SET_SOLVER_H_
