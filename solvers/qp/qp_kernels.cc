#include "qp/qp_kernels.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace steplab::qp {

void SymmetricUpperProduct(const model::SparseMatrix& P, const double* values, const double* x,
                           double* out) {
  const int n = static_cast<int>(P.cols());
  const int* outer = P.outerIndexPtr();
  const int* inner = P.innerIndexPtr();
  for (int j = 0; j < n; ++j) out[j] = 0.0;
  for (int j = 0; j < n; ++j)
    for (int k = outer[j]; k < outer[j + 1]; ++k) {
      const int i = inner[k];
      out[i] += values[k] * x[j];
      if (i != j) out[j] += values[k] * x[i];
    }
}

void SparseProduct(const model::SparseMatrix& A, const double* values, const double* x,
                   double* out) {
  const int m = static_cast<int>(A.rows()), n = static_cast<int>(A.cols());
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  for (int i = 0; i < m; ++i) out[i] = 0.0;
  for (int j = 0; j < n; ++j) {
    const double xj = x[j];
    for (int k = outer[j]; k < outer[j + 1]; ++k) out[inner[k]] += values[k] * xj;
  }
}

void SparseTransposeProduct(const model::SparseMatrix& A, const double* values, const double* y,
                            double* out) {
  const int n = static_cast<int>(A.cols());
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  for (int j = 0; j < n; ++j) {
    double s = 0.0;
    for (int k = outer[j]; k < outer[j + 1]; ++k) s += values[k] * y[inner[k]];
    out[j] = s;
  }
}

void CscProduct(const CscView& A, const double* x, double* out) {
  for (int i = 0; i < A.rows; ++i) out[i] = 0.0;
  for (int j = 0; j < A.cols; ++j) {
    const double xj = x[j];
    for (int k = A.ptr[j]; k < A.ptr[j + 1]; ++k) out[A.idx[k]] += A.val[k] * xj;
  }
}

void CscTransposeProduct(const CscView& A, const double* y, double* out) {
  for (int j = 0; j < A.cols; ++j) {
    double s = 0.0;
    for (int k = A.ptr[j]; k < A.ptr[j + 1]; ++k) s += A.val[k] * y[A.idx[k]];
    out[j] = s;
  }
}

void CscProducts(const CscView& A, const double* x, const double* y, double* ax, double* aty) {
  for (int i = 0; i < A.rows; ++i) ax[i] = 0.0;
  for (int j = 0; j < A.cols; ++j) {
    const double xj = x[j];
    double s = 0.0;
    for (int k = A.ptr[j]; k < A.ptr[j + 1]; ++k) {
      const int i = A.idx[k];
      ax[i] += A.val[k] * xj;
      s += A.val[k] * y[i];
    }
    aty[j] = s;
  }
}

model::QpResiduals ComputeResiduals(const model::QpData& qp, const Eigen::VectorXd& x,
                                    const Eigen::VectorXd& y, Eigen::VectorXd* Ax,
                                    Eigen::VectorXd* Px, Eigen::VectorXd* Aty,
                                    ResidualScales* scales) {
  SparseProduct(qp.A, qp.A.valuePtr(), x.data(), Ax->data());
  SymmetricUpperProduct(qp.P, qp.P.valuePtr(), x.data(), Px->data());
  SparseTransposeProduct(qp.A, qp.A.valuePtr(), y.data(), Aty->data());
  return ResidualsFromProducts(qp, x, y, *Ax, *Px, *Aty, scales);
}

namespace {

// The residuals from x, y and the products Ax, Px, Aᵀy given element-wise
// (functors of the index), so that scaled products are read as unscaled
// ones without a copy.
template <typename X, typename Y, typename AX, typename PX, typename ATY>
model::QpResiduals Residuals(const model::QpData& qp, X x, Y y, AX Ax, PX Px, ATY Aty,
                             ResidualScales* scales) {
  const int n = qp.n(), m = qp.m();
  model::QpResiduals res;
  ResidualScales sc;
  double support = 0.0;
  for (int i = 0; i < m; ++i) {
    const double ax = Ax(i), yi = y(i);
    double proj = ax;
    if (!model::IsInfiniteBound(qp.u[i]) && ax > qp.u[i]) proj = qp.u[i];
    if (!model::IsInfiniteBound(qp.l[i]) && ax < qp.l[i]) proj = qp.l[i];
    res.primal = std::max(res.primal, std::abs(ax - proj));
    sc.primal = std::max({sc.primal, std::abs(ax), std::abs(proj)});
    if (yi > 0 && !model::IsInfiniteBound(qp.u[i])) support += qp.u[i] * yi;
    if (yi < 0 && !model::IsInfiniteBound(qp.l[i])) support += qp.l[i] * yi;
  }
  double xPx = 0.0, qx = 0.0;
  for (int j = 0; j < n; ++j) {
    const double px = Px(j), aty = Aty(j), xj = x(j);
    const double g = px + qp.q[j] + aty;
    res.dual = std::max(res.dual, std::abs(g));
    sc.dual = std::max({sc.dual, std::abs(px), std::abs(aty), std::abs(qp.q[j])});
    xPx += xj * px;
    qx += qp.q[j] * xj;
  }
  res.gap = std::abs(xPx + qx + support);
  sc.gap = std::max({std::abs(xPx), std::abs(qx), std::abs(support)});
  if (scales) *scales = sc;
  return res;
}

}  // namespace

model::QpResiduals ResidualsFromProducts(const model::QpData& qp, const Eigen::VectorXd& x,
                                         const Eigen::VectorXd& y, const Eigen::VectorXd& Ax,
                                         const Eigen::VectorXd& Px, const Eigen::VectorXd& Aty,
                                         ResidualScales* scales) {
  auto at = [](const Eigen::VectorXd& v) { return [&v](int i) { return v[i]; }; };
  return Residuals(qp, at(x), at(y), at(Ax), at(Px), at(Aty), scales);
}

model::QpResiduals ResidualsFromScaledProducts(const model::QpData& qp, const Eigen::VectorXd& x,
                                               const Eigen::VectorXd& y,
                                               const Eigen::VectorXd& D, const Eigen::VectorXd& E,
                                               double c, const Eigen::VectorXd& Ax_s,
                                               const Eigen::VectorXd& Px_s,
                                               const Eigen::VectorXd& Aty_s,
                                               ResidualScales* scales) {
  auto at = [](const Eigen::VectorXd& v) { return [&v](int i) { return v[i]; }; };
  return Residuals(
      qp, at(x), at(y), [&](int i) { return Ax_s[i] / E[i]; },
      [&](int j) { return Px_s[j] / D[j] / c; }, [&](int j) { return Aty_s[j] / D[j] / c; },
      scales);
}

bool SamePattern(const model::QpData& qp, int n, int m, const std::vector<int>& P_outer,
                 const std::vector<int>& P_inner, const std::vector<int>& A_outer,
                 const std::vector<int>& A_inner) {
  if (qp.n() != n || qp.m() != m || qp.P.rows() != n || qp.P.cols() != n || qp.A.rows() != m ||
      qp.A.cols() != n || qp.u.size() != m || !qp.P.isCompressed() || !qp.A.isCompressed() ||
      qp.P.nonZeros() != static_cast<long>(P_inner.size()) ||
      qp.A.nonZeros() != static_cast<long>(A_inner.size()))
    return false;
  return std::equal(P_outer.begin(), P_outer.end(), qp.P.outerIndexPtr()) &&
         std::equal(P_inner.begin(), P_inner.end(), qp.P.innerIndexPtr()) &&
         std::equal(A_outer.begin(), A_outer.end(), qp.A.outerIndexPtr()) &&
         std::equal(A_inner.begin(), A_inner.end(), qp.A.innerIndexPtr());
}

bool CheckQpValues(const model::QpData& qp, QpResult* result) {
  auto reject = [&](const std::string& what) {
    result->status = model::SolveStatus::kInvalidProblem;
    result->detail = "invalid values";
    result->message = what;
    return false;
  };
  const double* pv = qp.P.valuePtr();
  for (long k = 0; k < qp.P.nonZeros(); ++k)
    if (!std::isfinite(pv[k])) return reject("P has a non-finite value");
  const double* av = qp.A.valuePtr();
  for (long k = 0; k < qp.A.nonZeros(); ++k)
    if (!std::isfinite(av[k])) return reject("A has a non-finite value");
  if (!qp.q.allFinite() || !std::isfinite(qp.r)) return reject("q or r has a non-finite value");
  for (int i = 0; i < qp.m(); ++i) {
    if (std::isnan(qp.l[i]) || std::isnan(qp.u[i]))
      return reject("l(" + std::to_string(i) + ") or u(" + std::to_string(i) + ") is NaN");
    if (qp.l[i] > qp.u[i]) {
      std::ostringstream s;
      s << "l(" << i << ") = " << qp.l[i] << " > u(" << i << ") = " << qp.u[i];
      return reject(s.str());
    }
    // A x >= +inf or A x <= -inf: no x meets it (model::ValidateQpData).
    if ((model::IsInfiniteBound(qp.l[i]) && qp.l[i] > 0) ||
        (model::IsInfiniteBound(qp.u[i]) && qp.u[i] < 0))
      return reject("l(" + std::to_string(i) + ") = +inf or u(" + std::to_string(i) +
                    ") = -inf: no x meets row " + std::to_string(i));
  }
  return true;
}

}  // namespace steplab::qp
