#include "model/solver_options.h"

#include <climits>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace steplab::model {
namespace {

const char* TypeName(OptionType t) {
  switch (t) {
    case OptionType::kInt: return "int";
    case OptionType::kDouble: return "double";
    case OptionType::kString: return "string";
  }
  return "?";
}

std::string ValueText(const OptionValue& v) {
  std::ostringstream s;
  if (std::holds_alternative<int>(v)) s << std::get<int>(v);
  else if (std::holds_alternative<double>(v)) s << std::get<double>(v);
  else s << '"' << std::get<std::string>(v) << '"';
  return s.str();
}

// A range end for Describe(): ±inf for the "no bound" defaults, integers
// without exponent.
std::string BoundText(double v, OptionType type) {
  if (v <= -1e300) return "-inf";
  if (v >= 1e300) return "inf";
  std::ostringstream s;
  if (type == OptionType::kInt)
    s << static_cast<long long>(v);
  else
    s << v;
  return s.str();
}

}  // namespace

OptionTable& OptionTable::Add(OptionSpec spec) {
  specs_.push_back(std::move(spec));
  return *this;
}

OptionTable& OptionTable::Renamed(std::string old_name, std::string new_name) {
  renamed_.emplace_back(std::move(old_name), std::move(new_name));
  return *this;
}

const OptionSpec* OptionTable::Find(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

bool IsCommonOption(const std::string& name) {
  for (const char* c : kCommonOptions)
    if (name == c) return true;
  return false;
}

namespace {
bool ParseInt(const std::string& text, int* out) {
  if (text.empty()) return false;
  size_t used = 0;
  try {
    const long long v = std::stoll(text, &used);
    if (used != text.size() || v < INT_MIN || v > INT_MAX) return false;
    *out = static_cast<int>(v);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}
bool ParseDouble(const std::string& text, double* out) {
  if (text.empty()) return false;
  size_t used = 0;
  try {
    *out = std::stod(text, &used);
    return used == text.size();
  } catch (const std::exception&) {
    return false;
  }
}
}  // namespace

OptionValue ParseOptionText(const OptionSpec& spec, const std::string& text) {
  switch (spec.type) {
    case OptionType::kInt: {
      int v = 0;
      if (!ParseInt(text, &v))
        throw std::invalid_argument("option '" + spec.name + "' expects an int, got \"" + text +
                                    "\"");
      return v;
    }
    case OptionType::kDouble: {
      double v = 0;
      if (!ParseDouble(text, &v))
        throw std::invalid_argument("option '" + spec.name + "' expects a double, got \"" + text +
                                    "\"");
      return v;
    }
    case OptionType::kString:
      return text;
  }
  return text;
}

OptionValue GuessOptionValue(const std::string& text) {
  int i = 0;
  if (ParseInt(text, &i)) return i;
  double d = 0;
  if (ParseDouble(text, &d)) return d;
  return text;
}

SolverOptions OptionTable::Resolve(const SolverOptions& given) const {
  SolverOptions out;
  for (const auto& spec : specs_) out[spec.name] = spec.default_value;
  for (const auto& [name, value] : given) {
    const OptionSpec* spec = nullptr;
    for (const auto& s : specs_)
      if (s.name == name) spec = &s;
    if (spec == nullptr) {
      for (const auto& [old_name, new_name] : renamed_)
        if (old_name == name)
          throw std::invalid_argument(solver_ + ": unknown option '" + name + "' (renamed: use '" +
                                      new_name + "')");
      std::string known;
      for (const auto& s : specs_) known += (known.empty() ? "" : ", ") + s.name;
      throw std::invalid_argument(solver_ + ": unknown option '" + name + "' (known: " + known +
                                  ")");
    }
    auto bad_type = [&] {
      throw std::invalid_argument(solver_ + ": option '" + name + "' expects a " +
                                  TypeName(spec->type) + ", got " + ValueText(value));
    };
    OptionValue v = value;
    switch (spec->type) {
      case OptionType::kInt:
        if (!std::holds_alternative<int>(v)) bad_type();
        break;
      case OptionType::kDouble:
        if (std::holds_alternative<int>(v)) v = static_cast<double>(std::get<int>(v));
        if (!std::holds_alternative<double>(v)) bad_type();
        break;
      case OptionType::kString:
        if (!std::holds_alternative<std::string>(v)) bad_type();
        break;
    }
    if (spec->type != OptionType::kString) {
      const double x = std::holds_alternative<int>(v) ? std::get<int>(v) : std::get<double>(v);
      if (!std::isfinite(x) || x < spec->min || x > spec->max) {
        std::ostringstream s;
        s << solver_ << ": option '" << name << "' = " << ValueText(v) << " is out of range ["
          << spec->min << ", " << spec->max << "]";
        throw std::invalid_argument(s.str());
      }
    } else if (!spec->choices.empty()) {
      bool ok = false;
      for (const auto& c : spec->choices) ok = ok || c == std::get<std::string>(v);
      if (!ok) {
        std::string list;
        for (const auto& c : spec->choices) list += (list.empty() ? "" : "|") + c;
        throw std::invalid_argument(solver_ + ": option '" + name + "' = " + ValueText(v) +
                                    ", expected one of " + list);
      }
    }
    out[name] = v;
  }
  return out;
}

std::string OptionTable::Describe() const {
  std::ostringstream s;
  s << "| option | type | default | range | meaning |\n|---|---|---|---|---|\n";
  for (const auto& o : specs_) {
    s << "| `" << o.name << "` | " << TypeName(o.type) << " | " << ValueText(o.default_value)
      << " | ";
    if (o.type == OptionType::kString) {
      if (o.choices.empty()) s << "any";
      for (size_t i = 0; i < o.choices.size(); ++i) s << (i ? ", " : "") << o.choices[i];
    } else {
      s << "[" << BoundText(o.min, o.type) << ", " << BoundText(o.max, o.type) << "]";
    }
    s << " | " << o.doc << " |\n";
  }
  return s.str();
}

namespace {
const OptionValue& Find(const SolverOptions& o, const std::string& name) {
  auto it = o.find(name);
  if (it == o.end()) throw std::invalid_argument("option '" + name + "' is not set");
  return it->second;
}
}  // namespace

int GetInt(const SolverOptions& o, const std::string& name) {
  return std::get<int>(Find(o, name));
}
double GetDouble(const SolverOptions& o, const std::string& name) {
  const auto& v = Find(o, name);
  return std::holds_alternative<int>(v) ? std::get<int>(v) : std::get<double>(v);
}
const std::string& GetString(const SolverOptions& o, const std::string& name) {
  return std::get<std::string>(Find(o, name));
}

}  // namespace steplab::model
