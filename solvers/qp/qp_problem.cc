#include "qp/qp_problem.h"

#include <stdexcept>
#include <vector>

namespace steplab::qp {

bool HasTrailingIdentity(const model::QpData& qp) {
  const int n = qp.n(), m = qp.m();
  if (m < n) return false;
  const int first = m - n;
  std::vector<int> seen(n, 0);
  for (int j = 0; j < n; ++j)
    for (model::SparseMatrix::InnerIterator it(qp.A, j); it; ++it)
      if (it.row() >= first) {
        if (it.row() - first != j || it.value() != 1.0) return false;
        ++seen[j];
      }
  for (int j = 0; j < n; ++j)
    if (seen[j] != 1) return false;
  return true;
}

void BuildProblemFromQp(const model::QpData& qp, model::Problem* problem) {
  model::ValidateQpData(qp, "BuildProblemFromQp");
  if (problem->num_blocks() != 0)
    throw std::invalid_argument("BuildProblemFromQp: the problem must be empty");
  const int n = qp.n(), m = qp.m();
  const bool bounds = HasTrailingIdentity(qp);
  const int rows = bounds ? m - n : m;
  Eigen::VectorXd lower = Eigen::VectorXd::Constant(n, -model::kInfinity);
  Eigen::VectorXd upper = Eigen::VectorXd::Constant(n, model::kInfinity);
  if (bounds) {
    lower = qp.l.tail(n);
    upper = qp.u.tail(n);
  }
  const model::BlockId x =
      problem->AddVariables("x", n, lower, upper, Eigen::VectorXd::Zero(n));
  problem->AddQuadraticCost("objective", {x}, qp.P, qp.q, qp.r);
  if (rows > 0) {
    model::SparseMatrix A = qp.A.topRows(rows);
    A.makeCompressed();
    problem->AddLinearConstraint("rows", {x}, A, qp.l.head(rows), qp.u.head(rows));
  }
}

}  // namespace steplab::qp
