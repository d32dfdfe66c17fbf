// The grid of a `steplab sweep` (docs/sweeps.md): the axes parsed from the
// flags, the runs as a mixed-radix numbering of grid points, the --set edits
// of the scenario's YAML tree, and the grid's fingerprint (what a shard and
// a merge check to know that rows come from the same grid). Header-only (the
// steplab executable is built from main.cc and *_command.cc files).
//
// Grid order, outermost to innermost: controller configuration (controller,
// IS-MPC tail, IS-MPC formulation), plant, each --set key in the order
// given, direction, offset, force. Run i of the grid is the i-th point in
// that order; shard I of N holds the runs with i mod N == I.
#ifndef STEPLAB_CLI_SWEEP_GRID_H_
#define STEPLAB_CLI_SWEEP_GRID_H_

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "scenario/input_error.h"
#include "scenario/scenario.h"

namespace steplab::cli::sweep {

// Largest number of runs one sweep may have.
constexpr double kMaxRuns = 1e7;
// "Not applicable" in a grid coordinate (a DCM run has no tail).
inline const std::string kNotApplicable = "-";

struct ControllerConfig {
  std::string controller, tail, formulation;  // tail, formulation: "-" for dcm
};

struct SetAxis {
  std::string key;                  // dotted scenario key, e.g. robot.d_ay_m
  std::vector<std::string> values;  // as given
};

// A sweep's grid: everything that decides its rows.
struct GridSpec {
  std::string scenario_path;    // as given (not part of the fingerprint)
  std::string scenario_fnv1a;   // hash of the scenario file's text
  std::string solver = "auto";
  std::vector<ControllerConfig> configs;
  std::vector<std::string> plants;
  std::vector<SetAxis> sets;
  std::vector<double> directions_deg, offsets_s, forces_n;

  size_t SetCombinations() const;
  size_t size() const;
};

struct GridPoint {
  size_t index = 0;
  size_t config = 0, plant = 0, set_combination = 0, direction = 0, offset = 0, force = 0;
};

// The point of run `index` (index < spec.size()).
GridPoint PointAt(const GridSpec& spec, size_t index);
// The values of the --set keys of one combination (index < SetCombinations()).
std::vector<std::string> SetValues(const GridSpec& spec, size_t combination);

// Parses a numeric axis: a comma-separated list "a,b,c" or a range
// "START:STOP:STEP" (STOP included when the steps land on it, to 1e-9 of a
// step). Each value must lie in [min, max]; `unit` names it in messages.
// Duplicates are dropped (first kept).
std::vector<double> ParseAxis(const std::string& flag, const std::string& text, double min,
                              double max, const std::string& unit);
// Directions [deg]: ParseAxis without bounds, duplicates modulo 360 dropped
// (so 0:360:10 is the 36 directions 0, 10, ..., 350).
std::vector<double> ParseDirections(const std::string& text);
// "KEY=V1,V2,..." of --set.
SetAxis ParseSetFlag(const std::string& text);
// The scenario text with the --set edits of one combination applied to its
// YAML tree (keys created as needed; KEY may index lists: pushes[0].duration_s).
// Throws InputError naming --set for a key that is not a scalar's place.
std::string ApplySets(const std::string& scenario_text, const std::vector<SetAxis>& sets,
                      const std::vector<std::string>& values);
// The file name the scenario parser reports for one combination, e.g.
// "s.yaml (with --set robot.d_ay_m=0.05)".
std::string SetSource(const std::string& path, const std::vector<SetAxis>& sets,
                      const std::vector<std::string>& values);

// The grid as JSON (grid.json "grid") and back; the fingerprint is the
// FNV-1a hash of its compact text.
nlohmann::ordered_json GridJson(const GridSpec& spec);
GridSpec GridFromJson(const nlohmann::json& grid, const std::string& scenario_path);
std::string Fingerprint(const GridSpec& spec);
std::string Fnv1aHex(const std::string& text);

// A number as the CSV writes it (%.10g; "inf" / "-inf" / "nan").
std::string Num(double v);

// ---- implementation ----

inline std::string Num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.10g", v == 0 ? 0.0 : v);  // no "-0"
  return buf;
}

inline std::string Fnv1aHex(const std::string& text) {
  uint64_t h = 14695981039346656037ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[20];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

inline size_t GridSpec::SetCombinations() const {
  size_t n = 1;
  for (const SetAxis& s : sets) n *= s.values.size();
  return n;
}

inline size_t GridSpec::size() const {
  return configs.size() * plants.size() * SetCombinations() * directions_deg.size() *
         offsets_s.size() * forces_n.size();
}

inline GridPoint PointAt(const GridSpec& spec, size_t index) {
  GridPoint p;
  p.index = index;
  size_t rest = index;
  auto digit = [&rest](size_t radix) {
    const size_t d = rest % radix;
    rest /= radix;
    return d;
  };
  p.force = digit(spec.forces_n.size());
  p.offset = digit(spec.offsets_s.size());
  p.direction = digit(spec.directions_deg.size());
  p.set_combination = digit(spec.SetCombinations());
  p.plant = digit(spec.plants.size());
  p.config = digit(spec.configs.size());
  return p;
}

inline std::vector<std::string> SetValues(const GridSpec& spec, size_t combination) {
  std::vector<std::string> values(spec.sets.size());
  for (size_t k = spec.sets.size(); k-- > 0;) {  // the last key varies fastest
    const size_t n = spec.sets[k].values.size();
    values[k] = spec.sets[k].values[combination % n];
    combination /= n;
  }
  return values;
}

namespace detail {

[[noreturn]] inline void FlagError(const std::string& flag, const std::string& expected,
                                   const std::string& got) {
  throw scenario::InputError("command line: " + flag + ": expected " + expected + ", got " +
                             got);
}

inline double ParseNumber(const std::string& flag, const std::string& text,
                          const std::string& expected) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    FlagError(flag, expected, "'" + text + "'");
  }
  if (used != text.size() || !std::isfinite(v)) FlagError(flag, expected, "'" + text + "'");
  return v;
}

inline std::vector<std::string> Split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, sep)) parts.push_back(part);
  if (!text.empty() && text.back() == sep) parts.push_back("");
  return parts;
}

// START:STOP:STEP → the values, rounded to 1e-9 so that 0.05 + 2·0.1 prints 0.25.
inline std::vector<double> Range(const std::string& flag, const std::string& text,
                                 const std::string& expected) {
  const std::vector<std::string> parts = Split(text, ':');
  if (parts.size() != 3) FlagError(flag, expected, "'" + text + "'");
  const double start = ParseNumber(flag, parts[0], expected);
  const double stop = ParseNumber(flag, parts[1], expected);
  const double step = ParseNumber(flag, parts[2], expected);
  if (!(step > 0) || stop < start) {
    FlagError(flag, "a range START:STOP:STEP with STEP > 0 and STOP >= START", "'" + text + "'");
  }
  const double count = std::floor((stop - start) / step + 1e-9) + 1;
  if (count > kMaxRuns) FlagError(flag, "at most 1e7 values", "'" + text + "'");
  std::vector<double> values;
  for (int k = 0; k < static_cast<int>(count); ++k) {
    values.push_back(std::round((start + k * step) * 1e9) / 1e9);
  }
  return values;
}

}  // namespace detail

inline std::vector<double> ParseAxis(const std::string& flag, const std::string& text,
                                     double min, double max, const std::string& unit) {
  const std::string range = "[" + Num(min) + ", " + Num(max) + "] " + unit;
  const std::string expected =
      "a list V1,V2,... or a range START:STOP:STEP of numbers in " + range;
  std::vector<double> raw;
  if (text.find(':') != std::string::npos) {
    raw = detail::Range(flag, text, expected);
  } else {
    for (const std::string& part : detail::Split(text, ',')) {
      raw.push_back(detail::ParseNumber(flag, part, expected));
    }
  }
  if (raw.empty()) detail::FlagError(flag, expected, "nothing");
  std::vector<double> values;
  for (double v : raw) {
    if (v < min || v > max) detail::FlagError(flag, "values in " + range, Num(v));
    bool seen = false;
    for (double u : values) seen = seen || u == v;
    if (!seen) values.push_back(v);
  }
  return values;
}

inline std::vector<double> ParseDirections(const std::string& text) {
  const std::vector<double> raw = ParseAxis("--directions", text, -1e4, 1e4, "degrees");
  std::vector<double> values;
  for (double v : raw) {
    bool seen = false;
    for (double u : values) {
      const double d = std::fmod(std::abs(u - v), 360.0);
      seen = seen || d < 1e-9 || 360.0 - d < 1e-9;
    }
    if (!seen) values.push_back(v);
  }
  return values;
}

inline SetAxis ParseSetFlag(const std::string& text) {
  const size_t eq = text.find('=');
  const std::string expected = "KEY=V1,V2,... with a scenario key (e.g. robot.d_ay_m=0.05,0.1)";
  if (eq == std::string::npos || eq == 0) detail::FlagError("--set", expected, "'" + text + "'");
  SetAxis axis;
  axis.key = text.substr(0, eq);
  for (const std::string& v : detail::Split(text.substr(eq + 1), ',')) {
    if (v.empty()) detail::FlagError("--set", expected + ", no empty value", "'" + text + "'");
    bool seen = false;
    for (const std::string& u : axis.values) seen = seen || u == v;
    if (!seen) axis.values.push_back(v);
  }
  if (axis.values.empty()) detail::FlagError("--set", expected, "'" + text + "'");
  return axis;
}

namespace detail {

// One step of a --set key: a mapping key, optionally indexing a list ("pushes[0]").
struct KeyPart {
  std::string name;
  int index = -1;  // -1: no [i]
};

inline std::vector<KeyPart> ParseKey(const std::string& key) {
  const std::string expected =
      "KEY=V1,V2,... with KEY a dotted scenario key (e.g. robot.d_ay_m or pushes[0].duration_s)";
  std::vector<KeyPart> parts;
  for (const std::string& s : Split(key, '.')) {
    KeyPart p;
    const size_t open = s.find('[');
    p.name = s.substr(0, open);
    if (open != std::string::npos) {
      const std::string digits = s.substr(open + 1, s.size() - open - 2);
      if (s.back() != ']' || digits.empty() ||
          digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 6) {
        FlagError("--set", expected, "'" + key + "'");
      }
      p.index = std::stoi(digits);
    }
    if (p.name.empty() || p.name.find_first_of("[]=, ") != std::string::npos) {
      FlagError("--set", expected, "'" + key + "'");
    }
    parts.push_back(p);
  }
  return parts;
}

// The node at `parts` under `root`, mappings created where missing.
// (yaml-cpp's Node::operator= assigns the referenced content: walking the
// tree takes reset(), which rebinds the handle.)
inline YAML::Node SetPlace(YAML::Node root, const std::string& key,
                           const std::vector<KeyPart>& parts) {
  YAML::Node node;
  node.reset(root);
  for (const KeyPart& p : parts) {
    if (!node.IsMap() && !node.IsNull()) {
      FlagError("--set", "a key inside mappings of the scenario", "'" + key + "'");
    }
    YAML::Node child;
    child.reset(node[p.name]);
    if (p.index >= 0) {
      if (!child.IsSequence() || p.index >= static_cast<int>(child.size())) {
        FlagError("--set", "a list " + p.name + " with an element [" + std::to_string(p.index) +
                               "] in the scenario", "'" + key + "'");
      }
      YAML::Node element;
      element.reset(child[p.index]);
      child.reset(element);
    }
    node.reset(child);
  }
  if (node.IsMap() || node.IsSequence()) {
    FlagError("--set", "a scalar key (this one is a mapping or a list)", "'" + key + "'");
  }
  return node;
}

}  // namespace detail

inline std::string ApplySets(const std::string& scenario_text, const std::vector<SetAxis>& sets,
                             const std::vector<std::string>& values) {
  if (sets.empty()) return scenario_text;
  YAML::Node root;
  try {
    root = YAML::Load(scenario_text);
  } catch (const YAML::Exception&) {
    return scenario_text;  // the parser reports it
  }
  if (!root.IsMap()) return scenario_text;
  for (size_t k = 0; k < sets.size(); ++k) {
    YAML::Node place = detail::SetPlace(root, sets[k].key, detail::ParseKey(sets[k].key));
    place = values[k];
  }
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

inline std::string SetSource(const std::string& path, const std::vector<SetAxis>& sets,
                             const std::vector<std::string>& values) {
  if (sets.empty()) return path;
  std::string s = path + " (with --set";
  for (size_t k = 0; k < sets.size(); ++k) s += " " + sets[k].key + "=" + values[k];
  return s + ")";
}

inline nlohmann::ordered_json GridJson(const GridSpec& spec) {
  nlohmann::ordered_json g;
  g["format"] = "steplab-sweep-grid 1";
  g["scenario_fnv1a"] = spec.scenario_fnv1a;
  g["solver"] = spec.solver;
  g["configs"] = nlohmann::ordered_json::array();
  for (const ControllerConfig& c : spec.configs) {
    g["configs"].push_back(
        {{"controller", c.controller}, {"tail", c.tail}, {"formulation", c.formulation}});
  }
  g["plants"] = spec.plants;
  g["sets"] = nlohmann::ordered_json::array();
  for (const SetAxis& s : spec.sets) g["sets"].push_back({{"key", s.key}, {"values", s.values}});
  g["directions_deg"] = spec.directions_deg;
  g["offsets_s"] = spec.offsets_s;
  g["forces_n"] = spec.forces_n;
  g["runs"] = spec.size();
  return g;
}

inline GridSpec GridFromJson(const nlohmann::json& g, const std::string& scenario_path) {
  GridSpec spec;
  spec.scenario_path = scenario_path;
  spec.scenario_fnv1a = g.at("scenario_fnv1a").get<std::string>();
  spec.solver = g.at("solver").get<std::string>();
  for (const auto& c : g.at("configs")) {
    spec.configs.push_back({c.at("controller").get<std::string>(), c.at("tail").get<std::string>(),
                            c.at("formulation").get<std::string>()});
  }
  spec.plants = g.at("plants").get<std::vector<std::string>>();
  for (const auto& s : g.at("sets")) {
    spec.sets.push_back(
        {s.at("key").get<std::string>(), s.at("values").get<std::vector<std::string>>()});
  }
  spec.directions_deg = g.at("directions_deg").get<std::vector<double>>();
  spec.offsets_s = g.at("offsets_s").get<std::vector<double>>();
  spec.forces_n = g.at("forces_n").get<std::vector<double>>();
  return spec;
}

inline std::string Fingerprint(const GridSpec& spec) { return Fnv1aHex(GridJson(spec).dump()); }

}  // namespace steplab::cli::sweep

#endif  // STEPLAB_CLI_SWEEP_GRID_H_
