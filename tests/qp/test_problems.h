// Small QPs with known solutions and random convex QPs for the QP tests.
#ifndef STEPLAB_TESTS_QP_TEST_PROBLEMS_H_
#define STEPLAB_TESTS_QP_TEST_PROBLEMS_H_

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "model/qp_data.h"

namespace steplab::qp::testing {

inline model::SparseMatrix Sparse(int rows, int cols, const std::vector<Eigen::Triplet<double>>& t) {
  model::SparseMatrix M(rows, cols);
  M.setFromTriplets(t.begin(), t.end());
  M.makeCompressed();
  return M;
}

constexpr double kInf = model::kInfinity;

// min ½(x1² + x2²) − x1 − x2  s.t.  x1 + x2 ≤ 1:  x = (½, ½), y = ½.
inline model::QpData InequalityQp() {
  model::QpData qp;
  qp.P = Sparse(2, 2, {{0, 0, 1.0}, {1, 1, 1.0}});
  qp.q = Eigen::Vector2d(-1, -1);
  qp.A = Sparse(1, 2, {{0, 0, 1.0}, {0, 1, 1.0}});
  qp.l = Eigen::VectorXd::Constant(1, -kInf);
  qp.u = Eigen::VectorXd::Constant(1, 1.0);
  return qp;
}

// min x1² + x2²  s.t.  x1 + x2 = 1, a free row x1 − x2 ∈ (−inf, inf):
// x = (½, ½), y = (−1, 0).
inline model::QpData EqualityQp() {
  model::QpData qp;
  qp.P = Sparse(2, 2, {{0, 0, 2.0}, {1, 1, 2.0}});
  qp.q = Eigen::Vector2d::Zero();
  qp.A = Sparse(2, 2, {{0, 0, 1.0}, {0, 1, 1.0}, {1, 0, 1.0}, {1, 1, -1.0}});
  qp.l = Eigen::Vector2d(1, -kInf);
  qp.u = Eigen::Vector2d(1, kInf);
  return qp;
}

// LP: min −x1 − x2 s.t. x1 + 2x2 ≤ 4, 3x1 + x2 ≤ 6, 0 ≤ x ≤ 10:
// x = (1.6, 1.2), objective −2.8, y = (0.4, 0.2, 0, 0).
inline model::QpData SmallLp() {
  model::QpData qp;
  qp.P = model::SparseMatrix(2, 2);
  qp.q = Eigen::Vector2d(-1, -1);
  qp.A = Sparse(4, 2, {{0, 0, 1}, {0, 1, 2}, {1, 0, 3}, {1, 1, 1}, {2, 0, 1}, {3, 1, 1}});
  qp.l = Eigen::Vector4d(-kInf, -kInf, 0, 0);
  qp.u = Eigen::Vector4d(4, 6, 10, 10);
  return qp;
}

// Two-sided rows and an objective constant: min ½‖x − c‖² + 3 with
// c = (2, −2, 0.5), −1 ≤ x ≤ 1: x = (1, −1, 0.5), y = (1, −1, 0), obj 4.
inline model::QpData BoxQp() {
  model::QpData qp;
  qp.P = Sparse(3, 3, {{0, 0, 1}, {1, 1, 1}, {2, 2, 1}});
  const Eigen::Vector3d c(2, -2, 0.5);
  qp.q = -c;
  qp.r = 3.0 + 0.5 * c.squaredNorm();
  qp.A = Sparse(3, 3, {{0, 0, 1}, {1, 1, 1}, {2, 2, 1}});
  qp.l = Eigen::Vector3d::Constant(-1);
  qp.u = Eigen::Vector3d::Constant(1);
  return qp;
}

// x ≥ 0 (bounds) and x1 + x2 ≤ −1: primal infeasible.
inline model::QpData PrimalInfeasibleQp() {
  model::QpData qp;
  qp.P = Sparse(2, 2, {{0, 0, 1}, {1, 1, 1}});
  qp.q = Eigen::Vector2d(1, 1);
  qp.A = Sparse(3, 2, {{0, 0, 1}, {0, 1, 1}, {1, 0, 1}, {2, 1, 1}});
  qp.l = Eigen::Vector3d(-kInf, 0, 0);
  qp.u = Eigen::Vector3d(-1, kInf, kInf);
  return qp;
}

// min −x1 − x2 s.t. x1 − x2 ≤ 0, x ≥ 0: d = (1, 1) is a recession
// direction with qᵀd = −2, so the objective is unbounded (dual infeasible).
inline model::QpData DualInfeasibleQp() {
  model::QpData qp;
  qp.P = model::SparseMatrix(2, 2);
  qp.q = Eigen::Vector2d(-1, -1);
  qp.A = Sparse(3, 2, {{0, 0, 1}, {0, 1, -1}, {1, 0, 1}, {2, 1, 1}});
  qp.l = Eigen::Vector3d(-kInf, 0, 0);
  qp.u = Eigen::Vector3d(0, kInf, kInf);
  return qp;
}

// P = diag(1, −1): not convex.
inline model::QpData NonConvexQp() {
  model::QpData qp;
  qp.P = Sparse(2, 2, {{0, 0, 1}, {1, 1, -1}});
  qp.q = Eigen::Vector2d(0, 0);
  qp.A = Sparse(2, 2, {{0, 0, 1}, {1, 1, 1}});
  qp.l = Eigen::Vector2d(-1, -1);
  qp.u = Eigen::Vector2d(1, 1);
  return qp;
}

// A random feasible convex QP: P = MᵀM (rank `rank` ≤ n, so possibly only
// semidefinite), m_rows general rows (some equalities, some two-sided, some
// one-sided) around a point x0, and bounds on every variable (last n rows).
inline model::QpData RandomQp(int n, int m_rows, int rank, unsigned seed, double density = 0.4) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> U(-1, 1), U01(0, 1);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(rank, n);
  for (int i = 0; i < rank; ++i)
    for (int j = 0; j < n; ++j)
      if (U01(gen) < density || i == j) M(i, j) = U(gen);
  const Eigen::MatrixXd P = M.transpose() * M;
  std::vector<Eigen::Triplet<double>> tp, ta;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= j; ++i)
      if (P(i, j) != 0) tp.emplace_back(i, j, P(i, j));
  Eigen::VectorXd x0(n);
  for (int j = 0; j < n; ++j) x0[j] = U(gen);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m_rows + n, n);
  for (int i = 0; i < m_rows; ++i)
    for (int j = 0; j < n; ++j)
      if (U01(gen) < density) A(i, j) = U(gen);
  for (int j = 0; j < n; ++j) A(m_rows + j, j) = 1.0;
  for (int i = 0; i < m_rows + n; ++i)
    for (int j = 0; j < n; ++j)
      if (A(i, j) != 0) ta.emplace_back(i, j, A(i, j));
  const Eigen::VectorXd ax = A * x0;
  model::QpData qp;
  qp.P = Sparse(n, n, tp);
  qp.q.resize(n);
  for (int j = 0; j < n; ++j) qp.q[j] = 3 * U(gen);
  qp.A = Sparse(m_rows + n, n, ta);
  qp.l.resize(m_rows + n);
  qp.u.resize(m_rows + n);
  for (int i = 0; i < m_rows + n; ++i) {
    const double kind = U01(gen);
    if (i < m_rows && kind < 0.15) {
      qp.l[i] = qp.u[i] = ax[i];
    } else if (kind < 0.5) {
      qp.l[i] = ax[i] - U01(gen);
      qp.u[i] = ax[i] + U01(gen);
    } else if (kind < 0.75) {
      qp.l[i] = -kInf;
      qp.u[i] = ax[i] + 0.5 * U01(gen);
    } else {
      qp.l[i] = ax[i] - 0.5 * U01(gen);
      qp.u[i] = kInf;
    }
    if (i >= m_rows) {  // keep every variable bounded so LPs stay bounded
      if (model::IsInfiniteBound(qp.l[i])) qp.l[i] = ax[i] - 2;
      if (model::IsInfiniteBound(qp.u[i])) qp.u[i] = ax[i] + 2;
    }
  }
  return qp;
}

// A condensed 1-D MPC as IS-MPC's (ismpc_problem.h): velocities u_0..u_{N−1},
// cost Σ u², the sample positions z_i = z0 + δ Σ_{l<i} u_l (i = 1..N) in a box
// moving with absolute time, one equality whose coefficients are not
// shift-invariant (as the stability row), and free variable bounds (the
// lowered layout). Tick t's sample i is absolute sample t + i.
struct ShiftedMpc {
  int N = 40;
  double delta = 0.1, z0 = 0.0;
  model::QpData qp;
  explicit ShiftedMpc(int samples) : N(samples) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 1; i <= N; ++i)
      for (int l = 0; l < i; ++l) t.emplace_back(i - 1, l, delta);
    for (int l = 0; l < N; ++l) t.emplace_back(N, l, delta * W(l));
    for (int j = 0; j < N; ++j) t.emplace_back(N + 1 + j, j, 1.0);
    qp.A.resize(2 * N + 1, N);
    qp.A.setFromTriplets(t.begin(), t.end());
    qp.A.makeCompressed();
    qp.P.resize(N, N);
    qp.P.setIdentity();
    qp.P *= 2.0;
    qp.P.makeCompressed();
    qp.q = Eigen::VectorXd::Zero(N);
    qp.l = Eigen::VectorXd::Constant(2 * N + 1, -kInf);
    qp.u = Eigen::VectorXd::Constant(2 * N + 1, kInf);
  }
  // The box of absolute sample k: a staircase of centres (footsteps).
  static double Centre(int k) { return 0.3 * (k / 12) + 0.02 * std::sin(0.7 * k); }
  static double W(int l) { return std::exp(-0.05 * l); }
  void Tick(int t) {
    for (int i = 1; i <= N; ++i) {
      qp.l[i - 1] = Centre(t + i) - 0.05 - z0;
      qp.u[i - 1] = Centre(t + i) + 0.05 - z0;
    }
    // Σ δ W_l u_l = W_{N−1} z_N + Σ_{i<N} (W_{i−1} − W_i) z_i − W_0 z0: its
    // value with every z_i at its box centre (feasible).
    double rhs = W(N - 1) * Centre(t + N) - W(0) * z0;
    for (int i = 1; i < N; ++i) rhs += (W(i - 1) - W(i)) * Centre(t + i);
    qp.l[N] = qp.u[N] = rhs;
  }
  void Advance(const Eigen::VectorXd& x) { z0 += delta * x[0]; }
  // Row and variable maps of a one-sample shift, and the shifted duals.
  void ShiftMaps(std::vector<int>* row_from, std::vector<int>* column_from) const {
    row_from->assign(2 * N + 1, -1);
    column_from->assign(N, -1);
    for (int i = 0; i + 1 < N; ++i) {
      (*row_from)[i] = i + 1;
      (*row_from)[N + 1 + i] = N + 2 + i;
      (*column_from)[i] = i + 1;
    }
    (*row_from)[N] = N;
  }
  Eigen::VectorXd ShiftedDuals(const Eigen::VectorXd& y) const {
    Eigen::VectorXd s(y.size());
    ShiftDuals(y, &s);
    return s;
  }
  // The same into *s (sized as y; no allocation).
  void ShiftDuals(const Eigen::VectorXd& y, Eigen::VectorXd* s) const {
    s->setZero();
    for (int i = 0; i < N; ++i) (*s)[i] = y[std::min(i + 1, N - 1)];
    (*s)[N] = y[N];
  }
};

}  // namespace steplab::qp::testing

#endif  // STEPLAB_TESTS_QP_TEST_PROBLEMS_H_
