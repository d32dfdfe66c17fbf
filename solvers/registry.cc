#include "solvers/registry.h"

#include <cstdint>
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


// The rule of AutoSolverName; with `why`, also the reason for each back-end
// considered, appended there (fixed storage, no allocation).
const char* Choose(const model::Problem& problem, char* why, int size) {
  auto say = [&](const char* format, auto... args) {
    if (why != nullptr) model::AppendText(why, size, format, args...);
  };
#ifdef STEPLAB_HAVE_QP
  if (problem.type() != model::ProblemType::kNLP) {
    const int n = problem.num_variables();
    if (n <= kAutoDenseMaxVariables) {
      say("dense: chosen (n = %d <= %d)", n, kAutoDenseMaxVariables);
      return "dense";
    }
    const int rows = problem.num_linear_rows();
    const double pdas_rows = kAutoPdasMaxRowsPerVariable * n;
    if (problem.type() == model::ProblemType::kQP && rows <= pdas_rows) {
      say("dense: no (n = %d > %d); pdas: chosen (%d linear rows <= %g n = %g)", n,
          kAutoDenseMaxVariables, rows, kAutoPdasMaxRowsPerVariable, pdas_rows);
      return "pdas";
    }
    if (problem.type() == model::ProblemType::kLP)
      say("pdas: no (an LP); ");
    else
      say("pdas: no (%d linear rows > %g n = %g); ", rows, kAutoPdasMaxRowsPerVariable, pdas_rows);
    if (n > kAutoDenseRowsMaxVariables) {
      say("dense: no (n = %d > %d); sparse: chosen", n, kAutoDenseRowsMaxVariables);
      return "sparse";
    }
    double entries = 0;  // structural nonzeros of the linear rows
    for (int i = 0; i < problem.num_linear_constraints(); ++i)
      entries += static_cast<double>(problem.linear_constraint(i).A().nonZeros());
    const double density = rows > 0 ? entries / (static_cast<double>(rows) * n) : 0.0;
    if (rows > 0 && entries >= kAutoDenseRowsMinDensity * rows * n) {
      say("dense: chosen (n = %d > %d but linear rows %.2g dense >= %g)", n,
          kAutoDenseMaxVariables, density, kAutoDenseRowsMinDensity);
      return "dense";
    }
    say("dense: no (n = %d > %d, linear rows %.2g dense < %g); sparse: chosen", n,
        kAutoDenseMaxVariables, density, kAutoDenseRowsMinDensity);
    return "sparse";
  }
  say("ipopt: chosen (an NLP)");
#else
  (void)problem;
  say("ipopt: chosen (built without the qp solvers)");
#endif
  return "ipopt";
}

// "auto": every candidate back-end made at construction with its options
// (so that every option is checked there), one used per solve.
class AutoSolver : public model::Solver {
 public:
  explicit AutoSolver(const model::SolverOptions& options) {
    const std::vector<std::string> candidates = AutoCandidates();
    std::vector<model::SolverOptions> given(candidates.size());
    auto index_of = [&](const std::string& scope) {
      for (size_t i = 0; i < candidates.size(); ++i)
        if (candidates[i] == scope) return static_cast<int>(i);
      return -1;
    };
    // Unscoped options go to every candidate; "pdas.max_iterations" only to
    // pdas, over an unscoped one of the same name.
    for (const auto& [name, value] : options)
      if (name.find('.') == std::string::npos)
        for (auto& g : given) g[name] = value;
    for (const auto& [name, value] : options) {
      const size_t dot = name.find('.');
      if (dot == std::string::npos) continue;
      const std::string scope = name.substr(0, dot), option = name.substr(dot + 1);
      const int i = index_of(scope);
      if (i < 0 || option.empty()) {
        std::string known;
        for (const auto& c : candidates) known += (known.empty() ? "" : ", ") + c;
        throw std::invalid_argument("auto: option '" + name + "': expected <back-end>.<option> "
                                    "with a back-end auto may pick (" + known + ")");
      }
      given[i][option] = value;
    }
    for (size_t i = 0; i < candidates.size(); ++i) {
      try {
        backends_.push_back(MakeConcrete(candidates[i], given[i]));
      } catch (const std::invalid_argument& e) {
        std::string known;
        for (const auto& c : candidates) known += (known.empty() ? "" : ", ") + c;
        throw std::invalid_argument("auto: " + std::string(e.what()) +
                                    " (auto gives unscoped options to every back-end it may "
                                    "pick: " + known + "; give a back-end's own option as "
                                    "<back-end>.<option>, e.g. " + candidates[i] + ".<option>)");
      }
    }
  }
  const char* name() const override { return "auto"; }
  bool Supports(model::ProblemType) const override { return true; }
  model::SolveStatus Solve(model::Problem& problem, model::Solution* solution) override {
    // The rule reads the structure only: chosen once per structure.
    if (&problem != chosen_for_ || problem.structure_version() != chosen_version_) {
      why_[0] = '\0';
      chosen_ = Index(Choose(problem, why_, sizeof why_));
      chosen_for_ = &problem;
      chosen_version_ = problem.structure_version();
    }
    model::Solver& backend = *backends_[chosen_];
    last_ = &backend;
    solution->backend = "";
    const model::SolveStatus status = backend.Solve(problem, solution);
    // A back-end may name more than itself ("pdas(sparse)": its fallback).
    if (solution->backend == nullptr || *solution->backend == '\0')
      solution->backend = backend.name();
    // "<why> -> <back-end>: <status> (<message>)", without printf (every solve).
    char* sel = solution->selection;
    const int size = model::kSolutionSelectionSize;
    sel[0] = '\0';
    const char* const parts[] = {why_, " -> ", solution->backend, ": ", model::ToString(status),
                                 " (", solution->message, ")"};
    for (const char* part : parts) model::AppendString(sel, size, part);
    return status;
  }
  // To the back-end of the last solve: the shift continues that problem.
  bool SetWarmStartShift(const std::vector<int>& row_from,
                         const std::vector<int>& column_from) override {
    return last_ != nullptr && last_->SetWarmStartShift(row_from, column_from);
  }

 private:
  int Index(const char* name) const {
    for (size_t i = 0; i < backends_.size(); ++i)
      if (std::strcmp(backends_[i]->name(), name) == 0) return static_cast<int>(i);
    return static_cast<int>(backends_.size()) - 1;  // ipopt
  }

  std::vector<std::unique_ptr<model::Solver>> backends_;  // AutoCandidates() order
  model::Solver* last_ = nullptr;
  // The back-end Choose picked (index into backends_) and why, for the
  // structure of chosen_for_ at chosen_version_.
  const model::Problem* chosen_for_ = nullptr;
  std::uint64_t chosen_version_ = 0;
  int chosen_ = 0;
  char why_[model::kSolutionSelectionSize] = {};
};

}  // namespace

std::vector<std::string> AutoCandidates() {
#ifdef STEPLAB_HAVE_QP
  return {"dense", "pdas", "sparse", "ipopt"};
#else
  return {"ipopt"};
#endif
}

const model::OptionTable* OptionTableFor(const std::string& name) {
  if (name == "ipopt") return &ipopt::IpoptSolver::Options();
#ifdef STEPLAB_HAVE_QP
  if (name == "sparse") return &qp::SparseSolverOptions();
  if (name == "dense") return &qp::DenseSolverOptions();
  if (name == "pdas") return &qp::PdasSolverOptions();
#endif
  return nullptr;
}

const char* AutoSolverName(const model::Problem& problem) { return Choose(problem, nullptr, 0); }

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
