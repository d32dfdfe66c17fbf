// Solves min ½‖x − (−1, 2)‖² s.t. x0 + x1 = 1, x ≥ 0 with every installed
// back-end; the answer is x = (0, 1), with x0 ≥ 0 strictly active (its
// multiplier is −2), so that interior-point methods converge fast.
#include <cstdio>

#include "model/problem.h"
#include "solvers/registry.h"

int main() {
  using namespace steplab;
  model::Problem p;
  const auto x = p.AddVariables("x", 2, Eigen::Vector2d::Zero(),
                                Eigen::Vector2d::Constant(model::kInfinity),
                                Eigen::Vector2d::Zero());
  model::SparseMatrix identity(2, 2);
  identity.setIdentity();
  p.AddQuadraticCost("distance", {x}, identity, -Eigen::Vector2d(-1, 2));
  const model::SparseMatrix row = Eigen::RowVector2d(1, 1).sparseView();
  p.AddLinearConstraint("sum", {x}, row, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Ones(1));
  int failures = 0;
  for (const auto& name : solvers::SolverNames()) {
    auto solver = solvers::MakeSolver(name);
    model::Solution s;
    solver->Solve(p, &s);
    const double error = (s.x - Eigen::Vector2d(0, 1)).norm();
    std::printf("%-7s %-10s x = (%.6f, %.6f)  error %.1e\n", name.c_str(),
                model::ToString(s.status), s.x[0], s.x[1], error);
    if (!model::IsSuccess(s.status) || error > 1e-6) ++failures;
  }
  return failures == 0 ? 0 : 1;
}
