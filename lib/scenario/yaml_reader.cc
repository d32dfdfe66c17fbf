#include "scenario/yaml_reader.h"

#include <set>

#include <cmath>
#include <sstream>
#include <utility>

namespace steplab::scenario {
namespace {

// How a value reads in a message: the scalar text, or its kind.
std::string Describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Undefined:
      return "nothing";
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Scalar:
      return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
  }
  return "?";
}

std::string Num(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

std::string RangeText(double min, double max, bool open_min, bool open_max) {
  if (std::isinf(max) && std::isinf(min)) return "a finite number";
  if (std::isinf(max)) return std::string("a number ") + (open_min ? "> " : ">= ") + Num(min);
  if (std::isinf(min)) return std::string("a number ") + (open_max ? "< " : "<= ") + Num(max);
  return std::string("a number in ") + (open_min ? "(" : "[") + Num(min) + ", " + Num(max) +
         (open_max ? ")" : "]");
}

std::string ChoicesText(const std::vector<std::string>& choices) {
  std::string s;
  for (const auto& c : choices) s += (s.empty() ? "" : "|") + c;
  return s;
}

// "010", "-07", "00.5": YAML 1.1 (and yaml-cpp, for integers) reads a
// leading zero as octal, YAML 1.2 as decimal; either reading may be what the
// author meant, so such a number is refused rather than guessed.
bool HasLeadingZero(const std::string& text) {
  size_t i = 0;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
  return i + 1 < text.size() && text[i] == '0' && text[i + 1] >= '0' && text[i + 1] <= '9';
}

constexpr const char* kLeadingZero = " (without leading zeros: YAML 1.1 reads 010 as octal 8)";

bool ParseFinite(const YAML::Node& n, double* value) {
  if (!n.IsScalar()) return false;
  try {
    *value = n.as<double>();
  } catch (const YAML::Exception&) {
    return false;
  }
  return true;
}

}  // namespace

YamlReader::YamlReader(const YAML::Node& node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    throw InputError(file_ + ": " + (path_.empty() ? "<document>" : path_) +
                     ": expected a mapping, got " + Describe(node_));
  }
  // yaml-cpp keeps both entries of a repeated key and lookups see the first:
  // a later value would be silently ignored, so a repeat is an error.
  if (node_.IsMap()) {
    std::set<std::string> keys;
    for (const auto& kv : node_) {
      const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : std::string("<non-scalar key>");
      if (!keys.insert(k).second)
        throw InputError(file_ + ": " + KeyPath(k) + ": expected each key once, got it twice");
    }
  }
}

std::string YamlReader::KeyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void YamlReader::Fail(const std::string& key, const std::string& expected,
                      const std::string& got) const {
  throw InputError(file_ + ": " + KeyPath(key) + ": expected " + expected +
                   (got.empty() ? "" : ", got " + got));
}

bool YamlReader::Has(const std::string& key) const {
  if (!node_.IsMap()) return false;
  const YAML::Node& n = node_;
  return static_cast<bool>(n[key]);
}

double YamlReader::Double(const std::string& key, double default_value, double min, double max,
                          bool open_min, bool open_max) {
  seen_.insert(key);
  if (!Has(key)) return default_value;
  return RequiredDouble(key, min, max, open_min, open_max);
}

double YamlReader::RequiredDouble(const std::string& key, double min, double max, bool open_min,
                                  bool open_max) {
  seen_.insert(key);
  const std::string range = RangeText(min, max, open_min, open_max);
  if (!Has(key)) Fail(key, range, "nothing (the key is missing)");
  const YAML::Node n = static_cast<const YAML::Node&>(node_)[key];
  double v = 0;
  if (n.IsScalar() && HasLeadingZero(n.Scalar())) Fail(key, range + kLeadingZero, Describe(n));
  if (!ParseFinite(n, &v)) Fail(key, range, Describe(n));
  if (!std::isfinite(v)) Fail(key, range, Describe(n));
  const bool below = open_min ? !(v > min) : !(v >= min);
  const bool above = open_max ? !(v < max) : !(v <= max);
  if (below || above) Fail(key, range, Num(v));
  return v;
}

int YamlReader::Int(const std::string& key, int default_value, int min, int max) {
  seen_.insert(key);
  if (!Has(key)) return default_value;
  return RequiredInt(key, min, max);
}

int YamlReader::RequiredInt(const std::string& key, int min, int max) {
  seen_.insert(key);
  const std::string range = "an integer in [" + std::to_string(min) + ", " +
                            std::to_string(max) + "]";
  if (!Has(key)) Fail(key, range, "nothing (the key is missing)");
  const YAML::Node n = static_cast<const YAML::Node&>(node_)[key];
  long long v = 0;
  if (n.IsScalar() && HasLeadingZero(n.Scalar())) Fail(key, range + kLeadingZero, Describe(n));
  bool ok = n.IsScalar();
  if (ok) {
    try {
      v = n.as<long long>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok) Fail(key, range, Describe(n));
  if (v < min || v > max) Fail(key, range, std::to_string(v));
  return static_cast<int>(v);
}

bool YamlReader::Bool(const std::string& key, bool default_value) {
  seen_.insert(key);
  if (!Has(key)) return default_value;
  const YAML::Node n = static_cast<const YAML::Node&>(node_)[key];
  bool v = false;
  bool ok = n.IsScalar();
  if (ok) {
    try {
      v = n.as<bool>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  if (!ok) Fail(key, "true or false", Describe(n));
  return v;
}

std::string YamlReader::String(const std::string& key, const std::string& default_value,
                               const std::vector<std::string>& choices) {
  seen_.insert(key);
  if (!Has(key)) return default_value;
  return RequiredString(key, choices);
}

std::string YamlReader::RequiredString(const std::string& key,
                                       const std::vector<std::string>& choices) {
  seen_.insert(key);
  const std::string expected = choices.empty() ? "a string" : "one of " + ChoicesText(choices);
  if (!Has(key)) Fail(key, expected, "nothing (the key is missing)");
  const YAML::Node n = static_cast<const YAML::Node&>(node_)[key];
  if (!n.IsScalar()) Fail(key, expected, Describe(n));
  const std::string v = n.Scalar();
  if (!choices.empty()) {
    bool found = false;
    for (const auto& c : choices) found = found || c == v;
    if (!found) Fail(key, expected, "'" + v + "'");
  }
  return v;
}

std::vector<double> YamlReader::Vector(const std::string& key,
                                       const std::vector<double>& default_value, int size,
                                       double min, double max) {
  seen_.insert(key);
  if (!Has(key)) return default_value;
  const std::string expected =
      "a list of " + std::to_string(size) + " numbers, each " + RangeText(min, max, false, false);
  const YAML::Node n = static_cast<const YAML::Node&>(node_)[key];
  if (!n.IsSequence()) Fail(key, expected, Describe(n));
  if (static_cast<int>(n.size()) != size) {
    Fail(key, expected, "a list of " + std::to_string(n.size()));
  }
  std::vector<double> out(size);
  for (int i = 0; i < size; ++i) {
    double v = 0;
    const YAML::Node e = n[i];
    if (e.IsScalar() && HasLeadingZero(e.Scalar())) {
      Fail(key + "[" + std::to_string(i) + "]", RangeText(min, max, false, false) + kLeadingZero,
           Describe(e));
    }
    if (!ParseFinite(e, &v) || !std::isfinite(v)) {
      Fail(key + "[" + std::to_string(i) + "]", RangeText(min, max, false, false), Describe(e));
    }
    if (v < min || v > max) {
      Fail(key + "[" + std::to_string(i) + "]", RangeText(min, max, false, false), Num(v));
    }
    out[i] = v;
  }
  return out;
}

YamlReader YamlReader::Child(const std::string& key) {
  seen_.insert(key);
  if (!Has(key)) return YamlReader(YAML::Node(YAML::NodeType::Null), file_, KeyPath(key));
  const YAML::Node n = static_cast<const YAML::Node&>(node_)[key];
  if (!n.IsMap() && !n.IsNull()) Fail(key, "a mapping", Describe(n));
  return YamlReader(n, file_, KeyPath(key));
}

YAML::Node YamlReader::Raw(const std::string& key) {
  seen_.insert(key);
  if (!Has(key)) return YAML::Node(YAML::NodeType::Null);
  return static_cast<const YAML::Node&>(node_)[key];
}

void YamlReader::Finish() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (seen_.count(key) == 0) {
      std::string known;
      for (const auto& k : seen_) known += (known.empty() ? "" : ", ") + k;
      Fail(key, known.empty() ? "no keys here" : "one of the keys " + known,
           "an unknown key");
    }
  }
}

}  // namespace steplab::scenario
