#include "model/term_checks.h"

#include "model/problem.h"
#include "model/solution.h"
#include "model/solver.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace steplab::model::internal {

void CheckSamePattern(const SparseMatrix& a, const SparseMatrix& b, const What& what,
                      const char* matrix) {
  bool same = a.rows() == b.rows() && a.cols() == b.cols() && a.nonZeros() == b.nonZeros() &&
              b.isCompressed();
  for (int k = 0; same && k <= a.outerSize(); ++k) same = a.outerIndexPtr()[k] == b.outerIndexPtr()[k];
  for (int k = 0; same && k < a.nonZeros(); ++k) same = a.innerIndexPtr()[k] == b.innerIndexPtr()[k];
  if (!same) {
    std::ostringstream s;
    s << what.str() << ": new " << matrix << " (" << b.rows() << "x" << b.cols() << ", " << b.nonZeros()
      << " nonzeros) does not have the declared sparsity pattern (" << a.rows() << "x" << a.cols()
      << ", " << a.nonZeros() << " nonzeros, compressed); structure is fixed at creation";
    throw std::invalid_argument(s.str());
  }
}

void CheckFiniteValues(const SparseMatrix& a, const What& what, const char* matrix) {
  for (int k = 0; k < a.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(a, k); it; ++it)
      if (!std::isfinite(it.value())) {
        std::ostringstream s;
        s << what.str() << ": " << matrix << "(" << it.row() << "," << it.col() << ") is "
          << it.value() << ", expected a finite number";
        throw std::invalid_argument(s.str());
      }
}

void CheckFiniteVector(const Eigen::Ref<const Eigen::VectorXd>& v, const What& what, const char* name) {
  for (int i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) {
      std::ostringstream s;
      s << what.str() << ": " << name << "(" << i << ") is " << v[i] << ", expected a finite number";
      throw std::invalid_argument(s.str());
    }
}

void CheckBounds(const Eigen::Ref<const Eigen::VectorXd>& lower, const Eigen::Ref<const Eigen::VectorXd>& upper, int rows,
                 const What& what) {
  if (lower.size() != rows || upper.size() != rows) {
    std::ostringstream s;
    s << what.str() << ": bounds have sizes " << lower.size() << " and " << upper.size()
      << ", expected " << rows;
    throw std::invalid_argument(s.str());
  }
  for (int i = 0; i < rows; ++i) {
    if (std::isnan(lower[i]) || std::isnan(upper[i])) {
      std::ostringstream s;
      s << what.str() << ": bound " << i << " is NaN";
      throw std::invalid_argument(s.str());
    }
    if (lower[i] > upper[i]) {
      std::ostringstream s;
      s << what.str() << ": lower bound " << i << " = " << lower[i] << " > upper bound " << upper[i];
      throw std::invalid_argument(s.str());
    }
  }
}

}  // namespace steplab::model::internal

namespace steplab::model {
namespace {

// One bound pair; writes the message and returns true when it is unusable.
template <typename V>
bool BadBounds(const V& lower, const V& upper, const char* kind, const std::string& name,
               char* message, int size) {
  const int rows = static_cast<int>(std::min(lower.size(), upper.size()));
  for (int i = 0; i < rows; ++i) {
    const double l = lower[i], u = upper[i];
    if (std::isnan(l) || std::isnan(u)) {
      FormatText(message, size, "%s '%s': %s bound %d is nan, expected a number", kind,
                 name.c_str(), std::isnan(l) ? "lower" : "upper", i);
      return true;
    }
    if (IsInfiniteBound(l) && l > 0) {
      FormatText(message, size,
                 "%s '%s': lower bound %d is %g, expected below +%g (-inf for none)", kind,
                 name.c_str(), i, l, kInfinity);
      return true;
    }
    if (IsInfiniteBound(u) && u < 0) {
      FormatText(message, size,
                 "%s '%s': upper bound %d is %g, expected above -%g (+inf for none)", kind,
                 name.c_str(), i, u, kInfinity);
      return true;
    }
    if (l > u) {
      FormatText(message, size, "%s '%s': lower bound %d = %g > upper bound %g", kind,
                 name.c_str(), i, l, u);
      return true;
    }
  }
  return false;
}

bool BadMatrix(const SparseMatrix& M, const char* kind, const std::string& name,
               const char* matrix, char* message, int size) {
  const double* v = M.valuePtr();
  const long nnz = M.nonZeros();
  bool finite = true;
  for (long k = 0; k < nnz; ++k) finite = finite && std::isfinite(v[k]);
  if (finite) return false;
  for (int j = 0; j < M.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(M, j); it; ++it)
      if (!std::isfinite(it.value())) {
        FormatText(message, size, "%s '%s': %s(%d,%d) is %g, expected a finite number", kind,
                   name.c_str(), matrix, static_cast<int>(it.row()), static_cast<int>(it.col()),
                   it.value());
        return true;
      }
  return false;
}

}  // namespace

bool FindInvalidData(const Problem& problem, char* message, int size) {
  for (int t = 0; t < problem.num_quadratic_costs(); ++t) {
    const QuadraticCost& c = problem.quadratic_cost(t);
    if (BadMatrix(c.P(), "quadratic cost", c.name(), "P", message, size)) return true;
    const auto& q = c.q();
    for (int i = 0; i < static_cast<int>(q.size()); ++i)
      if (!std::isfinite(q[i])) {
        FormatText(message, size, "quadratic cost '%s': q(%d) is %g, expected a finite number",
                   c.name().c_str(), i, q[i]);
        return true;
      }
    if (!std::isfinite(c.c())) {
      FormatText(message, size, "quadratic cost '%s': constant is %g, expected a finite number",
                 c.name().c_str(), c.c());
      return true;
    }
  }
  for (int t = 0; t < problem.num_linear_constraints(); ++t) {
    const LinearConstraint& c = problem.linear_constraint(t);
    if (BadMatrix(c.A(), "linear constraint", c.name(), "A", message, size)) return true;
    if (BadBounds(c.lower(), c.upper(), "linear constraint", c.name(), message, size))
      return true;
  }
  for (int b = 0; b < problem.num_blocks(); ++b) {
    const VariableBlock& block = problem.block(b);
    if (BadBounds(block.lower, block.upper, "variable block", block.name, message, size))
      return true;
  }
  return false;
}

}  // namespace steplab::model
