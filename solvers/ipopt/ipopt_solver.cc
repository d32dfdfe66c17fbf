#include "ipopt/ipopt_solver.h"

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "ipopt/ipopt_nlp.h"

namespace steplab::ipopt {
namespace {

using model::OptionType;
using model::OptionValue;
using Clock = std::chrono::steady_clock;

// steplab options that are also Ipopt options of the same name and meaning.
const char* const kForwarded[] = {"print_level", "linear_solver", "sb"};
// The Ipopt options a common steplab option sets (docs/ipopt.md): giving
// both is an error, and an option_file's lines for them are dropped when the
// common option is given.
const char* const kToleranceIpopt[] = {"tol", "constr_viol_tol", "dual_inf_tol",
                                       "compl_inf_tol"};
const char* const kIterationsIpopt[] = {"max_iter"};

// Ipopt options steplab sets itself, and what to use instead.
struct Managed {
  const char* name;
  const char* instead;
};
const Managed kManaged[] = {
    {"option_file_name", "the steplab option 'option_file'"},
    {"warm_start_init_point", "the steplab option 'warm_start'"},
    {"jac_c_constant", "nothing: steplab sets it from the problem (yes for LP/QP)"},
    {"jac_d_constant", "nothing: steplab sets it from the problem (yes for LP/QP)"},
    {"hessian_constant", "nothing: steplab sets it from the problem (yes for LP/QP)"},
    {"nlp_lower_bound_inf", "nothing: steplab passes -model::kInfinity (-1e20)"},
    {"nlp_upper_bound_inf", "nothing: steplab passes model::kInfinity (1e20)"},
};

std::string Text(const OptionValue& v) {
  std::ostringstream s;
  if (std::holds_alternative<int>(v)) s << "int " << std::get<int>(v);
  else if (std::holds_alternative<double>(v)) s << "double " << std::get<double>(v);
  else s << "string \"" << std::get<std::string>(v) << '"';
  return s.str();
}

std::string RangeText(const Ipopt::RegisteredOption& o) {
  std::ostringstream s;
  if (o.Type() == Ipopt::OT_Integer) {
    s << "[" << (o.HasLower() ? std::to_string(o.LowerInteger()) : "-inf") << ", "
      << (o.HasUpper() ? std::to_string(o.UpperInteger()) : "inf") << "]";
  } else {
    s << (o.HasLower() && o.LowerStrict() ? "(" : "[");
    if (o.HasLower()) s << o.LowerNumber(); else s << "-inf";
    s << ", ";
    if (o.HasUpper()) s << o.UpperNumber(); else s << "inf";
    s << (o.HasUpper() && o.UpperStrict() ? ")" : "]");
  }
  return s.str();
}

// Checks `value` against Ipopt's registered option `name` and sets it.
// Throws std::invalid_argument for an unknown name, a wrong type, an
// out-of-range number or a string Ipopt does not accept.
void SetIpoptOption(Ipopt::IpoptApplication& app, const std::string& name,
                    const OptionValue& value) {
  Ipopt::SmartPtr<const Ipopt::RegisteredOption> reg = app.RegOptions()->GetOption(name);
  if (Ipopt::IsNull(reg)) {
    std::string known;
    for (const auto& s : IpoptSolver::Options().specs()) known += (known.empty() ? "" : ", ") + s.name;
    throw std::invalid_argument("ipopt: unknown option '" + name +
                                "' (neither a steplab option [" + known +
                                "] nor an option registered by Ipopt 3.11)");
  }
  const std::string prefix = "ipopt: option '" + name + "' ";
  bool ok = false;
  switch (reg->Type()) {
    case Ipopt::OT_Number: {
      if (std::holds_alternative<std::string>(value))
        throw std::invalid_argument(prefix + "expects a number, got " + Text(value));
      const double x = std::holds_alternative<int>(value) ? std::get<int>(value)
                                                          : std::get<double>(value);
      if (!std::isfinite(x) || !reg->IsValidNumberSetting(x))
        throw std::invalid_argument(prefix + "= " + Text(value) + " is out of Ipopt's range " +
                                    RangeText(*reg));
      ok = app.Options()->SetNumericValue(name, x);
      break;
    }
    case Ipopt::OT_Integer: {
      if (!std::holds_alternative<int>(value))
        throw std::invalid_argument(prefix + "expects an int, got " + Text(value));
      if (!reg->IsValidIntegerSetting(std::get<int>(value)))
        throw std::invalid_argument(prefix + "= " + Text(value) + " is out of Ipopt's range " +
                                    RangeText(*reg));
      ok = app.Options()->SetIntegerValue(name, std::get<int>(value));
      break;
    }
    case Ipopt::OT_String: {
      if (!std::holds_alternative<std::string>(value))
        throw std::invalid_argument(prefix + "expects a string, got " + Text(value));
      const std::string& v = std::get<std::string>(value);
      if (!reg->IsValidStringSetting(v)) {
        std::string list;
        for (const auto& e : reg->GetValidStrings()) list += (list.empty() ? "" : "|") + e.value_;
        throw std::invalid_argument(prefix + "= \"" + v + "\", expected one of " + list);
      }
      ok = app.Options()->SetStringValue(name, v);
      break;
    }
    default:
      break;
  }
  if (!ok) throw std::invalid_argument(prefix + "was rejected by Ipopt (value " + Text(value) + ")");
}

const char* YesNo(bool b) { return b ? "yes" : "no"; }

// Reads an Ipopt options file as Ipopt does: whitespace-separated name/value
// pairs, '#' starts a comment to the end of the line, "..." quotes a value.
std::vector<std::pair<std::string, std::string>> ReadOptionFile(const std::string& path) {
  std::ifstream in(path);
  if (!in.good()) throw std::invalid_argument("ipopt: option_file '" + path + "' cannot be read");
  std::vector<std::string> tokens;
  std::string token;
  bool quoted = false;
  char c;
  auto flush = [&] {
    if (!token.empty()) tokens.push_back(token);
    token.clear();
  };
  while (in.get(c)) {
    if (quoted) {
      token += c;
      if (c == '"') quoted = false;
    } else if (c == '#') {
      flush();
      while (in.get(c) && c != '\n') {
      }
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      flush();
    } else {
      token += c;
      if (c == '"') quoted = true;
    }
  }
  flush();
  if (tokens.size() % 2 != 0)
    throw std::invalid_argument("ipopt: option_file '" + path + "': option '" + tokens.back() +
                                "' has no value");
  std::vector<std::pair<std::string, std::string>> pairs;
  for (size_t i = 0; i < tokens.size(); i += 2) pairs.emplace_back(tokens[i], tokens[i + 1]);
  return pairs;
}

}  // namespace

const model::OptionTable& IpoptSolver::Options() {
  static const model::OptionTable table = [] {
    model::OptionTable t("ipopt");
    const double kBig = 1e300;
    t.Add({"tolerance", OptionType::kDouble, 0.0, 0, kBig, {},
           "> 0: Ipopt's tol, constr_viol_tol, dual_inf_tol and compl_inf_tol (unscaled "
           "primal, dual residual and complementarity); 0 = Ipopt's defaults (tol 1e-8 on the "
           "scaled error, constr_viol_tol 1e-4, dual_inf_tol 1, compl_inf_tol 1e-4)"});
    t.Add({"max_iterations", OptionType::kInt, 3000, 0, INT_MAX, {},
           "Ipopt's max_iter (Ipopt's default)"});
    t.Add({"time_limit_s", OptionType::kDouble, 0.0, 0, kBig, {},
           "wall-time limit per solve in s, checked after each Ipopt iteration; 0 = none "
           "(Ipopt's CPU-time limit is its own option max_cpu_time)"});
    t.Add({"warm_start", OptionType::kInt, 0, 0, 1, {},
           "1 = start from the x, y_rows, y_bounds of the solution passed in when it is sized "
           "for the problem (Ipopt's warm_start_init_point)"});
    t.Add({"print_level", OptionType::kInt, 0, 0, 12, {},
           "Ipopt's console output level (steplab default 0 = silent; Ipopt's is 5)"});
    t.Add({"linear_solver", OptionType::kString, std::string("mumps"), 0, 0, {},
           "sparse symmetric indefinite solver; Debian's Ipopt has mumps (ma27, ma57, ... need "
           "libhsl)"});
    t.Add({"sb", OptionType::kString, std::string("yes"), 0, 0, {"yes", "no"},
           "suppress Ipopt's once-per-process banner (steplab default yes; Ipopt's is no)"});
    t.Add({"hessian_approximation", OptionType::kString, std::string("auto"), 0, 0,
           {"auto", "exact", "limited-memory"},
           "auto: exact when every nonlinear term has a Hessian (LP/QP always), else L-BFGS"});
    t.Add({"option_file", OptionType::kString, std::string(""), 0, 0, {},
           "Ipopt options file to read; empty (default) = read none, not even ./ipopt.opt"});
    return t;
  }();
  return table;
}

const std::vector<std::string>& IpoptSolver::ManagedIpoptOptions() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& m : kManaged) v.push_back(m.name);
    return v;
  }();
  return names;
}

struct IpoptSolver::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<internal::ProblemTnlp> tnlp;
  model::SolverOptions options;
  std::string hessian_approximation;
  bool warm_start = false;
  double time_limit_s = 0;
  int max_iter = 0;  // Ipopt's, for the message
};

IpoptSolver::IpoptSolver(const model::SolverOptions& options) : impl_(std::make_unique<Impl>()) {
  // Split: steplab's own options vs. Ipopt pass-through options.
  model::SolverOptions own, passthrough;
  for (const auto& [name, value] : options) {
    bool is_own = false;
    for (const auto& s : Options().specs()) is_own = is_own || s.name == name;
    for (const auto& m : kManaged)
      if (name == m.name)
        throw std::invalid_argument(std::string("ipopt: option '") + name +
                                    "' is set by steplab for each solve; use " + m.instead);
    (is_own ? own : passthrough)[name] = value;
  }
  impl_->options = Options().Resolve(own);
  impl_->hessian_approximation = model::GetString(impl_->options, "hessian_approximation");
  impl_->warm_start = model::GetInt(impl_->options, "warm_start") != 0;
  impl_->time_limit_s = model::GetDouble(impl_->options, "time_limit_s");
  const double tolerance = model::GetDouble(impl_->options, "tolerance");
  // Ipopt names a given common option sets, which may not be given as well.
  std::vector<std::string> set_by_common;
  if (tolerance > 0)
    for (const char* n : kToleranceIpopt) set_by_common.emplace_back(n);
  if (own.count("max_iterations") != 0)
    for (const char* n : kIterationsIpopt) set_by_common.emplace_back(n);
  for (const auto& name : set_by_common)
    if (passthrough.count(name) != 0)
      throw std::invalid_argument("ipopt: option '" + name + "' and the common option '" +
                                  (name == "max_iter" ? "max_iterations" : "tolerance") +
                                  "' both given; give one");
  const std::string option_file = model::GetString(impl_->options, "option_file");

  impl_->app = new Ipopt::IpoptApplication();
  Ipopt::IpoptApplication& app = *impl_->app;
  // An exception thrown by a term's code leaves Solve as it is, instead of
  // becoming Ipopt's NonIpopt_Exception_Thrown.
  app.RethrowNonIpoptException(true);
  for (const char* name : kForwarded) SetIpoptOption(app, name, impl_->options.at(name));
  SetIpoptOption(app, "max_iter", impl_->options.at("max_iterations"));
  if (tolerance > 0)
    for (const char* name : kToleranceIpopt) SetIpoptOption(app, name, tolerance);
  SetIpoptOption(app, "nlp_lower_bound_inf", -model::kInfinity);
  SetIpoptOption(app, "nlp_upper_bound_inf", model::kInfinity);
  impl_->max_iter = model::GetInt(impl_->options, "max_iterations");
  for (const auto& [name, value] : passthrough) {
    SetIpoptOption(app, name, value);
    impl_->options[name] = value;
    if (name == "max_iter") impl_->max_iter = std::get<int>(value);
  }

  // ipopt.opt policy: Initialize("") reads no file at all. Only an explicit
  // option_file is read. Its values win over steplab's defaults (set above,
  // before the file), options given explicitly to steplab win over the file
  // (their lines are dropped: Ipopt 3.11 would let the file win), and the
  // options steplab manages may not appear in it.
  Ipopt::ApplicationReturnStatus init;
  if (option_file.empty()) {
    init = app.Initialize("");
  } else {
    std::ostringstream kept;
    for (const auto& [name, value] : ReadOptionFile(option_file)) {
      for (const auto& m : kManaged)
        if (name == m.name)
          throw std::invalid_argument("ipopt: option_file '" + option_file + "' sets '" + name +
                                      "', which steplab sets for each solve; use " + m.instead);
      if (name == "hessian_approximation")
        throw std::invalid_argument("ipopt: option_file '" + option_file +
                                    "' sets 'hessian_approximation'; use the steplab option");
      const bool by_common = std::find(set_by_common.begin(), set_by_common.end(), name) !=
                             set_by_common.end();
      if (options.count(name) == 0 && !by_common) kept << name << ' ' << value << '\n';
    }
    std::istringstream stream(kept.str());
    init = app.Initialize(stream);
  }
  if (init != Ipopt::Solve_Succeeded)
    throw std::invalid_argument("ipopt: initialisation failed (" + std::string(IpoptStatusName(init)) +
                                ")" + (option_file.empty() ? "" : " reading option_file '" +
                                                                       option_file + "'"));
  impl_->tnlp = new internal::ProblemTnlp();
}

IpoptSolver::~IpoptSolver() = default;

const model::SolverOptions& IpoptSolver::options() const { return impl_->options; }

model::SolveStatus IpoptSolver::Solve(model::Problem& problem, model::Solution* solution) {
  if (solution == nullptr) throw std::invalid_argument("IpoptSolver::Solve: null solution");
  const auto t0 = Clock::now();
  model::Solution& s = *solution;
  s.backend = name();
  const int n = problem.num_variables(), m = problem.nlp_num_rows();
  const model::ProblemType type = problem.type();
  const bool has_exact = problem.NlpHasExactHessian();

  s.selection[0] = '\0';
  auto reject = [&](const char* why) {
    s.status = model::SolveStatus::kInvalidProblem;
    s.solver_status = why;
    if (std::strcmp(why, "Invalid_Problem_Data") != 0)
      model::FormatText(s.message, model::kSolutionMessageSize, "%s", why);
    s.iterations = 0;
    s.timing = {};
    s.timing.total_s = std::chrono::duration<double>(Clock::now() - t0).count();
    return s.status;
  };
  if (n == 0) return reject("Empty_Problem");
  // NaN/Inf data: Ipopt would solve around it (a NaN row bound "solved").
  if (model::FindInvalidData(problem, s.message, model::kSolutionMessageSize))
    return reject("Invalid_Problem_Data");
  bool exact = has_exact;
  if (impl_->hessian_approximation == "limited-memory") exact = false;
  if (impl_->hessian_approximation == "exact" && !has_exact)
    return reject("Exact_Hessian_Unavailable");

  const bool warm = impl_->warm_start && s.x.size() == n && s.y_rows.size() == m &&
                    s.y_bounds.size() == n;
  // Constant derivatives: always for LP/QP. For an NLP, Ipopt's equality
  // rows (l = u) or inequality rows are constant when no nonlinear row is of
  // that kind.
  bool jac_c_constant = true, jac_d_constant = true;
  if (type == model::ProblemType::kNLP) {
    for (int t = 0; t < problem.num_nonlinear_constraints(); ++t) {
      const auto& c = problem.nonlinear_constraint(t);
      if (c.lower.size() != c.rows() || c.upper.size() != c.rows()) continue;  // see NlpRowBounds
      for (int i = 0; i < c.rows(); ++i) {
        if (c.lower[i] == c.upper[i]) jac_c_constant = false;
        else jac_d_constant = false;
      }
    }
  }
  const bool hessian_constant = type != model::ProblemType::kNLP && exact;
  Ipopt::OptionsList& opts = *impl_->app->Options();
  opts.SetStringValue("hessian_approximation", exact ? "exact" : "limited-memory");
  opts.SetStringValue("jac_c_constant", YesNo(jac_c_constant));
  opts.SetStringValue("jac_d_constant", YesNo(jac_d_constant));
  opts.SetStringValue("hessian_constant", YesNo(hessian_constant));
  opts.SetStringValue("warm_start_init_point", YesNo(warm));

  internal::ProblemTnlp& tnlp = *impl_->tnlp;
  tnlp.Bind(&problem, solution, warm, exact);
  tnlp.SetTimeLimit(t0, impl_->time_limit_s);
  // Bind() times itself as update (set-up) time.
  const auto t_opt = Clock::now();
  const Ipopt::ApplicationReturnStatus status = impl_->app->OptimizeTNLP(impl_->tnlp);
  const double optimize_s = std::chrono::duration<double>(Clock::now() - t_opt).count();

  s.status = StatusFromIpopt(status);
  s.solver_status = IpoptStatusName(status);
  if (status == Ipopt::User_Requested_Stop && tnlp.timed_out()) {
    // steplab's wall-time limit (Ipopt 3.14 names it so; 3.11 has none).
    s.status = model::SolveStatus::kTimeLimit;
    s.solver_status = "Maximum_WallTime_Exceeded";
  }
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = impl_->app->Statistics();
  s.iterations = (tnlp.finalized() && Ipopt::IsValid(stats)) ? stats->IterationCount() : 0;
  if (s.status == model::SolveStatus::kTimeLimit && tnlp.timed_out())
    model::FormatText(s.message, model::kSolutionMessageSize,
                      "%s (time_limit_s = %g) after %d iterations", s.solver_status,
                      impl_->time_limit_s, s.iterations);
  else if (s.status == model::SolveStatus::kIterationLimit)
    model::FormatText(s.message, model::kSolutionMessageSize, "%s (max_iter = %d)",
                      s.solver_status, impl_->max_iter);
  else
    model::FormatText(s.message, model::kSolutionMessageSize, "%s after %d iterations",
                      s.solver_status, s.iterations);
  if (!tnlp.finalized()) {
    // Ipopt stopped before it had an iterate: report the initial point.
    s.x.resize(n);
    problem.NlpInitialPoint(s.x.data());
    s.y_rows.setZero(m);
    s.y_bounds.setZero(n);
    s.objective = std::numeric_limits<double>::quiet_NaN();
    s.primal_residual = s.dual_residual = s.duality_gap =
        std::numeric_limits<double>::infinity();
  }
  s.timing.update_s = tnlp.update_s();
  s.timing.evaluation_s = tnlp.evaluation_s();
  // Ipopt's set-up callbacks and evaluations ran inside OptimizeTNLP.
  const double bind_s = tnlp.bind_s();
  s.timing.solver_s =
      std::max(0.0, optimize_s - (tnlp.update_s() - bind_s) - tnlp.evaluation_s());
  s.timing.total_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return s.status;
}

model::SolveStatus StatusFromIpopt(int code) {
  using S = model::SolveStatus;
  switch (static_cast<Ipopt::ApplicationReturnStatus>(code)) {
    case Ipopt::Solve_Succeeded: return S::kSolved;
    case Ipopt::Solved_To_Acceptable_Level: return S::kSolvedInaccurate;
    case Ipopt::Feasible_Point_Found: return S::kSolvedInaccurate;
    case Ipopt::Infeasible_Problem_Detected: return S::kPrimalInfeasible;
    case Ipopt::Diverging_Iterates: return S::kDualInfeasible;
    case Ipopt::Maximum_Iterations_Exceeded: return S::kIterationLimit;
    case Ipopt::Maximum_CpuTime_Exceeded: return S::kTimeLimit;
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return S::kInvalidProblem;
    case Ipopt::Invalid_Problem_Definition: return S::kInvalidProblem;
    case Ipopt::Invalid_Option: return S::kInvalidProblem;
    case Ipopt::Search_Direction_Becomes_Too_Small:
    case Ipopt::User_Requested_Stop:
    case Ipopt::Restoration_Failed:
    case Ipopt::Error_In_Step_Computation:
    case Ipopt::Invalid_Number_Detected:
    case Ipopt::Unrecoverable_Exception:
    case Ipopt::NonIpopt_Exception_Thrown:
    case Ipopt::Insufficient_Memory:
    case Ipopt::Internal_Error: return S::kNumericalFailure;
  }
  return S::kNumericalFailure;
}

const char* IpoptStatusName(int code) {
  switch (static_cast<Ipopt::ApplicationReturnStatus>(code)) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "Unknown_Ipopt_Status";
}

}  // namespace steplab::ipopt
