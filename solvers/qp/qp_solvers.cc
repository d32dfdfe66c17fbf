#include "qp/qp_solvers.h"

#include <chrono>
#include <cstdint>
#include <stdexcept>

#include "qp/dense_active_set_solver.h"
#include "qp/primal_dual_active_set_solver.h"
#include "qp/qp_result.h"
#include "qp/sparse_ipm_solver.h"

namespace steplab::qp {
namespace {

using model::OptionSpec;
using model::OptionType;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

SparseIpmSettings SparseSettingsFrom(const model::SolverOptions& given) {
  const model::SolverOptions o = SparseSolverOptions().Resolve(given);
  SparseIpmSettings s;
  s.eps_abs = model::GetDouble(o, "tolerance");
  s.eps_rel = model::GetDouble(o, "eps_rel");
  s.eps_infeasible = model::GetDouble(o, "eps_infeasible");
  s.max_iter = model::GetInt(o, "max_iterations");
  s.time_limit_s = model::GetDouble(o, "time_limit_s");
  s.regularisation = model::GetDouble(o, "regularisation");
  s.scaling_iterations = model::GetInt(o, "scaling_iterations");
  s.refinement_iterations = model::GetInt(o, "refinement_iterations");
  s.refinement_tolerance = model::GetDouble(o, "refinement_tolerance");
  s.eliminate_max_row_entries = model::GetInt(o, "eliminate_max_row_entries");
  s.check_convexity = model::GetInt(o, "check_convexity") != 0;
  s.polish = model::GetInt(o, "polish") != 0;
  s.verbose = model::GetInt(o, "verbose");
  return s;
}

DenseActiveSetSettings DenseSettingsFrom(const model::SolverOptions& given) {
  const model::SolverOptions o = DenseSolverOptions().Resolve(given);
  DenseActiveSetSettings s;
  s.eps_abs = model::GetDouble(o, "tolerance");
  s.max_iter = model::GetInt(o, "max_iterations");
  s.max_proximal_iter = model::GetInt(o, "max_proximal_iter");
  s.regularisation = model::GetDouble(o, "regularisation");
  s.pd_tolerance = model::GetDouble(o, "pd_tolerance");
  s.eps_infeasible = model::GetDouble(o, "eps_infeasible");
  s.warm_start = model::GetInt(o, "warm_start") != 0;
  s.max_variables = model::GetInt(o, "max_variables");
  s.time_limit_s = model::GetDouble(o, "time_limit_s");
  s.verbose = model::GetInt(o, "verbose");
  return s;
}

PdasSettings PdasSettingsFrom(const model::SolverOptions& given) {
  const model::SolverOptions o = PdasSolverOptions().Resolve(given);
  PdasSettings s;
  s.eps_abs = model::GetDouble(o, "tolerance");
  s.max_iter = model::GetInt(o, "max_iterations");
  s.warm_start = model::GetInt(o, "warm_start") != 0;
  s.time_limit_s = model::GetDouble(o, "time_limit_s");
  s.pivot_tolerance = model::GetDouble(o, "pivot_tolerance");
  s.pivot_delta = model::GetDouble(o, "pivot_delta");
  s.refinement_iterations = model::GetInt(o, "refinement_iterations");
  s.check_convexity = model::GetInt(o, "check_convexity");
  s.verbose = model::GetInt(o, "verbose");
  return s;
}

// The back-end name a solve reports: the adapter's, except for a PDAS solve
// that fell back to the interior-point solver.
template <typename Core>
const char* BackendName(const Core&, const char* name) {
  return name;
}
template <>
const char* BackendName(const PrimalDualActiveSetSolver& core, const char* name) {
  return core.fell_back() ? "pdas(sparse)" : name;
}

// Shared adapter logic; Core is SparseIpmSolver, DenseActiveSetSolver or
// PrimalDualActiveSetSolver.
template <typename Core>
class QpAdapter : public model::Solver {
 public:
  QpAdapter(const char* name, Core core) : name_(name), core_(std::move(core)) {}
  const char* name() const override { return name_; }
  bool Supports(model::ProblemType type) const override {
    return type == model::ProblemType::kLP || type == model::ProblemType::kQP;
  }

  model::SolveStatus Solve(model::Problem& problem, model::Solution* solution) override {
    if (!Supports(problem.type()))
      throw std::invalid_argument(std::string(name_) + ": cannot solve a problem of type " +
                                  model::ToString(problem.type()) + " (LP and QP only)");
    const auto start = Clock::now();
    solution->selection[0] = '\0';
    const model::QpData& qp = problem.LowerToQp();
    const double update_s = Since(start);
    if (!core_.is_setup() || problem.structure_version() != version_ || &problem != problem_) {
      // Setup refuses data it cannot use (it throws): such data is an
      // invalid problem on the first solve of a structure as on any other.
      if (model::FindInvalidData(problem, solution->message, model::kSolutionMessageSize))
        return Reject(solution, start);
      core_.Setup(qp);
      y_warm_.setZero(qp.m());
      version_ = problem.structure_version();
      problem_ = &problem;
    }
    const int n = problem.num_variables(), rows = problem.num_linear_rows();
    WarmStart(solution, rows, n);
    const auto solve_start = Clock::now();
    core_.Solve(qp, &result_);
    const double solver_s = Since(solve_start);
    solution->status = result_.status;
    solution->solver_status = result_.detail;
    solution->backend = BackendName(core_, name_);
    solution->x = result_.x;
    solution->y_rows = result_.y.head(rows);
    solution->y_bounds = result_.y.tail(n);
    solution->objective = result_.objective;
    solution->iterations = result_.iterations;
    solution->primal_residual = result_.residuals.primal;
    solution->dual_residual = result_.residuals.dual;
    solution->duality_gap = result_.residuals.gap;
    Describe(problem, solution);
    solution->timing.update_s = update_s;
    solution->timing.evaluation_s = 0;
    solution->timing.solver_s = solver_s;
    solution->timing.total_s = Since(start);
    return solution->status;
  }

  bool SetWarmStartShift(const std::vector<int>& row_from,
                         const std::vector<int>& column_from) override;

  const std::string& message() const { return last_message_; }
  Core& core() { return core_; }
  const Core& core() const { return core_; }

 private:
  void WarmStart(const model::Solution* solution, int rows, int n);

  // Data the solver cannot use, found before Setup (message already written).
  model::SolveStatus Reject(model::Solution* solution, Clock::time_point start) {
    solution->status = model::SolveStatus::kInvalidProblem;
    solution->solver_status = "invalid values";
    solution->backend = name_;
    solution->iterations = 0;
    solution->timing = {};
    solution->timing.total_s = Since(start);
    last_message_ = solution->message;
    return solution->status;
  }

  // solution->message from the core's result: why it stopped, with the
  // limit that stopped it; for invalid values, the term that holds them.
  void Describe(const model::Problem& problem, model::Solution* solution) {
    char* msg = solution->message;
    const int size = model::kSolutionMessageSize;
    const auto& settings = core_.settings();
    const char* detail = result_.detail;
    msg[0] = '\0';
    if (BackendName(core_, name_) != name_)
      model::AppendText(msg, size, "fell back to sparse after: %s; sparse: ", detail);
    switch (result_.status) {
      case model::SolveStatus::kInvalidProblem:
        if (!model::FindInvalidData(problem, msg, size))
          model::AppendText(msg, size, "%s", result_.message.empty() ? detail
                                                                       : result_.message.c_str());
        break;
      case model::SolveStatus::kIterationLimit:
        model::AppendText(msg, size, "%s (max_iterations = %d)",
                          BackendName(core_, name_) != name_ ? "iteration limit reached" : detail,
                          settings.max_iter);
        break;
      case model::SolveStatus::kTimeLimit:
        model::AppendText(msg, size, "%s (time_limit_s = %g)",
                          BackendName(core_, name_) != name_ ? "time limit reached" : detail,
                          settings.time_limit_s);
        break;
      default:  // every successful solve: no printf
        model::AppendString(
            msg, size,
            BackendName(core_, name_) != name_ ? model::ToString(result_.status) : detail);
        model::AppendString(msg, size, " after ");
        model::AppendInt(msg, size, result_.iterations);
        model::AppendString(msg, size, " iterations");
        if (!result_.message.empty())
          model::AppendText(msg, size, ": %s", result_.message.c_str());
    }
    if (result_.status == model::SolveStatus::kInvalidProblem)
      last_message_ = msg;  // the rejection path only: may allocate
    else
      last_message_ = result_.message;  // empty on success: no allocation
  }

  const char* name_;
  Core core_;
  QpResult result_;
  std::string last_message_;  // why the last solve rejected its problem
  std::uint64_t version_ = 0;
  const model::Problem* problem_ = nullptr;
  Eigen::VectorXd y_warm_;
};

// The interior-point method starts from its own point (interior-point warm
// starts rarely help); it has no warm_start option.
template <>
void QpAdapter<SparseIpmSolver>::WarmStart(const model::Solution*, int, int) {}
template <>
bool QpAdapter<SparseIpmSolver>::SetWarmStartShift(const std::vector<int>&,
                                                   const std::vector<int>&) {
  return false;
}

// The active-set solvers (dense, pdas). The kept factorisation (dense) or
// the final active set (pdas) follows the shift (SetWarmStartShift of the
// core); nothing to follow before the first solve of a structure.
template <typename Core>
bool QpAdapter<Core>::SetWarmStartShift(const std::vector<int>& row_from,
                                        const std::vector<int>& column_from) {
  if (!core_.is_setup()) return false;
  core_.SetWarmStartShift(row_from, column_from);
  return true;
}

// The active-set solvers start from the active set of the duals they are
// given, when sized for this problem and warm_start is on; otherwise from
// their own last one. Duals equal to the ones returned last name that same
// set: it is kept (dense: with its order and factorisation, followed
// parametrically to the new data). Other duals (e.g. the last ones shifted
// by a sample, as IsmpcController passes them) are reached from the kept
// set by structural drops and appends (dense) or taken as the first guess
// (pdas); with SetWarmStartShift the kept set first follows the shift.
template <typename Core>
void QpAdapter<Core>::WarmStart(const model::Solution* solution, int rows, int n) {
  if (!core_.settings().warm_start) return;
  if (solution->y_rows.size() != rows || solution->y_bounds.size() != n) return;
  if (solution->status == model::SolveStatus::kNotSolved) return;
  if (result_.y.size() == rows + n && solution->y_rows == result_.y.head(rows) &&
      solution->y_bounds == result_.y.tail(n))
    return;
  y_warm_.head(rows) = solution->y_rows;
  y_warm_.tail(n) = solution->y_bounds;
  core_.SetWarmStartFromDuals(y_warm_);
}

}  // namespace

const model::OptionTable& SparseSolverOptions() {
  static const model::OptionTable table = [] {
    model::OptionTable t("sparse");
    const SparseIpmSettings d;
    t.Add({"tolerance", OptionType::kDouble, d.eps_abs, 0.0, 1.0, {},
           "absolute tolerance on the primal residual, dual residual and duality gap "
           "(unscaled, inf-norm)"});
    t.Add({"max_iterations", OptionType::kInt, d.max_iter, 1, 1e6, {},
           "interior-point iterations"});
    t.Add({"time_limit_s", OptionType::kDouble, d.time_limit_s, 0.0, 1e7, {},
           "wall-time limit per solve in s; 0 = none"});
    t.Add({"warm_start", OptionType::kInt, 0, 0, 1, {},
           "accepted as by every back-end, but the interior point always starts from its own "
           "point: 1 changes nothing"});
    t.Add({"eps_rel", OptionType::kDouble, d.eps_rel, 0.0, 1.0, {},
           "relative tolerance (times the norms of the terms of each residual)"});
    t.Add({"eps_infeasible", OptionType::kDouble, d.eps_infeasible, 0.0, 1.0, {},
           "tolerance of the primal/dual infeasibility certificates (scaled data)"});
    t.Add({"regularisation", OptionType::kDouble, d.regularisation, 0.0, 1e-2, {},
           "static primal and dual regularisation of the KKT matrix (scaled data)"});
    t.Add({"scaling_iterations", OptionType::kInt, d.scaling_iterations, 0, 100, {},
           "Ruiz equilibration iterations; 0 = no scaling"});
    t.Add({"refinement_iterations", OptionType::kInt, d.refinement_iterations, 0, 100, {},
           "iterative-refinement steps per KKT solve (at most)"});
    t.Add({"refinement_tolerance", OptionType::kDouble, d.refinement_tolerance, 0.0, 1.0, {},
           "iterative refinement stops at |residual|_inf <= tol * |rhs|_inf"});
    t.Add({"eliminate_max_row_entries", OptionType::kInt, d.eliminate_max_row_entries, 0, 1e6,
           {},
           "inequality rows with at most this many entries are eliminated into the (1,1) "
           "block of the KKT matrix; 0 = none"});
    t.Add({"check_convexity", OptionType::kInt, 1, 0, 1, {},
           "1 = factorise P + rho*I before solving and reject a non-convex P"});
    t.Add({"polish", OptionType::kInt, d.polish ? 1 : 0, 0, 1, {},
           "1 = polish on the guessed active set (exact boundary solutions; off by default, "
           "docs/qp-solvers.md)"});
    t.Add({"verbose", OptionType::kInt, d.verbose, 0, 2, {}, "1 = one line per iteration"});
    t.Renamed("eps_abs", "tolerance").Renamed("max_iter", "max_iterations");
    return t;
  }();
  return table;
}

const model::OptionTable& DenseSolverOptions() {
  static const model::OptionTable table = [] {
    model::OptionTable t("dense");
    const DenseActiveSetSettings d;
    t.Add({"tolerance", OptionType::kDouble, d.eps_abs, 1e-14, 1.0, {},
           "absolute tolerance: feasibility, and the dual residual left by the proximal loop"});
    t.Add({"max_iterations", OptionType::kInt, d.max_iter, 1, 1e8, {},
           "active-set changes per solve (all proximal iterations)"});
    t.Add({"time_limit_s", OptionType::kDouble, d.time_limit_s, 0.0, 1e7, {},
           "wall-time limit per solve in s; 0 = none"});
    t.Add({"warm_start", OptionType::kInt, 1, 0, 1, {},
           "1 = start from the previous (or the given duals') active set"});
    t.Add({"max_proximal_iter", OptionType::kInt, d.max_proximal_iter, 1, 1e6, {},
           "proximal-point iterations per solve"});
    t.Add({"regularisation", OptionType::kDouble, d.regularisation, 1e-14, 1.0, {},
           "proximal weight eps relative to max(1, max |P_jj|); G = P + eps*I"});
    t.Add({"pd_tolerance", OptionType::kDouble, d.pd_tolerance, 0.0, 1.0, {},
           "P itself is factorised (one run, no proximal loop) when every Cholesky pivot "
           "L_jj^2 exceeds pd_tolerance * P_jj"});
    t.Add({"eps_infeasible", OptionType::kDouble, d.eps_infeasible, 1e-16, 1.0, {},
           "Farkas-certificate tolerance on the original data, checked before primal "
           "infeasibility is reported (|A'y|_inf and u'y+ - l'y- against eps * |y|_inf)"});
    t.Add({"max_variables", OptionType::kInt, d.max_variables, 1, 1e5, {},
           "larger problems are rejected (dense n x n and n x m storage)"});
    t.Add({"verbose", OptionType::kInt, d.verbose, 0, 2, {}, "1 = one line per proximal iteration"});
    t.Renamed("eps_abs", "tolerance").Renamed("max_iter", "max_iterations");
    return t;
  }();
  return table;
}

const model::OptionTable& PdasSolverOptions() {
  static const model::OptionTable table = [] {
    model::OptionTable t("pdas");
    const PdasSettings d;
    t.Add({"tolerance", OptionType::kDouble, d.eps_abs, 1e-14, 1.0, {},
           "absolute tolerance on the final primal residual, dual residual and duality gap "
           "(original data); a bound counts as violated above 1e-2 * tolerance"});
    t.Add({"max_iterations", OptionType::kInt, d.max_iter, 1, 1e6, {},
           "PDAS iterations (one KKT factorisation each) before the interior-point fallback"});
    t.Add({"time_limit_s", OptionType::kDouble, d.time_limit_s, 0.0, 1e7, {},
           "wall-time limit per solve in s, fallback included; 0 = none"});
    t.Add({"warm_start", OptionType::kInt, 1, 0, 1, {},
           "1 = start from the given duals' sides (or the last solve's, shifted by "
           "SetWarmStartShift); 0 = equalities and fixed variables only"});
    t.Add({"pivot_tolerance", OptionType::kDouble, d.pivot_tolerance, 0.0, 1.0, {},
           "KKT pivots of the wrong sign or below this in magnitude are replaced by "
           "+-pivot_delta (then iterative refinement)"});
    t.Add({"pivot_delta", OptionType::kDouble, d.pivot_delta, 1e-16, 1.0, {},
           "magnitude of a replaced KKT pivot"});
    t.Add({"refinement_iterations", OptionType::kInt, d.refinement_iterations, 0, 100, {},
           "iterative-refinement steps against the unregularised KKT system (only when "
           "pivots were replaced)"});
    t.Add({"check_convexity", OptionType::kInt, d.check_convexity, 0, 2, {},
           "reject a non-convex P (LDL' of P + rho*I): 1 = on the first solve of a structure "
           "and whenever a KKT factorisation has a negative variable pivot (P not convex on "
           "the free subspace; a negative direction inside the fixed variables is not seen), "
           "2 = whenever P's values change, 0 = never"});
    t.Add({"verbose", OptionType::kInt, d.verbose, 0, 2, {},
           "1 = one line per iteration; 2 = also the fallback's iterations"});
    t.Renamed("eps_abs", "tolerance").Renamed("max_iter", "max_iterations");
    return t;
  }();
  return table;
}

std::unique_ptr<model::Solver> MakeSparseSolver(const model::SolverOptions& options) {
  return std::make_unique<QpAdapter<SparseIpmSolver>>(
      "sparse", SparseIpmSolver(SparseSettingsFrom(options)));
}

std::unique_ptr<model::Solver> MakeDenseSolver(const model::SolverOptions& options) {
  return std::make_unique<QpAdapter<DenseActiveSetSolver>>(
      "dense", DenseActiveSetSolver(DenseSettingsFrom(options)));
}
std::unique_ptr<model::Solver> MakePdasSolver(const model::SolverOptions& options) {
  return std::make_unique<QpAdapter<PrimalDualActiveSetSolver>>(
      "pdas", PrimalDualActiveSetSolver(PdasSettingsFrom(options)));
}

long PdasFallbacks(const model::Solver& solver) {
  auto* p = dynamic_cast<const QpAdapter<PrimalDualActiveSetSolver>*>(&solver);
  return p != nullptr ? p->core().fallbacks() : 0;
}

const std::string& LastMessage(const model::Solver& solver) {
  static const std::string none;
  if (auto* s = dynamic_cast<const QpAdapter<SparseIpmSolver>*>(&solver)) return s->message();
  if (auto* d = dynamic_cast<const QpAdapter<DenseActiveSetSolver>*>(&solver)) return d->message();
  if (auto* p = dynamic_cast<const QpAdapter<PrimalDualActiveSetSolver>*>(&solver))
    return p->message();
  return none;
}

}  // namespace steplab::qp
