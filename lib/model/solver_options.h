// Solver settings passed by name, checked by the back-end that receives them
// when the solver is made: an unknown name or a wrong type is an error
// (std::invalid_argument), never a silent no-op. Each back-end documents its
// defaults in an OptionTable.
//
// Common options: every back-end (ipopt, sparse, dense, pdas, auto) accepts
// the names in kCommonOptions with the same type and meaning (the default
// may differ per back-end; docs/qp-solvers.md, "Options common to every
// back-end"):
//   tolerance       double  absolute tolerance on the returned point's primal
//                           residual, dual residual and duality gap
//                           (unscaled data, infinity norm)
//   max_iterations  int     the back-end's iteration limit (its own unit)
//   time_limit_s    double  wall-time limit per solve in s; 0 = none
//   warm_start      int     1 = start from the solution passed in / the last
//                           solve; 0 = cold
#ifndef STEPLAB_MODEL_SOLVER_OPTIONS_H_
#define STEPLAB_MODEL_SOLVER_OPTIONS_H_

#include <map>
#include <utility>
#include <string>
#include <variant>
#include <vector>

namespace steplab::model {

using OptionValue = std::variant<int, double, std::string>;
using SolverOptions = std::map<std::string, OptionValue>;

enum class OptionType { kInt, kDouble, kString };

struct OptionSpec {
  std::string name;
  OptionType type;
  OptionValue default_value;
  double min = -1e300, max = 1e300;      // numeric range, inclusive
  std::vector<std::string> choices;       // allowed strings; empty = any
  std::string doc;                        // one line, with the unit
};

// The options a back-end accepts, with defaults, ranges and docs.
class OptionTable {
 public:
  explicit OptionTable(std::string solver_name) : solver_(std::move(solver_name)) {}
  OptionTable& Add(OptionSpec spec);
  // An option's former name: passing it is still an error, whose message
  // names the new one.
  OptionTable& Renamed(std::string old_name, std::string new_name);
  // Whether `name` is in the table.
  bool Has(const std::string& name) const { return Find(name) != nullptr; }
  const OptionSpec* Find(const std::string& name) const;

  // Merges `given` over the defaults. Throws std::invalid_argument naming the
  // solver and the option for an unknown name, a wrong type (an int is
  // accepted where a double is expected), a value out of range or a string
  // that is not one of the choices.
  SolverOptions Resolve(const SolverOptions& given) const;

  const std::vector<OptionSpec>& specs() const { return specs_; }
  const std::string& solver_name() const { return solver_; }
  // A Markdown table (name, type, default, range, doc) for docs and --help.
  std::string Describe() const;

 private:
  std::string solver_;
  std::vector<OptionSpec> specs_;
  std::vector<std::pair<std::string, std::string>> renamed_;  // old, new
};

// The options every back-end accepts under the same name and type (above).
inline constexpr const char* kCommonOptions[] = {"tolerance", "max_iterations", "time_limit_s",
                                                 "warm_start"};
bool IsCommonOption(const std::string& name);

// A value for `spec` parsed from text ("1e-8", "50", "yes"): an int for an
// int option, a double for a double one, the text for a string one. Throws
// std::invalid_argument naming the option and the expected type.
OptionValue ParseOptionText(const OptionSpec& spec, const std::string& text);
// Without a spec: an int if the text is one, else a double if it is one,
// else the text.
OptionValue GuessOptionValue(const std::string& text);

int GetInt(const SolverOptions& o, const std::string& name);
double GetDouble(const SolverOptions& o, const std::string& name);
const std::string& GetString(const SolverOptions& o, const std::string& name);

}  // namespace steplab::model

#endif  // STEPLAB_MODEL_SOLVER_OPTIONS_H_
