#include "model/derivative_checker.h"

#include <cmath>
#include <set>
#include <sstream>

namespace steplab::model {
namespace {

// Compares a dense analytic matrix with a dense numeric one; `declared` marks
// the structural entries (entries outside it must be numerically zero).
DerivativeCheck Compare(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& numeric,
                        const std::set<std::pair<int, int>>& declared, double tolerance,
                        const std::string& what) {
  DerivativeCheck r;
  for (int i = 0; i < numeric.rows(); ++i)
    for (int j = 0; j < numeric.cols(); ++j) {
      const double err = std::abs(analytic(i, j) - numeric(i, j));
      const double scaled = err / std::max(1.0, std::abs(numeric(i, j)));
      if (err > r.max_abs_error) {
        r.max_abs_error = err;
        r.row = i;
        r.col = j;
      }
      const bool in_pattern = declared.count({i, j}) > 0;
      if (!in_pattern && std::abs(numeric(i, j)) > tolerance) r.pattern_missing_entry = true;
      if (scaled > tolerance || (!in_pattern && std::abs(numeric(i, j)) > tolerance)) {
        if (r.ok) {
          std::ostringstream s;
          s << what << " (" << i << "," << j << "): analytic " << analytic(i, j) << ", numeric "
            << numeric(i, j) << (in_pattern ? "" : " (entry missing from the declared pattern)");
          r.message = s.str();
        }
        r.ok = false;
      }
    }
  return r;
}

// A declared entry outside rows × cols is reported instead of written out of
// bounds.
bool PatternInRange(const std::vector<SparsityEntry>& pattern, int rows, int cols,
                    const std::string& what, DerivativeCheck* r) {
  for (const auto& [i, j] : pattern)
    if (i < 0 || j < 0 || i >= rows || j >= cols) {
      r->ok = false;
      r->row = i;
      r->col = j;
      r->message = what + ": declared entry (" + std::to_string(i) + "," + std::to_string(j) +
                   ") lies outside " + std::to_string(rows) + "x" + std::to_string(cols);
      return false;
    }
  return true;
}

// Central differences of a vector function: column j is
// (f(x + h e_j) − f(x − h e_j)) / 2h with h = step · max(1, |x_j|).
// `f(x, out)` writes `rows` values.
template <typename F>
Eigen::MatrixXd CentralDifferences(const Eigen::VectorXd& x_local, int rows, double step, F f) {
  const int n = static_cast<int>(x_local.size());
  Eigen::MatrixXd numeric(rows, n);
  Eigen::VectorXd x = x_local, fp(rows), fm(rows);
  for (int j = 0; j < n; ++j) {
    const double h = step * std::max(1.0, std::abs(x_local[j]));
    x[j] = x_local[j] + h;
    f(x, fp);
    x[j] = x_local[j] - h;
    f(x, fm);
    x[j] = x_local[j];
    numeric.col(j) = (fp - fm) / (2 * h);
  }
  return numeric;
}

}  // namespace

DerivativeCheck CheckJacobian(const NonlinearConstraint& term, const Eigen::VectorXd& x_local,
                              double tolerance, double step) {
  const int m = term.rows(), n = static_cast<int>(x_local.size());
  const auto pattern = term.JacobianPattern();
  DerivativeCheck bad;
  if (!PatternInRange(pattern, m, n, "Jacobian of '" + term.name() + "'", &bad)) return bad;
  std::vector<double> values(pattern.size());
  term.FillJacobian(x_local, values.data());
  Eigen::MatrixXd analytic = Eigen::MatrixXd::Zero(m, n);
  std::set<std::pair<int, int>> declared;
  for (size_t k = 0; k < pattern.size(); ++k) {
    analytic(pattern[k].first, pattern[k].second) += values[k];
    declared.insert(pattern[k]);
  }
  const Eigen::MatrixXd numeric = CentralDifferences(
      x_local, m, step, [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) { term.Evaluate(x, g); });
  return Compare(analytic, numeric, declared, tolerance,
                 "Jacobian of '" + term.name() + "'");
}

DerivativeCheck CheckGradient(const NonlinearCost& term, const Eigen::VectorXd& x_local,
                              double tolerance, double step) {
  const int n = static_cast<int>(x_local.size());
  Eigen::VectorXd g(n);
  term.FillGradient(x_local, g);
  Eigen::MatrixXd numeric(1, n);
  Eigen::VectorXd x = x_local;
  std::set<std::pair<int, int>> declared;
  for (int j = 0; j < n; ++j) {
    declared.insert({0, j});
    const double h = step * std::max(1.0, std::abs(x_local[j]));
    x[j] = x_local[j] + h;
    const double fp = term.Evaluate(x);
    x[j] = x_local[j] - h;
    const double fm = term.Evaluate(x);
    x[j] = x_local[j];
    numeric(0, j) = (fp - fm) / (2 * h);
  }
  return Compare(g.transpose(), numeric, declared, tolerance,
                 "gradient of '" + term.name() + "'");
}

namespace {

Eigen::MatrixXd SymmetricFromUpper(const std::vector<SparsityEntry>& pattern,
                                   const std::vector<double>& values, int n,
                                   std::set<std::pair<int, int>>* declared) {
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (size_t k = 0; k < pattern.size(); ++k) {
    const auto [i, j] = pattern[k];
    H(i, j) += values[k];
    if (i != j) H(j, i) += values[k];
    declared->insert({i, j});
    declared->insert({j, i});
  }
  return H;
}

}  // namespace

DerivativeCheck CheckHessian(const NonlinearConstraint& term, const Eigen::VectorXd& x_local,
                             const Eigen::VectorXd& lambda, double tolerance, double step) {
  const int n = static_cast<int>(x_local.size()), m = term.rows();
  if (!term.HasHessian()) {
    DerivativeCheck r;
    r.ok = false;
    r.message = "'" + term.name() + "' declares no Hessian";
    return r;
  }
  const auto pattern = term.HessianPattern();
  DerivativeCheck bad;
  if (!PatternInRange(pattern, n, n, "Hessian of '" + term.name() + "'", &bad)) return bad;
  if (lambda.size() != m) {
    bad.ok = false;
    bad.message = "CheckHessian('" + term.name() + "'): lambda has size " +
                  std::to_string(lambda.size()) + ", expected " + std::to_string(m);
    return bad;
  }
  std::vector<double> values(pattern.size());
  term.FillHessian(x_local, lambda, values.data());
  std::set<std::pair<int, int>> declared;
  const Eigen::MatrixXd analytic = SymmetricFromUpper(pattern, values, n, &declared);
  // Numeric: differences of λᵀJ (from the analytic Jacobian).
  const auto jp = term.JacobianPattern();
  std::vector<double> jv(jp.size());
  auto grad = [&](const Eigen::VectorXd& x) {
    term.FillJacobian(x, jv.data());
    Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
    for (size_t k = 0; k < jp.size(); ++k) g[jp[k].second] += lambda[jp[k].first] * jv[k];
    return g;
  };
  const Eigen::MatrixXd numeric = CentralDifferences(
      x_local, n, step, [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) { g = grad(x); });
  return Compare(analytic, numeric, declared, tolerance, "Hessian of '" + term.name() + "'");
}

DerivativeCheck CheckHessian(const NonlinearCost& term, const Eigen::VectorXd& x_local,
                             double tolerance, double step) {
  const int n = static_cast<int>(x_local.size());
  if (!term.HasHessian()) {
    DerivativeCheck r;
    r.ok = false;
    r.message = "'" + term.name() + "' declares no Hessian";
    return r;
  }
  const auto pattern = term.HessianPattern();
  DerivativeCheck bad;
  if (!PatternInRange(pattern, n, n, "Hessian of '" + term.name() + "'", &bad)) return bad;
  std::vector<double> values(pattern.size());
  term.FillHessian(x_local, values.data());
  std::set<std::pair<int, int>> declared;
  const Eigen::MatrixXd analytic = SymmetricFromUpper(pattern, values, n, &declared);
  const Eigen::MatrixXd numeric =
      CentralDifferences(x_local, n, step, [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
        term.FillGradient(x, g);
      });
  return Compare(analytic, numeric, declared, tolerance, "Hessian of '" + term.name() + "'");
}

}  // namespace steplab::model
