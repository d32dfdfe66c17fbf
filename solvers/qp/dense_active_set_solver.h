// steplab's dense convex QP solver: the dual active-set method of Goldfarb
// and Idnani ("A numerically stable dual method for solving strictly convex
// quadratic programs", Math. Programming 27, 1983), on Eigen dense matrices,
// for small QPs (the 5-variable step adapter, condensed MPC problems):
//
//   minimise ½xᵀPx + qᵀx + r   subject to   l ≤ Ax ≤ u
//
// Equality rows (l = u) are added first and never dropped; a two-sided row
// gives two inequality sides, a free row none. The method keeps J = L⁻ᵀQ and
// the triangular R of the active normals, updated by Givens rotations when a
// constraint is added or dropped (O(n²) per change).
//
// Goldfarb–Idnani needs a positive definite Hessian. The solver factorises
// G = P + εI with ε = regularisation · max(1, max_j |P_jj|); if that
// Cholesky fails, P has an eigenvalue below −ε and the problem is rejected as
// non-convex (kInvalidProblem). To solve the problem with P itself (P only
// semidefinite, e.g. an LP), the regularised QP is solved in proximal-point
// iterations  x_{k+1} = argmin ½xᵀPx + qᵀx + ½ε‖x − x_k‖²  s.t. the constraints,
// each warm-started from the previous active set, until ε‖x_{k+1} − x_k‖∞
// (exactly the dual residual it leaves) is below eps_abs / 10. For positive
// definite P one or two iterations suffice.
//
// Warm start: the active set of the previous solve (or one given from duals)
// is tried first, in order, before the most violated constraint rule.
// Real time: after Setup, Solve allocates no heap memory.
#ifndef STEPLAB_QP_DENSE_ACTIVE_SET_SOLVER_H_
#define STEPLAB_QP_DENSE_ACTIVE_SET_SOLVER_H_

#include <Eigen/Dense>
#include <vector>

#include "model/qp_data.h"
#include "qp/qp_result.h"

namespace steplab::qp {

struct DenseActiveSetSettings {
  double eps_abs = 1e-6;          // primal feasibility and proximal (dual) tolerance
  int max_iter = 10000;           // active-set changes, over all proximal iterations
  int max_proximal_iter = 200;    // proximal-point iterations
  double regularisation = 1e-7;   // ε relative to max(1, max |P_jj|)
  bool warm_start = true;         // start from the previous active set
  int max_variables = 3000;       // larger problems are rejected (dense n×n, n×m storage)
  double time_limit_s = 0.0;      // 0: no limit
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
  void ClearWarmStart() { num_warm_ = 0; }
  int active_set_size() const { return q_; }

 private:
  struct Side {
    int row;
    double sign;  // +1: A_i x ≥ l_i (or equality), −1: −A_i x ≥ −u_i
  };
  bool Factorise();                       // G → L, J0 = L⁻ᵀ
  // One Goldfarb–Idnani run for gradient a_. Returns false if infeasible.
  bool RunDual(const model::QpData& qp, int* iterations, bool* limit);
  double Slack(const Side& s, const model::QpData& qp) const;
  void AddConstraint(const Side& s, double u_plus);
  void DropConstraint(int k);
  bool Violated(const Side& s, const model::QpData& qp, double* slack) const;

  DenseActiveSetSettings settings_;
  int n_ = -1, m_ = 0;
  double eps_reg_ = 0;
  Eigen::MatrixXd G_, L_, J0_, J_, R_, Ad_;  // Ad_ column i = A_iᵀ
  Eigen::VectorXd a_, x_, x_center_, d_, z_, r_, u_, ax_, az_, np_;
  std::vector<Side> active_, warm_;
  std::vector<unsigned char> is_active_lo_, is_active_up_;
  int q_ = 0, num_warm_ = 0;
  // Residual work vectors.
  Eigen::VectorXd y_, rax_, rpx_, raty_;
  double deadline_s_ = 0;
};

}  // namespace steplab::qp

// The model::Solver adapters (MakeSparseSolver, MakeDenseSolver).
#include "qp/qp_solvers.h"  // IWYU pragma: export

#endif  // STEPLAB_QP_DENSE_ACTIVE_SET_SOLVER_H_
