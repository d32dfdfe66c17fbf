#include "solvers/registry.h"

#include <cstring>
#include <stdexcept>

#include "ipopt/ipopt_solver.h"
#ifdef STEPLAB_HAVE_QP
#include "qp/qp_solvers.h"
#endif

namespace steplab::solvers {
namespace {

std::unique_ptr<model::Solver> MakeConcrete(const std::string& name,
                                            const model::SolverOptions& options) {
  if (name == "ipopt") return std::make_unique<ipopt::IpoptSolver>(options);
#ifdef STEPLAB_HAVE_QP
  if (name == "sparse") return qp::MakeSparseSolver(options);
  if (name == "dense") return qp::MakeDenseSolver(options);
  if (name == "pdas") return qp::MakePdasSolver(options);
#endif
  return nullptr;
}

// "auto": one back-end per kind, created on first use with the same options.
class AutoSolver : public model::Solver {
 public:
  explicit AutoSolver(model::SolverOptions options) : options_(std::move(options)) {}
  const char* name() const override { return "auto"; }
  bool Supports(model::ProblemType) const override { return true; }
  model::SolveStatus Solve(model::Problem& problem, model::Solution* solution) override {
    model::Solver& backend = Pick(problem);
    last_ = &backend;
    solution->backend = "";
    const model::SolveStatus status = backend.Solve(problem, solution);
    // A back-end may name more than itself ("pdas(sparse)": its fallback).
    if (solution->backend == nullptr || *solution->backend == '\0')
      solution->backend = backend.name();
    return status;
  }
  // To the back-end of the last solve: the shift continues that problem.
  bool SetWarmStartShift(const std::vector<int>& row_from,
                         const std::vector<int>& column_from) override {
    return last_ != nullptr && last_->SetWarmStartShift(row_from, column_from);
  }

 private:
  model::Solver& Pick(const model::Problem& problem) {
    const char* name = AutoSolverName(problem);
    std::unique_ptr<model::Solver>& slot = std::strcmp(name, "dense") == 0    ? dense_
                                           : std::strcmp(name, "pdas") == 0   ? pdas_
                                           : std::strcmp(name, "sparse") == 0 ? sparse_
                                                                              : ipopt_;
    if (!slot) slot = MakeConcrete(name, options_);
    return *slot;
  }

  model::SolverOptions options_;
  std::unique_ptr<model::Solver> ipopt_, dense_, pdas_, sparse_;
  model::Solver* last_ = nullptr;
};

}  // namespace

const char* AutoSolverName(const model::Problem& problem) {
#ifdef STEPLAB_HAVE_QP
  if (problem.type() != model::ProblemType::kNLP) {
    const int n = problem.num_variables();
    if (n <= kAutoDenseMaxVariables) return "dense";
    if (problem.type() == model::ProblemType::kQP &&
        problem.num_linear_rows() <= kAutoPdasMaxRowsPerVariable * n)
      return "pdas";
    if (n > kAutoDenseRowsMaxVariables) return "sparse";
    double entries = 0;  // structural nonzeros of the linear rows
    for (int i = 0; i < problem.num_linear_constraints(); ++i)
      entries += static_cast<double>(problem.linear_constraint(i).A().nonZeros());
    const double rows = problem.num_linear_rows();
    return rows > 0 && entries >= kAutoDenseRowsMinDensity * rows * n ? "dense" : "sparse";
  }
#else
  (void)problem;
#endif
  return "ipopt";
}

std::vector<std::string> SolverNames() {
#ifdef STEPLAB_HAVE_QP
  return {"ipopt", "sparse", "dense", "pdas", "auto"};
#else
  return {"ipopt", "auto"};
#endif
}

std::unique_ptr<model::Solver> MakeSolver(const std::string& name,
                                          const model::SolverOptions& options) {
  if (name == "auto") return std::make_unique<AutoSolver>(options);
  if (auto solver = MakeConcrete(name, options)) return solver;
  std::string known;
  for (const auto& n : SolverNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown solver '" + name + "' (known: " + known + ")");
}

}  // namespace steplab::solvers
