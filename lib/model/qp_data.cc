#include "model/qp_data.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace steplab::model {
namespace {

[[noreturn]] void Fail(const std::string& what, const std::string& msg) {
  throw std::invalid_argument(what + ": " + msg);
}

void CheckFinite(const SparseMatrix& M, const std::string& what, const char* name) {
  for (int k = 0; k < M.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(M, k); it; ++it)
      if (!std::isfinite(it.value())) {
        std::ostringstream s;
        s << name << "(" << it.row() << "," << it.col() << ") is " << it.value()
          << ", expected a finite number";
        Fail(what, s.str());
      }
}

}  // namespace

void ValidateQpData(const QpData& qp, const std::string& what) {
  const int n = qp.n(), m = qp.m();
  std::ostringstream s;
  if (n <= 0) Fail(what, "q has size " + std::to_string(n) + ", expected n ≥ 1");
  if (qp.P.rows() != n || qp.P.cols() != n) {
    s << "P is " << qp.P.rows() << "x" << qp.P.cols() << ", expected " << n << "x" << n;
    Fail(what, s.str());
  }
  if (qp.A.rows() != m || qp.A.cols() != n) {
    s << "A is " << qp.A.rows() << "x" << qp.A.cols() << ", expected " << m << "x" << n
      << " (m = size of l)";
    Fail(what, s.str());
  }
  if (qp.u.size() != m) {
    s << "u has size " << qp.u.size() << ", expected " << m << " (size of l)";
    Fail(what, s.str());
  }
  if (!std::isfinite(qp.r)) Fail(what, "r is not finite");
  CheckFinite(qp.P, what, "P");
  CheckFinite(qp.A, what, "A");
  for (int k = 0; k < qp.P.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(qp.P, k); it; ++it)
      if (it.row() > it.col()) {
        s << "P(" << it.row() << "," << it.col()
          << ") lies below the diagonal, expected the upper triangle only";
        Fail(what, s.str());
      }
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(qp.q[i])) {
      s << "q(" << i << ") is " << qp.q[i] << ", expected a finite number";
      Fail(what, s.str());
    }
  for (int i = 0; i < m; ++i) {
    if (std::isnan(qp.l[i]) || std::isnan(qp.u[i])) {
      s << "l(" << i << ") or u(" << i << ") is NaN";
      Fail(what, s.str());
    }
    // l = +inf (A x ≥ +inf) or u = -inf (A x ≤ -inf) admits no x: no finite
    // value of a row meets it. Such a row (e.g. l = u = +inf, "equal to
    // infinity") is refused here, so that no solver reports it solved.
    if (IsInfiniteBound(qp.l[i]) && qp.l[i] > 0) {
      s << "l(" << i << ") = " << qp.l[i] << ", expected a lower bound below +" << kInfinity
        << " (-inf for none): a lower bound of +infinity admits no x";
      Fail(what, s.str());
    }
    if (IsInfiniteBound(qp.u[i]) && qp.u[i] < 0) {
      s << "u(" << i << ") = " << qp.u[i] << ", expected an upper bound above -" << kInfinity
        << " (+inf for none): an upper bound of -infinity admits no x";
      Fail(what, s.str());
    }
    if (qp.l[i] > qp.u[i]) {
      s << "l(" << i << ") = " << qp.l[i] << " > u(" << i << ") = " << qp.u[i]
        << ", expected l ≤ u";
      Fail(what, s.str());
    }
  }
}

double QpObjective(const QpData& qp, const Eigen::VectorXd& x) {
  double quad = 0.0;
  for (int k = 0; k < qp.P.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(qp.P, k); it; ++it) {
      const double v = it.value() * x[it.row()] * x[it.col()];
      quad += (it.row() == it.col()) ? v : 2.0 * v;
    }
  return 0.5 * quad + qp.q.dot(x) + qp.r;
}

QpResiduals ComputeQpResiduals(const QpData& qp, const Eigen::VectorXd& x,
                               const Eigen::VectorXd& y) {
  QpResiduals res;
  const Eigen::VectorXd Ax = qp.A * x;
  for (int i = 0; i < qp.m(); ++i) {
    double viol = 0.0;
    if (!IsInfiniteBound(qp.u[i]) && Ax[i] > qp.u[i]) viol = Ax[i] - qp.u[i];
    if (!IsInfiniteBound(qp.l[i]) && Ax[i] < qp.l[i]) viol = qp.l[i] - Ax[i];
    res.primal = std::max(res.primal, viol);
  }
  // P x with P stored as its upper triangle.
  Eigen::VectorXd Px = qp.P.selfadjointView<Eigen::Upper>() * x;
  const Eigen::VectorXd grad = Px + qp.q + qp.A.transpose() * y;
  res.dual = grad.lpNorm<Eigen::Infinity>();
  double support = 0.0;
  for (int i = 0; i < qp.m(); ++i) {
    if (y[i] > 0 && !IsInfiniteBound(qp.u[i])) support += qp.u[i] * y[i];
    if (y[i] < 0 && !IsInfiniteBound(qp.l[i])) support += qp.l[i] * y[i];
  }
  res.gap = std::abs(x.dot(Px) + qp.q.dot(x) + support);
  return res;
}

}  // namespace steplab::model
