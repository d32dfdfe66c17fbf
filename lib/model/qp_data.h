// The standard sparse QP form every QP back-end reads:
//
//   minimise  ½ xᵀ P x + qᵀ x + r   subject to   l ≤ A x ≤ u
//
// P is n×n, symmetric, stored as its UPPER triangle in CSC (column-major,
// int indices). A is m×n in CSC. ±infinity in l, u means "no bound" (values of
// magnitude ≥ kInfinity count as infinite). Equality rows have l = u.
// Problem::LowerToQp() produces this form with the variable bounds as the last
// n rows of A (the identity), as in the Maros–Meszaros layout.
#ifndef STEPLAB_MODEL_QP_DATA_H_
#define STEPLAB_MODEL_QP_DATA_H_

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <limits>
#include <string>

namespace steplab::model {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

// Bounds of magnitude at least this are treated as infinite (as 1e20 in the
// Maros–Meszaros files and Ipopt's nlp_lower_bound_inf default).
inline constexpr double kInfinity = 1e20;
inline bool IsInfiniteBound(double v) { return !(v > -kInfinity && v < kInfinity); }

struct QpData {
  SparseMatrix P;  // n×n, upper triangle only
  Eigen::VectorXd q;
  double r = 0.0;
  SparseMatrix A;  // m×n
  Eigen::VectorXd l, u;

  int n() const { return static_cast<int>(q.size()); }
  int m() const { return static_cast<int>(l.size()); }
};

// Checks dimensions, that every value is finite (bounds may be ±inf), that P
// is stored as an upper triangle, that l ≤ u, and that no lower bound is
// +inf nor any upper bound −inf (such a row, e.g. l = u = +inf, has no
// feasible point). Throws std::invalid_argument
// with a message naming `what` (e.g. a file name) on the first problem found.
void ValidateQpData(const QpData& qp, const std::string& what = "QP");

// ½xᵀPx + qᵀx + r with P given as its upper triangle.
double QpObjective(const QpData& qp, const Eigen::VectorXd& x);

// Residuals in the qpbenchmark sense (absolute, infinity norm):
//   primal = ‖Ax − Π_[l,u](Ax)‖∞, dual = ‖Px + q + Aᵀy‖∞,
//   gap = |xᵀPx + qᵀx + Σ (u_i y_i⁺ − l_i y_i⁻)|.
// y follows the sign convention of the layer: y_i > 0 pushes against the upper
// bound, y_i < 0 against the lower one.
struct QpResiduals {
  double primal = 0, dual = 0, gap = 0;
};
QpResiduals ComputeQpResiduals(const QpData& qp, const Eigen::VectorXd& x,
                               const Eigen::VectorXd& y);

}  // namespace steplab::model

#endif  // STEPLAB_MODEL_QP_DATA_H_
