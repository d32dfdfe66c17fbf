// A small dense primal-dual interior-point QP solver for the tests (not a
// back-end): min ½xᵀPx + qᵀx s.t. l ≤ Ax ≤ u, on model::QpData (P upper).
// Equality rows (l = u) are kept as equalities; finite sides of the others
// become Gx ≤ h. Solves the KKT system densely; fine for tens to a few
// hundred variables. Reports whether it converged; the tests check the KKT
// conditions of the result themselves.
#ifndef STEPLAB_TESTS_ISMPC_DENSE_QP_H_
#define STEPLAB_TESTS_ISMPC_DENSE_QP_H_

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "model/qp_data.h"

namespace steplab::ismpc::testing {

struct DenseQpResult {
  bool converged = false;
  Eigen::VectorXd x;
  double primal_residual = 0;  // ‖Ax − Π(Ax)‖∞
  int iterations = 0;
};

inline DenseQpResult SolveDenseQp(const model::QpData& qp, int max_iter = 200,
                                  double tol = 1e-10) {
  const int n = qp.n();
  Eigen::MatrixXd P = Eigen::MatrixXd(qp.P);
  P = P.selfadjointView<Eigen::Upper>();
  const Eigen::MatrixXd A = Eigen::MatrixXd(qp.A);
  std::vector<int> eq;
  std::vector<std::pair<int, double>> ineq;  // row, sign (+1: a x ≤ u, −1: −a x ≤ −l)
  for (int i = 0; i < qp.m(); ++i) {
    const bool lo = !model::IsInfiniteBound(qp.l[i]), hi = !model::IsInfiniteBound(qp.u[i]);
    if (lo && hi && qp.l[i] == qp.u[i]) {
      eq.push_back(i);
      continue;
    }
    if (hi) ineq.emplace_back(i, 1.0);
    if (lo) ineq.emplace_back(i, -1.0);
  }
  const int me = static_cast<int>(eq.size()), mi = static_cast<int>(ineq.size());
  Eigen::MatrixXd E(me, n), G(mi, n);
  Eigen::VectorXd e(me), h(mi);
  for (int k = 0; k < me; ++k) {
    E.row(k) = A.row(eq[k]);
    e[k] = qp.u[eq[k]];
  }
  for (int k = 0; k < mi; ++k) {
    const auto [row, sign] = ineq[k];
    G.row(k) = sign * A.row(row);
    h[k] = sign > 0 ? qp.u[row] : -qp.l[row];
  }
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n), y = Eigen::VectorXd::Zero(me);
  Eigen::VectorXd s = (h - G * x).cwiseMax(1.0), z = Eigen::VectorXd::Ones(mi);
  DenseQpResult res;
  for (int it = 0; it < max_iter; ++it) {
    res.iterations = it + 1;
    const Eigen::VectorXd rd = P * x + qp.q + E.transpose() * y + G.transpose() * z;
    const Eigen::VectorXd rp = E * x - e;
    const Eigen::VectorXd ri = G * x + s - h;
    const double mu = mi > 0 ? s.dot(z) / mi : 0.0;
    const double scale = 1.0 + qp.q.lpNorm<Eigen::Infinity>();
    if (rd.lpNorm<Eigen::Infinity>() < tol * scale && (me == 0 || rp.lpNorm<Eigen::Infinity>() < tol) &&
        (mi == 0 || ri.lpNorm<Eigen::Infinity>() < tol) && mu < tol) {
      res.converged = true;
      break;
    }
    // Newton step on the perturbed KKT, sigma = 0.1.
    auto solve = [&](double sigma_mu, Eigen::VectorXd* dx, Eigen::VectorXd* dy,
                     Eigen::VectorXd* ds, Eigen::VectorXd* dz) {
      const Eigen::VectorXd w = z.cwiseQuotient(s);
      Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + me, n + me);
      K.topLeftCorner(n, n) = P + G.transpose() * w.asDiagonal() * G +
                              1e-12 * Eigen::MatrixXd::Identity(n, n);
      K.topRightCorner(n, me) = E.transpose();
      K.bottomLeftCorner(me, n) = E;
      K.bottomRightCorner(me, me) = -1e-12 * Eigen::MatrixXd::Identity(me, me);
      // rc = s∘z − σμ; from G dx + ds = −ri and z∘ds + s∘dz = −rc:
      const Eigen::VectorXd rc = s.cwiseProduct(z).array() - sigma_mu;
      Eigen::VectorXd rhs(n + me);
      rhs.head(n) = -rd + G.transpose() * (rc.cwiseQuotient(s) - w.cwiseProduct(ri));
      rhs.tail(me) = -rp;
      const Eigen::VectorXd sol = K.partialPivLu().solve(rhs);
      *dx = sol.head(n);
      *dy = sol.tail(me);
      *ds = -ri - G * *dx;
      *dz = -(rc + z.cwiseProduct(*ds)).cwiseQuotient(s);
    };
    Eigen::VectorXd dx, dy, ds, dz;
    solve(0.1 * mu, &dx, &dy, &ds, &dz);
    double alpha = 1.0;
    for (int k = 0; k < mi; ++k) {
      if (ds[k] < 0) alpha = std::min(alpha, -0.99 * s[k] / ds[k]);
      if (dz[k] < 0) alpha = std::min(alpha, -0.99 * z[k] / dz[k]);
    }
    x += alpha * dx;
    y += alpha * dy;
    s += alpha * ds;
    z += alpha * dz;
  }
  res.x = x;
  const Eigen::VectorXd ax = A * x;
  double viol = 0;
  for (int i = 0; i < qp.m(); ++i) {
    if (!model::IsInfiniteBound(qp.u[i])) viol = std::max(viol, ax[i] - qp.u[i]);
    if (!model::IsInfiniteBound(qp.l[i])) viol = std::max(viol, qp.l[i] - ax[i]);
  }
  res.primal_residual = viol;
  return res;
}

}  // namespace steplab::ismpc::testing

#endif  // STEPLAB_TESTS_ISMPC_DENSE_QP_H_
