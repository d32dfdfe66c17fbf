#include "model/quadratic_cost.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "model/term_checks.h"

namespace steplab::model {

QuadraticCost::QuadraticCost(std::string name, std::vector<BlockId> blocks,
                             std::vector<int> block_columns, SparseMatrix P_upper,
                             Eigen::VectorXd q, double c)
    : name_(std::move(name)),
      blocks_(std::move(blocks)),
      block_columns_(std::move(block_columns)),
      P_(std::move(P_upper)) {
  P_.makeCompressed();
  const std::string what = "quadratic cost '" + name_ + "'";
  for (int k = 0; k < P_.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(P_, k); it; ++it)
      if (it.row() > it.col()) {
        std::ostringstream s;
        s << what << ": P(" << it.row() << "," << it.col()
          << ") lies below the diagonal; give the upper triangle only";
        throw std::invalid_argument(s.str());
      }
  internal::CheckFiniteValues(P_, {"quadratic cost", name_}, "P");
  if (q.size() != P_.cols() || P_.rows() != P_.cols())
    throw std::invalid_argument(what + ": P is " + std::to_string(P_.rows()) + "x" +
                                std::to_string(P_.cols()) + " and q has size " +
                                std::to_string(q.size()) + ", expected a square P matching q");
  SetLinear(q, c);
}

void QuadraticCost::UpdateHessian(const SparseMatrix& P_upper) {
  const internal::What what{"quadratic cost", name_};
  internal::CheckSamePattern(P_, P_upper, what, "P");
  internal::CheckFiniteValues(P_upper, what, "P");
  std::copy(P_upper.valuePtr(), P_upper.valuePtr() + P_upper.nonZeros(), P_.valuePtr());
  hessian_changed_ = true;
}

void QuadraticCost::SetLinear(const Eigen::Ref<const Eigen::VectorXd>& q, double c) {
  const internal::What what{"quadratic cost", name_};
  if (q_.size() != 0 && q.size() != q_.size())
    throw std::invalid_argument(what.str() + ": q has size " + std::to_string(q.size()) +
                                ", expected " + std::to_string(q_.size()));
  internal::CheckFiniteVector(q, what, "q");
  if (!std::isfinite(c)) throw std::invalid_argument(what.str() + ": constant is not finite");
  q_ = q;
  c_ = c;
  linear_changed_ = true;
}

}  // namespace steplab::model
