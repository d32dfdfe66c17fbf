// steplab's sparse convex QP solver: a primal-dual interior-point method
// (Mehrotra predictor-corrector, Mehrotra 1992; Wright, "Primal-Dual
// Interior-Point Methods", SIAM 1997, ch. 10 and 11 for the QP form) for
//
//   minimise ½xᵀPx + qᵀx + r   subject to   l ≤ Ax ≤ u
//
// with P ⪰ 0 given as its upper triangle (model::QpData). Each row is free
// (both sides infinite: ignored), an equality (l = u), or one- or two-sided
// with a slack and a multiplier per finite side. Every iteration solves the
// regularised quasi-definite KKT system
//
//   [ P + ρI        Aᵀ        ] [Δx]   [r_x]
//   [ A       −(W⁻¹ + δI)     ] [Δy] = [r_y]
//
// in a reduced form: free rows drop out, and the short inequality rows (by
// default the single-entry rows: variable bounds), E, are eliminated into the (1,1) block, Δy_E =
// W̃_E (A_E Δx − r_E) with W̃ = (W⁻¹ + δI)⁻¹, leaving
//
//   [ P + ρI + A_EᵀW̃_E A_E    A_Kᵀ        ] [Δx  ]   [r_x + A_EᵀW̃_E r_E]
//   [ A_K                −(W_K⁻¹ + δI)    ] [Δy_K] = [r_K             ]
//
// for the kept rows K (equalities, long rows), which is still quasi-definite.
// Which rows are eliminated depends on the pattern and on the row types
// given to Setup only; a row that changes type later is still handled
// (an eliminated equality gets W̃ = 1/δ). It is factorised by sparse LDLᵀ
// (sparse_ldl.h: AMD ordering and symbolic analysis once in Setup, the
// ordering of the entries nonzero in Setup's QP when its pattern holds many
// exact zeros; per Solve the elimination tree of that Solve's nonzeros;
// numeric refactorisation per iteration), with iterative refinement against the
// full unregularised system. Entries that are exactly zero (a pattern shared
// by many QPs, as a controller's, holds many) cost nothing in the
// factorisation, the products or the scaling: Solve keeps a copy of A's and
// of P's nonzeros. The data are equilibrated by Ruiz
// scaling (Ruiz 2001, as in OSQP, Stellato et al. 2020) plus a cost scaling;
// tolerances are checked on the unscaled residuals of qp_kernels.h.
// Infeasibility is detected from the iterates (Farkas certificates, as in
// OSQP / Banjac et al. 2019): a y with Aᵀy ≈ 0 and uᵀy⁺ − lᵀy⁻ < 0 proves
// primal infeasibility, an x with Px ≈ 0, qᵀx < 0 and Ax in the recession cone
// of [l, u] dual infeasibility (unbounded objective).
//
// Real time: after Setup, Solve allocates no heap memory (tests/qp prove it
// with a counting allocator) unless the problem is rejected.
#ifndef STEPLAB_QP_SPARSE_IPM_SOLVER_H_
#define STEPLAB_QP_SPARSE_IPM_SOLVER_H_

#include <vector>

#include "model/qp_data.h"
#include "qp/qp_kernels.h"
#include "qp/qp_result.h"
#include "qp/sparse_ldl.h"

namespace steplab::qp {

struct SparseIpmSettings {
  double eps_abs = 1e-6;         // absolute tolerance on primal, dual residual and gap
  double eps_rel = 0.0;          // relative tolerance (times the ResidualScales)
  double eps_infeasible = 1e-9;  // tolerance of the infeasibility certificates
  int max_iter = 200;
  double time_limit_s = 0.0;     // 0: no limit
  // Static ρ and δ of the KKT system (scaled data); an inequality row's δ is
  // at most 1e-2 of its s/z.
  double regularisation = 1e-9;
  int scaling_iterations = 10;   // Ruiz iterations, 0: no scaling
  int refinement_iterations = 10;     // at most; see refinement_tolerance
  double refinement_tolerance = 1e-10;  // stop at ‖residual‖∞ ≤ tol·‖rhs‖∞ (weighted)
  // Inequality rows (and rows with a single entry) with at most this many
  // entries are eliminated into the (1,1) block of the KKT system; 0: none.
  // Longer rows cost accuracy on degenerate LPs (Maros–Meszaros QRECIPE,
  // QSC205 fail with 16) and gain little once exact zeros are skipped.
  int eliminate_max_row_entries = 1;
  bool check_convexity = true;   // LDLᵀ of P + ρ_c I before solving
  // Try the active-set solution on the way (Polish): ~25 % fewer iterations
  // on IS-MPC, but its exact (on-the-boundary) solutions change closed-loop
  // runs within the tolerances, and the truncated-tail nominal walk on the
  // physical plant then meets an infeasible QP (tests/ismpc/closed_loop_test).
  bool polish = false;
  int verbose = 0;               // 1: one line per iteration on stdout
};

class SparseIpmSolver {
 public:
  SparseIpmSolver() = default;
  explicit SparseIpmSolver(const SparseIpmSettings& settings) : settings_(settings) {}

  void set_settings(const SparseIpmSettings& s) { settings_ = s; }
  const SparseIpmSettings& settings() const { return settings_; }

  // Symbolic work for the sparsity pattern of `qp` (P, A), sizes the
  // workspace. Throws std::invalid_argument on inconsistent dimensions or a
  // P that is not an upper triangle (model::ValidateQpData).
  void Setup(const model::QpData& qp);
  bool is_setup() const { return n_ >= 0; }

  // Solves `qp`, which must have the pattern given to Setup (else
  // std::invalid_argument). A non-convex P gives kInvalidProblem with
  // result->message saying so; NaN in the values gives kInvalidProblem too.
  model::SolveStatus Solve(const model::QpData& qp, QpResult* result);

  long kkt_factor_nonzeros() const { return kkt_.factor_nonzeros(); }
  long kkt_factor_entries() const { return kkt_.factor_entries(); }  // of the last factor
  int kkt_size() const { return kkt_.size(); }

 private:
  enum RowType : unsigned char { kFree, kLower, kUpper, kBoth, kEqual };

  bool PatternMatches(const model::QpData& qp) const;
  void CompactP(const model::QpData& qp);
  void Scale(const model::QpData& qp);
  void ProductP(const double* x, double* out) const;  // out = P̄ x (compact P̄)
  bool CheckConvexity(QpResult* result);
  void Residuals();
  double RowRegularisation(double reg, int i) const;
  void FillKkt(double reg, bool magnitudes);
  bool FactorKkt(double reg);
  void SolveKkt(const double* rhs, double* sol, bool refine = true);
  void SolveReduced(const double* rhs, double* sol);  // full layout in and out
  void NewtonDirection(bool refine);
  double StepToBoundary() const;
  void Unscale(const Eigen::VectorXd& x, const Eigen::VectorXd& y);
  bool Converged(const model::QpResiduals& res, const ResidualScales& scales) const;
  bool Polish(const model::QpData& qp, model::QpResiduals* res, ResidualScales* scales);
  bool PrimalInfeasible(const model::QpData& qp);
  bool IsFarkasCertificate(const Eigen::VectorXd& v, const double* atv);
  bool DualInfeasible(const model::QpData& qp);

  SparseIpmSettings settings_;
  int n_ = -1, m_ = 0;
  // Pattern seen at Setup.
  std::vector<int> P_outer_, P_inner_, A_outer_, A_inner_;
  model::SparseMatrix Aw_;  // scaled copy of A (same pattern as the input)
  // The nonzeros of P's upper triangle (CSC, in P's order; Pc_src_: index
  // in P, Kpc_pos_ / Cpc_pos_: position in K / in P + ρ_c I), scaled in
  // place by Scale. Rebuilt only when the nonzeros move (CompactP): a
  // controller's pattern holds many exact zeros (IS-MPC offset formulation:
  // P's footstep arrow, 548 nonzeros among 3452 stored entries at C = 100).
  std::vector<int> Pc_ptr_, Pc_idx_, Pc_src_, Kpc_pos_, Cpc_pos_;
  std::vector<double> Pc_val_;
  int num_pc_ = -1;  // nonzeros in the compact copy; −1: not built

  // Reduced KKT pattern (upper triangle; x, then the kept rows) and where
  // each input value goes (K_of_A_ is −1 for entries of rows not kept).
  std::vector<int> K_ptr_, K_idx_, K_of_P_, K_of_A_, K_diag_;
  std::vector<double> K_val_;
  std::vector<int> kept_rows_;                  // row of each kept KKT row
  std::vector<unsigned char> eliminated_;       // per row of A
  std::vector<int> E_ptr_, E_col_, E_val_;      // eliminated rows, row-wise (A value index)
  std::vector<int> E_pair_ptr_, E_pair_pos_;    // per eliminated row: K positions of its pairs
  Eigen::VectorXd w_elim_;                      // W̃ of the rows in the factorisation
  // The nonzeros of the scaled A in rows that are not free, per Solve (the
  // products of the iterations): CSC, and the eliminated rows row-wise.
  std::vector<int> Ac_ptr_, Ac_idx_, Ac_src_, Ec_ptr_, Ec_col_;  // Ac_src_: index in A
  std::vector<double> Ac_val_, Ec_val_;
  CscView Ac_;
  Eigen::VectorXd red_;                         // reduced right-hand side / solution
  SparseLdl kkt_;
  std::vector<signed char> kkt_sign_;  // +1 for x, −1 for y pivots
  double reg_used_ = 0;
  // P + ρ_c I for the convexity check.
  std::vector<int> C_ptr_, C_idx_, C_of_P_, C_diag_;
  std::vector<double> C_val_;
  SparseLdl psd_;
  std::vector<signed char> psd_sign_;  // +1: every pivot of P + ρ_c I

  // Scaling: x = D x̄, y = E ȳ / c.
  Eigen::VectorXd D_, E_, col_norm_, row_norm_;  // (Scale: the Ruiz factors of a pass)
  Eigen::VectorXd col_norm_p_, col_norm_a_, row_norm_a_;  // Ruiz: ∞-norms of P's, A's entries
  double cost_scale_ = 1;
  Eigen::VectorXd qs_, ls_, us_;
  std::vector<unsigned char> type_;
  Eigen::VectorXd row_on_;  // 0 for free rows (their A entries are masked)
  int num_pairs_ = 0;       // complementarity pairs
  // Per Solve: the rows that are not free (the only ones the iterations
  // visit), the eliminated rows that are not free / free, and the K
  // positions of the kept rows' nonzeros of Ac_ (Kac_src_: index in Ac_).
  std::vector<int> con_rows_, elim_rows_, elim_free_rows_, Kac_pos_, Kac_src_;
  int num_con_ = 0, num_elim_ = 0, num_elim_free_ = 0, num_kac_ = 0;

  // Iterate (scaled) and its direction.
  Eigen::VectorXd x_, y_, sl_, zl_, su_, zu_;
  Eigen::VectorXd dx_, dy_, dsl_, dzl_, dsu_, dzu_;
  Eigen::VectorXd ax_, adx_, px_, aty_, rd_, rl_, ru_, w_, kdiag_true_;
  Eigen::VectorXd rcl_, rcu_, rhs_, sol_, res_, corr_, kv_, tmp_m_;
  Eigen::VectorXd wref_;  // row weights of the refinement's residual norm
  double mu_ = 0;
  // Polishing: guessed active side per row (−1 lower, +1 upper), the
  // polished multipliers, whether rows are masked by row_on_ in SolveKkt.
  std::vector<signed char> active_, pol_side_;
  Eigen::VectorXd pol_y_;
  bool masked_ = false, polish_failed_ = false;
  double last_alpha_ = 0, last_sigma_ = 0;  // for the verbose log
  // Unscaled point and products.
  Eigen::VectorXd xu_, yu_, axu_, pxu_, atyu_;
  Eigen::VectorXd best_x_, best_y_;
};

}  // namespace steplab::qp

// The model::Solver adapters (MakeSparseSolver, MakeDenseSolver).
#include "qp/qp_solvers.h"  // IWYU pragma: export

#endif  // STEPLAB_QP_SPARSE_IPM_SOLVER_H_
