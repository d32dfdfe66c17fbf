#include "model/term_checks.h"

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
