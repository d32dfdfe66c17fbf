// Solver settings passed by name, checked by the back-end that receives them:
// an unknown name or a wrong type is an error (std::invalid_argument), never
// a silent no-op. Each back-end documents its defaults in an OptionTable.
#ifndef STEPLAB_MODEL_SOLVER_OPTIONS_H_
#define STEPLAB_MODEL_SOLVER_OPTIONS_H_

#include <map>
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
};

int GetInt(const SolverOptions& o, const std::string& name);
double GetDouble(const SolverOptions& o, const std::string& name);
const std::string& GetString(const SolverOptions& o, const std::string& name);

}  // namespace steplab::model

#endif  // STEPLAB_MODEL_SOLVER_OPTIONS_H_
