// steplab's primal-dual active-set QP solver (PDAS) for convex QPs
//
//   minimise ½xᵀPx + qᵀx + r   subject to   l ≤ Ax ≤ u
//
// that are mostly variable bounds with a sparse P (the IS-MPC `offset`
// formulation: 214 variables, 214 bound rows, 16 other rows at C = 100).
// PDAS (Bergounioux, Ito, Kunisch, SIAM J. Control Optim. 37 (1999) 1176;
// Hintermüller, Ito, Kunisch, SIAM J. Optim. 13 (2002) 865) is a semismooth
// Newton method on the complementarity function y − max(0, y + c(Ax − u)):
// guess the active sides, solve the equality-constrained QP they define,
// take as the new guess
//   upper side of row i active  iff  (inactive and A_i x > u_i) or (active and y_i > 0)
// (lower side likewise), and stop when the guess repeats: the point then
// satisfies the KKT conditions exactly (up to the linear solve). From a
// guess close to the answer (the last tick's, shifted) few iterations are
// needed.
//
// Rows. Setup splits them into variable bounds (rows with one structural
// entry, merged per variable after dividing by the coefficient: the
// tightest side of each is the variable's bound) and general rows; a row
// with no entries is ignored; equalities (l = u) and fixed variables
// (merged lb = ub) are always active, free rows never.
//
// Linear algebra. One KKT pattern over n + m_general, the upper triangle of
// [P, A_gᵀ; A_g, 0], analysed once per structure by SparseLdl (AMD, symbolic).
// Per iteration, for the current guess: a fixed variable's row and column
// are masked to the identity (x_j = its bound, P_{:,j} x_j moved to the
// right-hand side), an inactive general row is masked to −1 on the diagonal
// (its multiplier is 0), an active one keeps its entries. SparseLdl then
// factorises only the nonzeros of the masked matrix (FactorSignedNonzeros:
// their elimination tree grown during the factorisation, one pass, no
// allocation), with signed dynamic regularisation (+ for variables, − for
// rows; dependent active rows or a semidefinite P_FF give a tiny pivot that
// is replaced) and iterative
// refinement against the unregularised masked system. Bound multipliers
// follow from stationarity, z = −(Px + q + A_gᵀy_g) on the fixed variables.
//
// Convexity. P + ρI (ρ = 1e-7 · max(1e-8, max |P_jj|)) is factorised as the
// sparse solver does; a non-positive pivot rejects the problem
// (kInvalidProblem, "not positive semidefinite"). check_convexity = 1 (the
// default) does so on the first Solve after Setup and whenever a KKT
// factorisation's inertia says P is not convex where PDAS looks: with the
// signed factorisation (+ variables, − rows) a variable pivot of the wrong
// sign beyond roundoff (SparseLdl::wrong_sign_pivots, not merely a tiny
// replaced one: semidefinite P_FF, dependent rows) means P_FF is not
// positive semidefinite on the null space of the active rows (Sylvester),
// so the full check runs (at most once per Solve: P is fixed within one).
// Not seen by 1: a negative direction inside the variables fixed at every
// guess of a Solve (masked out of each factorisation), or one absorbed by
// replaced row pivots (active rows dependent on the free variables);
// check_convexity = 2 checks every Solve whose P values changed (~35–60
// µs per IS-MPC tick), 0 never.
//
// Guaranteed answer. PDAS can cycle when P is not an M-matrix, and a guess
// may give a singular system (dependent rows, an LP). After max_iter
// iterations, a repeated (cycling) guess, a non-finite point, inconsistent
// merged bounds, a time-limit hit or final qpbenchmark residuals (on the
// original data) above eps_abs, the QP is solved by the sparse interior-point
// solver (sparse_ipm_solver.h) instead: QpResult::detail names the reason
// and the fallback, fallbacks() counts them, fell_back() says whether the
// last Solve did. Infeasible and unbounded problems are therefore reported
// by the interior-point solver's certificates (kPrimalInfeasible,
// kDualInfeasible).
//
// Warm start (warm_start = true): the first guess is, in this order, the
// sides given by SetWarmStartFromDuals (signs of y, the layer's convention:
// y > 0 upper, y < 0 lower), the last solve's final sides mapped by
// SetWarmStartShift, or the last solve's final sides; cold: equalities and
// fixed variables only.
//
// Real time: after Setup, Solve allocates no heap memory unless it falls
// back to the interior-point solver for the first time on this structure
// (its Setup) or rejects the problem.
#ifndef STEPLAB_QP_PRIMAL_DUAL_ACTIVE_SET_SOLVER_H_
#define STEPLAB_QP_PRIMAL_DUAL_ACTIVE_SET_SOLVER_H_

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <vector>

#include "model/qp_data.h"
#include "qp/qp_result.h"
#include "qp/sparse_ipm_solver.h"
#include "qp/sparse_ldl.h"

namespace steplab::qp {

struct PdasSettings {
  double eps_abs = 1e-6;        // final primal, dual residual and gap (original data)
  int max_iter = 50;            // PDAS iterations (factorisations) before the fallback
  bool warm_start = true;       // start from the given duals' / last solve's sides
  double time_limit_s = 0.0;    // 0: no limit (the fallback gets what is left)
  // Signed dynamic regularisation of the KKT factorisation: a pivot with
  // the wrong sign or below pivot_tolerance in magnitude becomes ±pivot_delta.
  double pivot_tolerance = 1e-12;
  double pivot_delta = 1e-8;
  // LDLᵀ of P + ρI: 1 = on the first Solve after Setup and whenever a KKT
  // factorisation has a variable pivot of the wrong sign (P not convex on
  // the free subspace; see "Convexity" above for what it misses; free when
  // P is convex), 2 = on every Solve whose P values differ from the last
  // ones found convex, 0 = never. 2 costs ~35 µs (C = 100) to ~60 µs
  // (C = 160) per IS-MPC tick (P's values change every tick: ~30 % of a
  // warm solve); the interior-point fallback checks anyway.
  int check_convexity = 1;
  int refinement_iterations = 5;  // against the unregularised system (when pivots were replaced)
  int verbose = 0;                // 1: one line per iteration on stdout
};

class PrimalDualActiveSetSolver {
 public:
  PrimalDualActiveSetSolver() = default;
  explicit PrimalDualActiveSetSolver(const PdasSettings& settings) : settings_(settings) {}
  PrimalDualActiveSetSolver(PrimalDualActiveSetSolver&&) = default;
  PrimalDualActiveSetSolver& operator=(PrimalDualActiveSetSolver&&) = default;

  void set_settings(const PdasSettings& s) { settings_ = s; }
  const PdasSettings& settings() const { return settings_; }

  // Splits the rows, analyses the KKT pattern of `qp` (P, A) and sizes the
  // workspace. Throws std::invalid_argument on inconsistent data
  // (model::ValidateQpData).
  void Setup(const model::QpData& qp);
  bool is_setup() const { return n_ >= 0; }

  // Solves `qp`, which must have Setup's pattern (else std::invalid_argument).
  model::SolveStatus Solve(const model::QpData& qp, QpResult* result);

  // The next Solve starts from the sides of these duals (m entries, the
  // layer's convention; zero = inactive), if warm_start is on.
  void SetWarmStartFromDuals(const Eigen::VectorXd& y);
  // The next Solve continues the last one shifted (model::Solver::
  // SetWarmStartShift): row i starts with the final side of row row_from[i]
  // (−1: inactive). column_from is checked, not needed (sides are per row).
  void SetWarmStartShift(const std::vector<int>& row_from, const std::vector<int>& column_from);

  long fallbacks() const { return fallbacks_; }  // since construction
  bool fell_back() const { return fell_back_; }   // in the last Solve
  int num_general_rows() const { return mg_; }
  int kkt_size() const { return kkt_.size(); }

 private:
  enum Start : unsigned char { kStartCold, kStartLast, kStartGiven };

  bool PatternMatches(const model::QpData& qp) const;
  bool CheckConvexity(const model::QpData& qp, QpResult* result, bool forced);
  bool MergeBounds(const model::QpData& qp);
  void InitialSides(const model::QpData& qp);
  void CompactP(const model::QpData& qp);
  void FillKkt(const model::QpData& qp);
  void UpdateKkt(const model::QpData& qp);
  void FillRhs(const model::QpData& qp);
  bool SolveKkt();
  void Multipliers(const model::QpData& qp);
  bool UpdateSides(const model::QpData& qp);  // returns whether anything changed
  void SidesFromDuals(const Eigen::VectorXd& y, double threshold, std::vector<signed char>* side) const;
  std::uint64_t SidesHash() const;
  void WriteResult(const model::QpData& qp, QpResult* result);
  model::SolveStatus Fallback(const model::QpData& qp, QpResult* result, const char* detail,
                              double remaining_s);

  PdasSettings settings_;
  int n_ = -1, m_ = 0, mg_ = 0;
  std::vector<int> P_outer_, P_inner_, A_outer_, A_inner_;  // Setup's pattern

  // Rows: kind per row, and for bound rows the variable and A value index.
  enum RowKind : unsigned char { kEmpty, kBound, kGeneral };
  std::vector<unsigned char> row_kind_;
  std::vector<int> row_var_, row_entry_, general_of_row_, row_of_general_;
  // Bound rows per variable (CSR over variables).
  std::vector<int> var_rows_ptr_, var_rows_;
  // Merged bounds per Solve and the rows giving them (−1: infinite).
  Eigen::VectorXd lb_, ub_;
  std::vector<int> lb_row_, ub_row_;

  // KKT (upper triangle, CSC over n + mg): where P's and A_g's entries go.
  std::vector<int> K_ptr_, K_idx_, K_of_P_, K_of_A_, K_diag_;
  std::vector<double> K_val_;
  std::vector<signed char> K_sign_;
  SparseLdl kkt_;

  // Sides: per variable (−1 lower, 0 free, +1 upper, 2 fixed: lb = ub) and
  // per general row (−1, 0, +1, 2 equality); rhs values of the fixed sides.
  std::vector<signed char> var_side_, row_side_;
  Eigen::VectorXd xfix_;  // bound value of each fixed variable (0 when free)
  // Final sides per row of A (the layer's), for warm starts, and the start.
  std::vector<signed char> final_side_, start_side_, shift_tmp_;
  Start start_ = kStartCold;
  int changes_ = 0, last_replaced_ = 0;  // of the last iteration (verbose log)
  bool inertia_wrong_ = false;  // last KKT factorisation: a variable pivot < 0 (SolveKkt)

  // Iterate: KKT solution (x, y_g), rhs, refinement work, products.
  Eigen::VectorXd rhs_, sol_, res_, corr_;
  Eigen::VectorXd x_, yg_, z_, px_, aty_, agx_;  // agx_: A_g x
  Eigen::VectorXd y_full_, ax_, aty_r_;  // result duals (m) and residual products
  std::vector<int> P_diag_;              // index of P_jj in P's values (−1: none)
  // CompactP (per Solve): the nonzero off-diagonal entries of P (indices),
  // and per variable the ones it is in. UpdateKkt: A entries per general
  // row, the column of each entry of P and A; −q − P x_fixed and A_g
  // x_fixed; the variables and rows whose sides the last UpdateSides changed.
  std::vector<int> pc_src_, var_P_ptr_, var_P_, var_P_next_, P_col_, gen_ptr_, gen_e_, A_col_;
  int num_pc_ = 0;
  Eigen::VectorXd acc_, racc_;
  std::vector<int> changed_vars_, changed_rows_;
  int num_changed_vars_ = 0, num_changed_rows_ = 0;
  std::vector<std::uint64_t> history_;          // hashes of the guesses of this Solve

  // Convexity check: P + ρI, and the P values last checked.
  std::vector<int> C_ptr_, C_idx_, C_of_P_, C_diag_;
  std::vector<double> C_val_, P_checked_;
  bool P_checked_valid_ = false;
  SparseLdl psd_;
  std::vector<signed char> psd_sign_;  // +1 per variable (FactorSigned)

  // Fallback (set up on its first use for this structure).
  std::unique_ptr<SparseIpmSolver> fallback_;
  bool fallback_setup_ = false;
  long fallbacks_ = 0;
  bool fell_back_ = false;
};

}  // namespace steplab::qp

#endif  // STEPLAB_QP_PRIMAL_DUAL_ACTIVE_SET_SOLVER_H_
