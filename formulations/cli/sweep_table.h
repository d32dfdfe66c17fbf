// The tables of a `steplab sweep` (docs/sweeps.md): one CSV row per run
// (sweep.csv, no timing in it), its timing row (sweep_timing.csv), the rows
// of one shard and their merge into grid order with the checks that the
// shards come from one grid and cover it exactly once, and the capability
// map (capability_map.csv) computed from the rows. Header-only.
#ifndef STEPLAB_CLI_SWEEP_TABLE_H_
#define STEPLAB_CLI_SWEEP_TABLE_H_

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/sweep_grid.h"
#include "scenario/input_error.h"

namespace steplab::cli::sweep {

// The pass/fail criteria of a run (summary.json "criteria"), in column order.
inline const std::vector<std::string>& Criteria() {
  static const std::vector<std::string> names{"capture", "vrp_feasible", "reachable",
                                              "recovered_strict"};
  return names;
}

// The rows of one shard (read from its directory, or gathered over MPI).
struct ShardRows {
  std::string source;       // where it came from, for messages
  std::string fingerprint;  // of the grid
  int shard = 0, shards = 1;
  std::vector<std::string> rows, timing;  // CSV lines (no newline), run index first
};

// The coordinate columns of a point (also the map's, without run and force).
std::vector<std::string> CoordinateFields(const GridSpec& spec, const GridPoint& p);
std::string RowHeader(const GridSpec& spec);
std::string TimingHeader();
std::string MapHeader(const GridSpec& spec);

// The metrics of one run from its summary (sim::SummaryJson): the columns
// after the coordinates. Throws std::runtime_error naming the key when the
// summary lacks one (no missing verdict is ever read as a pass).
std::string MetricFields(const nlohmann::json& summary, const std::string& run);
std::string TimingFields(const nlohmann::json& summary, int shard);

// Checks that the shards are one grid's (same fingerprint, same shard count)
// and cover it exactly once, then returns the rows in grid order (sweep.csv
// lines, then sweep_timing.csv lines in the second vector). Throws
// InputError with what is wrong.
std::pair<std::vector<std::string>, std::vector<std::string>> MergeShards(
    const GridSpec& spec, const std::vector<ShardRows>& shards);

// capability_map.csv's lines (no header) from the rows in grid order.
std::vector<std::string> CapabilityMap(const GridSpec& spec, const std::vector<std::string>& rows);

// "0/2": the shard spec of --shard. Throws InputError otherwise.
std::pair<int, int> ParseShardSpec(const std::string& text);

// The run indices of shard I of N: I, I + N, I + 2N, ...
std::vector<size_t> ShardRuns(size_t grid_runs, int shard, int shards);

// ---- implementation ----

namespace detail {

inline std::string Join(const std::vector<std::string>& fields) {
  std::string s;
  for (size_t i = 0; i < fields.size(); ++i) s += (i ? "," : "") + fields[i];
  return s;
}

// The value at a dotted path of `summary`, which must exist.
inline const nlohmann::json& Required(const nlohmann::json& summary, const std::string& path,
                                      const std::string& run) {
  const nlohmann::json* node = &summary;
  for (const std::string& key : Split(path, '.')) {
    if (!node->is_object() || !node->contains(key)) {
      throw std::runtime_error(run + ": the run's summary has no '" + path +
                               "' (this steplab's lib/sim predates the criteria of #16?); "
                               "a sweep never reads a missing verdict as a pass");
    }
    node = &(*node)[key];
  }
  return *node;
}

inline std::string Bool01(const nlohmann::json& v, const std::string& path,
                          const std::string& run) {
  if (!v.is_boolean()) throw std::runtime_error(run + ": summary '" + path + "' is not a bool");
  return v.get<bool>() ? "1" : "0";
}

inline std::string Number(const nlohmann::json& v, const std::string& path,
                          const std::string& run, bool null_is_inf = false) {
  if (v.is_null() && null_is_inf) return "inf";
  if (!v.is_number()) throw std::runtime_error(run + ": summary '" + path + "' is not a number");
  return Num(v.get<double>());
}

inline std::string OptionalNumber(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? Num(j[key].get<double>()) : "";
}

inline size_t RunIndexOf(const std::string& line) {
  const size_t comma = line.find(',');
  const std::string first = line.substr(0, comma);
  if (first.empty() || first.find_first_not_of("0123456789") != std::string::npos) {
    return static_cast<size_t>(-1);
  }
  return std::stoull(first);
}

}  // namespace detail

inline std::vector<std::string> CoordinateFields(const GridSpec& spec, const GridPoint& p) {
  const ControllerConfig& c = spec.configs[p.config];
  std::vector<std::string> f{c.controller, c.tail, c.formulation, spec.plants[p.plant]};
  for (const std::string& v : SetValues(spec, p.set_combination)) f.push_back(v);
  f.push_back(Num(spec.directions_deg[p.direction]));
  f.push_back(Num(spec.offsets_s[p.offset]));
  return f;
}

inline std::string CoordinateHeader(const GridSpec& spec) {
  std::string h = "controller,tail,formulation,plant";
  for (const SetAxis& s : spec.sets) h += "," + s.key;
  return h + ",direction_deg,offset_s";
}

inline std::string RowHeader(const GridSpec& spec) {
  std::string h = "run," + CoordinateHeader(spec) + ",force_n";
  for (const std::string& c : Criteria()) h += "," + c;
  return h +
         ",fell,max_zmp_violation_m,steps_adapted,max_step_change_m,max_timing_change_s,"
         "unreached_steps,max_needed_speed_mps,qp_failures";
}

inline std::string TimingHeader() {
  return "run,shard,wall_time_s,ticks,solve_median_us,solve_p99_us,solve_max_us,solver_backends";
}

inline std::string MapHeader(const GridSpec& spec) {
  return CoordinateHeader(spec) +
         ",criterion,max_passing_force_n,first_failing_force_n,non_monotone";
}

inline std::string MetricFields(const nlohmann::json& s, const std::string& run) {
  using detail::Required;
  std::vector<std::string> f;
  for (const std::string& c : Criteria()) {
    const std::string path = "criteria." + c;
    f.push_back(detail::Bool01(Required(s, path, run), path, run));
  }
  f.push_back(detail::Bool01(Required(s, "fell", run), "fell", run));
  for (const char* key : {"max_zmp_violation_m", "steps_adapted", "max_step_change_m",
                          "max_timing_change_s", "swing.unreached_steps"}) {
    f.push_back(detail::Number(Required(s, key, run), key, run));
  }
  f.push_back(detail::Number(Required(s, "swing.max_needed_speed_mps", run),
                             "swing.max_needed_speed_mps", run, /*null_is_inf=*/true));
  f.push_back(detail::Number(Required(s, "qp_failures", run), "qp_failures", run));
  return detail::Join(f);
}

inline std::string TimingFields(const nlohmann::json& s, int shard) {
  const nlohmann::json times = s.value("solve_time_us", nlohmann::json::object());
  std::string backends;
  for (const auto& b : s.value("solver_backends", nlohmann::json::array())) {
    backends += (backends.empty() ? "" : "+") + b.get<std::string>();
  }
  return detail::Join({std::to_string(shard), detail::OptionalNumber(s, "wall_time_s"),
                       detail::OptionalNumber(s, "ticks"), detail::OptionalNumber(times, "median"),
                       detail::OptionalNumber(times, "p99"), detail::OptionalNumber(times, "max"),
                       backends});
}

inline std::vector<size_t> ShardRuns(size_t grid_runs, int shard, int shards) {
  std::vector<size_t> runs;
  for (size_t i = static_cast<size_t>(shard); i < grid_runs; i += static_cast<size_t>(shards)) {
    runs.push_back(i);
  }
  return runs;
}

inline std::pair<int, int> ParseShardSpec(const std::string& text) {
  const std::string expected = "I/N with whole numbers 0 <= I < N <= 100000 (shard I of N)";
  const size_t slash = text.find('/');
  const std::string i = text.substr(0, slash);
  const std::string n = slash == std::string::npos ? "" : text.substr(slash + 1);
  auto whole = [](const std::string& s) {
    return !s.empty() && s.size() <= 6 && s.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!whole(i) || !whole(n)) detail::FlagError("--shard", expected, "'" + text + "'");
  const int shard = std::stoi(i), shards = std::stoi(n);
  if (shards < 1 || shards > 100000 || shard >= shards) {
    detail::FlagError("--shard", expected, "'" + text + "'");
  }
  return {shard, shards};
}

namespace detail {

[[noreturn]] inline void MergeError(const std::string& what) {
  throw scenario::InputError("sweep-merge: " + what);
}

inline void CheckShardSet(const GridSpec& spec, const std::vector<ShardRows>& shards) {
  if (shards.empty()) MergeError("no shards given");
  const std::string fingerprint = Fingerprint(spec);
  const int n = shards[0].shards;
  std::vector<const ShardRows*> by_index(static_cast<size_t>(std::max(n, 1)), nullptr);
  for (const ShardRows& s : shards) {
    if (s.fingerprint != fingerprint) {
      MergeError(s.source + ": grid fingerprint " + s.fingerprint + " differs from " +
                 shards[0].source + "'s " + fingerprint +
                 " (the shards come from different grids or scenario files)");
    }
    if (s.shards != n) {
      MergeError(s.source + ": shard " + std::to_string(s.shard) + "/" +
                 std::to_string(s.shards) + " is of a split into " + std::to_string(s.shards) +
                 ", " + shards[0].source + " of a split into " + std::to_string(n));
    }
    if (s.shard < 0 || s.shard >= n) MergeError(s.source + ": shard index out of range");
    if (by_index[s.shard] != nullptr) {
      MergeError("shard " + std::to_string(s.shard) + "/" + std::to_string(n) +
                 " is given twice (" + by_index[s.shard]->source + " and " + s.source + ")");
    }
    by_index[s.shard] = &s;
  }
  std::string missing;
  for (int i = 0; i < n; ++i) {
    if (by_index[i] == nullptr) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
  }
  if (!missing.empty()) {
    MergeError("the grid is not covered: shard(s) " + missing + " of " + std::to_string(n) +
               " missing");
  }
}

inline void CheckShardRows(const GridSpec& spec, const ShardRows& s) {
  const std::vector<size_t> expected = ShardRuns(spec.size(), s.shard, s.shards);
  if (s.rows.size() != expected.size() || s.timing.size() != expected.size()) {
    MergeError(s.source + ": shard " + std::to_string(s.shard) + "/" + std::to_string(s.shards) +
               " has " + std::to_string(s.rows.size()) + " rows and " +
               std::to_string(s.timing.size()) + " timing rows, expected " +
               std::to_string(expected.size()) + " (an unfinished shard?)");
  }
  for (size_t k = 0; k < expected.size(); ++k) {
    if (RunIndexOf(s.rows[k]) != expected[k] || RunIndexOf(s.timing[k]) != expected[k]) {
      MergeError(s.source + ": row " + std::to_string(k + 1) + " is not run " +
                 std::to_string(expected[k]) + " of the grid (rows out of order or edited)");
    }
  }
}

}  // namespace detail

inline std::pair<std::vector<std::string>, std::vector<std::string>> MergeShards(
    const GridSpec& spec, const std::vector<ShardRows>& shards) {
  detail::CheckShardSet(spec, shards);
  for (const ShardRows& s : shards) detail::CheckShardRows(spec, s);
  std::vector<std::string> rows(spec.size()), timing(spec.size());
  for (const ShardRows& s : shards) {
    const std::vector<size_t> runs = ShardRuns(spec.size(), s.shard, s.shards);
    for (size_t k = 0; k < runs.size(); ++k) {
      rows[runs[k]] = s.rows[k];
      timing[runs[k]] = s.timing[k];
    }
  }
  return {rows, timing};
}

inline std::vector<std::string> CapabilityMap(const GridSpec& spec,
                                              const std::vector<std::string>& rows) {
  // Column of each criterion in a row: run, coordinates, force, criteria.
  const size_t first_criterion = 1 + 4 + spec.sets.size() + 2 + 1;
  const size_t forces = spec.forces_n.size();
  std::vector<std::string> lines;
  for (size_t group = 0; group * forces < rows.size(); ++group) {
    const std::string coordinates =
        detail::Join(CoordinateFields(spec, PointAt(spec, group * forces)));
    for (size_t c = 0; c < Criteria().size(); ++c) {
      size_t first_fail = forces;
      bool non_monotone = false;
      for (size_t k = 0; k < forces; ++k) {
        const std::vector<std::string> f = detail::Split(rows[group * forces + k], ',');
        const bool pass = f.at(first_criterion + c) == "1";
        if (!pass && first_fail == forces) first_fail = k;
        if (pass && first_fail < k) non_monotone = true;
      }
      const std::string max_pass = first_fail == 0 ? "" : Num(spec.forces_n[first_fail - 1]);
      const std::string first = first_fail == forces ? "" : Num(spec.forces_n[first_fail]);
      lines.push_back(coordinates + "," + Criteria()[c] + "," + max_pass + "," + first + "," +
                      (non_monotone ? "1" : "0"));
    }
  }
  return lines;
}

}  // namespace steplab::cli::sweep

#endif  // STEPLAB_CLI_SWEEP_TABLE_H_
