// `steplab sweep SCENARIO --out DIR`: capability maps over a grid of
// variations of one scenario (controllers, IS-MPC tails and formulations,
// plants, --set values, push directions, offsets and forces), run in-process
// in worker processes: local shards under process_pool.h, one shard by hand
// (--shard I/N, for batch schedulers) merged by `steplab sweep-merge`, or one
// shard per rank under mpirun. docs/sweeps.md.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli/command_registry.h"
#include "cli/process_pool.h"
#include "cli/result_set.h"
#include "cli/sweep_grid.h"
#include "cli/sweep_mpi.h"
#include "cli/plot_script.h"
#include "cli/sweep_table.h"
#include "scenario/input_error.h"
#include "scenario/scenario.h"
#include "cli/controller_registry.h"
#include "sim/output_files.h"
#include "cli/plan_provider.h"
#include "cli/run_simulation.h"
#include "sim/run.h"

namespace fs = std::filesystem;

namespace steplab::cli {
namespace {

using sweep::GridSpec;
using sweep::ShardRows;

struct SweepOptions {
  std::string scenario, out;
  std::string controllers = "dcm,ismpc", tails = "anticipative", formulations = "offset";
  std::string solver = "auto", plants = "physical";
  std::string directions = "0:360:10", offsets = "0.15:0.43:0.07", forces = "0:400:20";
  std::vector<std::string> sets;
  std::string shard;  // "I/N", or "" for the whole grid
  int jobs = 0;       // 0: number of cores
  bool quiet = false, figures = true;
  CLI::Option* o_jobs = nullptr;
};

// ---- the grid from the flags ----

std::vector<std::string> NameList(const std::string& flag, const std::string& text,
                                  const std::vector<std::string>& choices) {
  std::string all;
  for (const std::string& c : choices) all += (all.empty() ? "" : "|") + c;
  const std::string expected = "a comma-separated list of " + all;
  std::vector<std::string> names;
  for (const std::string& n : sweep::detail::Split(text, ',')) {
    if (std::find(choices.begin(), choices.end(), n) == choices.end()) {
      sweep::detail::FlagError(flag, expected, "'" + n + "' in '" + text + "'");
    }
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  }
  if (names.empty()) sweep::detail::FlagError(flag, expected, "nothing");
  return names;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw scenario::InputError(path + ": cannot open the scenario file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

GridSpec BuildGrid(const SweepOptions& o, const std::string& scenario_text) {
  GridSpec g;
  g.scenario_path = o.scenario;
  g.scenario_fnv1a = sweep::Fnv1aHex(scenario_text);
  g.solver = o.solver;
  if (g.solver.empty()) sweep::detail::FlagError("--solver", "a solver name", "nothing");
  const std::vector<std::string> controllers =
      NameList("--controllers", o.controllers, RegisteredControllers());
  const std::vector<std::string> tails =
      NameList("--tails", o.tails, {"truncated", "periodic", "anticipative"});
  const std::vector<std::string> formulations =
      NameList("--formulations", o.formulations, {"condensed", "sparse", "offset"});
  for (const std::string& c : controllers) {
    if (c != "ismpc") {
      g.configs.push_back({c, sweep::kNotApplicable, sweep::kNotApplicable});
      continue;
    }
    for (const std::string& t : tails) {
      for (const std::string& f : formulations) g.configs.push_back({c, t, f});
    }
  }
  g.plants = NameList("--plants", o.plants, {"ideal", "physical", "mujoco"});
  for (const std::string& s : o.sets) {
    sweep::SetAxis axis = sweep::ParseSetFlag(s);
    for (const sweep::SetAxis& other : g.sets) {
      if (other.key == axis.key) sweep::detail::FlagError("--set", "each key once", axis.key);
    }
    g.sets.push_back(axis);
  }
  g.directions_deg = sweep::ParseDirections(o.directions);
  g.offsets_s = sweep::ParseAxis("--offsets", o.offsets, 0, 100, "s");
  g.forces_n = sweep::ParseAxis("--forces", o.forces, 0, 1e5, "N");
  std::sort(g.forces_n.begin(), g.forces_n.end());
  double runs = 1;
  for (double n : {1.0 * g.configs.size(), 1.0 * g.plants.size(), 1.0 * g.directions_deg.size(),
                   1.0 * g.offsets_s.size(), 1.0 * g.forces_n.size()}) {
    runs *= n;
  }
  for (const sweep::SetAxis& s : g.sets) runs *= s.values.size();
  if (runs > sweep::kMaxRuns) {
    sweep::detail::FlagError("the grid", "at most 1e7 runs", sweep::Num(runs) + " runs");
  }
  return g;
}

// The flags of one run: the grid point as `steplab simulate` flags.
sim::SimulateOverrides RunFlags(const GridSpec& g, const sweep::GridPoint& p) {
  const sweep::ControllerConfig& c = g.configs[p.config];
  sim::SimulateOverrides f;
  f.controller = c.controller;
  if (c.tail != sweep::kNotApplicable) f.tail = c.tail;
  if (c.formulation != sweep::kNotApplicable) f.formulation = c.formulation;
  f.solver = g.solver;
  f.plant = g.plants[p.plant];
  f.push_force_n = g.forces_n[p.force];
  f.push_direction = sweep::Num(g.directions_deg[p.direction]);
  f.push_offset_s = g.offsets_s[p.offset];
  return f;
}

// The scenario of each --set combination, parsed (and so validated) as a
// scenario file; built on first use.
class ScenarioCache {
 public:
  ScenarioCache(const GridSpec& g, std::string text) : grid_(g), text_(std::move(text)) {
    scenarios_.resize(g.SetCombinations());
  }
  const scenario::Scenario& Get(size_t combination) {
    std::optional<scenario::Scenario>& s = scenarios_.at(combination);
    if (!s) {
      const std::vector<std::string> values = sweep::SetValues(grid_, combination);
      s = scenario::ParseScenario(sweep::ApplySets(text_, grid_.sets, values),
                                  sweep::SetSource(grid_.scenario_path, grid_.sets, values));
      if (s->pushes.empty() || s->pushes[0].start != lip::Push::Start::kStepOffset) {
        throw scenario::InputError(
            s->file + ": pushes[0]: expected a push with step: and offset_s: (the sweep's "
                      "footstep, duration and timing base), got " +
            (s->pushes.empty() ? std::string("no push") : std::string("an absolute start")));
      }
    }
    return *s;
  }

 private:
  const GridSpec& grid_;
  std::string text_;
  std::vector<std::optional<scenario::Scenario>> scenarios_;
};

// Every input error before any run: each --set combination is parsed, and
// for each controller configuration and plant the first grid point's flags
// are applied, the nominal plan made, the push resolved and the controller
// built (so a bad controller setting set by --set fails here too).
void ValidateGrid(const GridSpec& g, ScenarioCache* cache) {
  for (size_t k = 0; k < g.SetCombinations(); ++k) {
    const scenario::Scenario& base = cache->Get(k);
    std::optional<walk::FootstepPlan> nominal;
    for (size_t c = 0; c < g.configs.size(); ++c) {
      for (size_t p = 0; p < g.plants.size(); ++p) {
        sweep::GridPoint point;
        point.config = c;
        point.plant = p;
        point.set_combination = k;
        const sim::SimulateOverrides flags = RunFlags(g, point);
        scenario::Scenario s = base;
        sim::ApplyOverrides(flags, &s);
        if (!nominal) nominal = NominalPlan(s);
        sim::ResolvePushes(s, *nominal);
        BuildController(flags.controller, s, *nominal, flags);
      }
    }
    // Every offset must start the push before the end of the run (a push
    // that never happens would be "survived" at any force).
    for (size_t o = 0; o < g.offsets_s.size(); ++o) {
      sweep::GridPoint point;
      point.offset = o;
      point.set_combination = k;
      scenario::Scenario s = base;
      sim::ApplyOverrides(RunFlags(g, point), &s);
      try {
        sim::ResolvePushes(s, *nominal);
      } catch (const scenario::InputError& e) {
        throw scenario::InputError("command line: --offsets: expected offsets at which the push "
                                   "starts before the end of the run, got " +
                                   sweep::Num(g.offsets_s[o]) + " s (" + e.what() + ")");
      }
    }
  }
}

std::string PointLabel(const GridSpec& g, const sweep::GridPoint& p) {
  const sweep::ControllerConfig& c = g.configs[p.config];
  std::string s = c.controller;
  if (c.tail != sweep::kNotApplicable) s += "/" + c.tail + "/" + c.formulation;
  s += " " + g.plants[p.plant];
  const std::vector<std::string> values = sweep::SetValues(g, p.set_combination);
  for (size_t k = 0; k < g.sets.size(); ++k) s += " " + g.sets[k].key + "=" + values[k];
  return s + " " + sweep::Num(g.directions_deg[p.direction]) + " deg, " +
         sweep::Num(g.offsets_s[p.offset]) + " s, " + sweep::Num(g.forces_n[p.force]) + " N";
}

// ---- running a shard in this process ----

ShardRows RunShard(const GridSpec& g, ScenarioCache* cache, int shard, int shards,
                   bool progress) {
  ShardRows out;
  out.source = "shard " + std::to_string(shard) + "/" + std::to_string(shards);
  out.fingerprint = sweep::Fingerprint(g);
  out.shard = shard;
  out.shards = shards;
  const std::vector<size_t> runs = sweep::ShardRuns(g.size(), shard, shards);
  for (size_t k = 0; k < runs.size(); ++k) {
    const sweep::GridPoint p = sweep::PointAt(g, runs[k]);
    const std::string run = "run " + std::to_string(p.index) + " (" + PointLabel(g, p) + ")";
    nlohmann::json summary;
    try {
      const sim::SimulateOverrides flags = RunFlags(g, p);
      scenario::Scenario s = cache->Get(p.set_combination);
      sim::ApplyOverrides(flags, &s);
      summary = sim::SummaryJson(RunSimulation(s, flags));
    } catch (const scenario::InputError&) {
      throw;
    } catch (const std::exception& e) {
      throw std::runtime_error(run + ": " + e.what());
    }
    const std::string metrics = sweep::MetricFields(summary, run);
    std::string row = std::to_string(p.index);
    for (const std::string& f : sweep::CoordinateFields(g, p)) row += "," + f;
    out.rows.push_back(row + "," + sweep::Num(g.forces_n[p.force]) + "," + metrics);
    out.timing.push_back(std::to_string(p.index) + "," + sweep::TimingFields(summary, shard));
    if (progress) {  // "[k/n] ..." lines: the parent of a local sweep counts them
      std::fprintf(stderr, "[%zu/%zu] %s: capture,vrp_feasible,reachable,strict = %s\n", k + 1,
                   runs.size(), run.c_str(), metrics.substr(0, 7).c_str());
      std::fflush(stderr);
    }
  }
  return out;
}

// ---- files ----

std::string Lines(const std::string& header, const std::vector<std::string>& lines) {
  std::string text = header + "\n";
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

// The result sets of `steplab sweep` (result_set.h): a whole sweep, one shard.
ResultSetSpec SweepSpec() { return {"--out", "sweep", {"grid.json", "sweep.csv"}, {}}; }
ResultSetSpec ShardSpec() { return {"--out", "sweep-shard", {"shard.json"}, {}}; }

void MakeDir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw std::runtime_error(dir.string() + ": cannot create the directory (" + ec.message() +
                             ")");
  }
}

nlohmann::ordered_json GridFile(const GridSpec& g) {
  nlohmann::ordered_json j;
  j["format"] = "steplab-sweep 1";
  j["scenario"] = g.scenario_path;
  j["fingerprint"] = sweep::Fingerprint(g);
  j["grid"] = sweep::GridJson(g);
  return j;
}

void WriteShard(const fs::path& dir, const GridSpec& g, const ShardRows& s) {
  MakeDir(dir);
  nlohmann::ordered_json j = GridFile(g);
  j["shard"] = s.shard;
  j["shards"] = s.shards;
  sim::WriteFileAtomically((dir / "rows.csv").string(), Lines(sweep::RowHeader(g), s.rows));
  sim::WriteFileAtomically((dir / "timing.csv").string(), Lines(sweep::TimingHeader(), s.timing));
  // Last: a shard.json means the shard finished.
  sim::WriteFileAtomically((dir / "shard.json").string(), JsonText(j));
}

std::vector<std::string> DataLines(const fs::path& file, const std::string& header,
                                   const std::string& source) {
  std::ifstream in(file);
  if (!in) throw scenario::InputError("sweep-merge: " + source + ": no " + file.filename().string());
  std::string line;
  std::getline(in, line);
  if (line != header) {
    throw scenario::InputError("sweep-merge: " + source + ": " + file.filename().string() +
                               ": expected the header '" + header + "', got '" + line + "'");
  }
  std::vector<std::string> lines;
  while (std::getline(in, line)) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

// A shard directory: its grid and rows. InputError when it is not one.
std::pair<GridSpec, ShardRows> ReadShard(const fs::path& dir) {
  const std::string source = dir.string();
  std::ifstream in(dir / "shard.json");
  if (!in) {
    throw scenario::InputError("sweep-merge: " + source +
                               ": no shard.json (not a shard directory, or the shard has not "
                               "finished)");
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
    ShardRows s;
    s.source = source;
    s.fingerprint = j.at("fingerprint").get<std::string>();
    s.shard = j.at("shard").get<int>();
    s.shards = j.at("shards").get<int>();
    GridSpec g = sweep::GridFromJson(j.at("grid"), j.at("scenario").get<std::string>());
    s.rows = DataLines(dir / "rows.csv", sweep::RowHeader(g), source);
    s.timing = DataLines(dir / "timing.csv", sweep::TimingHeader(), source);
    return {g, s};
  } catch (const nlohmann::json::exception& e) {
    throw scenario::InputError("sweep-merge: " + source + "/shard.json: not a sweep shard (" +
                               e.what() + ")");
  }
}

// Returns false when the figure script failed.
bool MakeFigures(const fs::path& out, bool quiet) {
  if (!MatplotlibFound()) {
    std::fprintf(stderr,
                 "steplab sweep: matplotlib not found, no figures. Install it "
                 "(apt-get install python3-matplotlib) and run\n  /usr/bin/python3 %s %s\n",
                 PlotScriptPath("plot_sweep.py").c_str(), out.c_str());
    return true;
  }
  if (RunFigureScript(PlotScriptPath("plot_sweep.py"), out.string(),
                      (out / "figures.txt").string()) != 0) {
    std::fprintf(stderr, "steplab sweep: the figure script failed, see figures.txt\n");
    return false;
  }
  if (!quiet) std::fprintf(stderr, "steplab sweep: figures in figures/ (list in figures.txt)\n");
  return true;
}

// Merges the shards into DIR/{grid.json,sweep.csv,sweep_timing.csv,
// capability_map.csv} and the figures, made in the set's temporary directory
// and swapped in. Every check before any file. A failed figure script: the
// set is still swapped in (its data are complete), then exit 1.
void WriteSweep(ResultSet& set, const GridSpec& g, const std::vector<ShardRows>& shards,
                bool figures, bool quiet) {
  const auto [rows, timing] = sweep::MergeShards(g, shards);
  const std::vector<std::string> map = sweep::CapabilityMap(g, rows);
  const fs::path out = set.dir();
  sim::WriteFileAtomically((out / "grid.json").string(), JsonText(GridFile(g)));
  sim::WriteFileAtomically((out / "sweep.csv").string(), Lines(sweep::RowHeader(g), rows));
  sim::WriteFileAtomically((out / "sweep_timing.csv").string(),
                           Lines(sweep::TimingHeader(), timing));
  sim::WriteFileAtomically((out / "capability_map.csv").string(),
                           Lines(sweep::MapHeader(g), map));
  const bool figures_ok = !figures || MakeFigures(out, quiet);
  set.Commit();
  if (!quiet) {
    std::fprintf(stderr,
                 "steplab sweep: %zu runs; wrote %s/{sweep.csv,sweep_timing.csv,"
                 "capability_map.csv,grid.json}\n",
                 rows.size(), set.out().c_str());
  }
  if (!figures_ok) throw ExitStatus(1, "");
}

// ---- local parallel run: one child process per shard ----

std::vector<std::string> ChildArgs(const SweepOptions& o) {
  std::vector<std::string> a{SelfExecutable(), "sweep", o.scenario,
                             "--controllers", o.controllers, "--tails", o.tails,
                             "--formulations", o.formulations, "--solver", o.solver,
                             "--plants", o.plants, "--directions", o.directions,
                             "--offsets", o.offsets, "--forces", o.forces};
  for (const std::string& s : o.sets) a.insert(a.end(), {"--set", s});
  return a;
}

// The number of finished runs in the children's logs (one "[k/n] ..." line each).
int FinishedRuns(const std::vector<Job>& jobs) {
  int n = 0;
  for (const Job& j : jobs) {
    std::ifstream in(j.output_file);
    std::string line;
    while (std::getline(in, line)) n += !line.empty() && line[0] == '[';
  }
  return n;
}

// Reports the children's progress on stderr until stopped.
class ShardMonitor {
 public:
  ShardMonitor(const std::vector<Job>* jobs, int total, bool quiet)
      : jobs_(jobs), progress_(total, quiet) {
    if (quiet) return;
    InterruptsBlocked blocked;  // inherited: SIGINT/SIGTERM go to the main thread
    thread_ = std::thread([this] { Loop(); });
  }
  ~ShardMonitor() { Stop(); }
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

 private:
  void Loop() {
    using Clock = std::chrono::steady_clock;
    const bool tty = isatty(STDERR_FILENO) != 0;
    const auto start = Clock::now();
    auto last = start;
    int reported = -1;
    while (!stop_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
      const auto now = Clock::now();
      if (now - last < std::chrono::seconds(tty ? 1 : 10) && !stop_) continue;
      const int done = FinishedRuns(*jobs_);
      if (done == reported) continue;
      const double elapsed_s = std::chrono::duration<double>(now - start).count();
      progress_.Report(done, "runs done, " + sweep::Num(std::round(elapsed_s)) + " s");
      reported = done;
      last = now;
    }
    progress_.Finish();
  }

  const std::vector<Job>* jobs_;
  Progress progress_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

std::string Tail(const std::string& file) {
  std::ifstream in(file);
  std::string line, last;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  for (size_t i = lines.size() > 5 ? lines.size() - 5 : 0; i < lines.size(); ++i) {
    last += "\n  " + lines[i];
  }
  return last;
}

void RunLocal(const SweepOptions& o, const GridSpec& g, ScenarioCache* cache, ResultSet& set) {
  const size_t wanted = static_cast<size_t>(o.jobs > 0 ? o.jobs : DefaultJobs());
  const int jobs = static_cast<int>(std::min(wanted, g.size()));
  if (!o.quiet) {
    std::fprintf(stderr, "steplab sweep: %zu runs in %d process%s\n", g.size(), jobs,
                 jobs == 1 ? "" : "es");
  }
  if (jobs <= 1) {
    WriteSweep(set, g, {RunShard(g, cache, 0, 1, !o.quiet)}, o.figures, o.quiet);
    return;
  }
  // DIR/shards/I (each a shard's result set) and DIR/shards/I.log.txt.
  const fs::path shards_dir = set.dir() / "shards";
  MakeDir(shards_dir);
  std::vector<Job> children;
  for (int i = 0; i < jobs; ++i) {
    const fs::path dir = shards_dir / std::to_string(i);
    Job j;
    j.argv = ChildArgs(o);
    j.argv.insert(j.argv.end(), {"--shard", std::to_string(i) + "/" + std::to_string(jobs),
                                 "--out", dir.string()});
    j.output_file = (shards_dir / (std::to_string(i) + ".log.txt")).string();
    j.label = "shard " + std::to_string(i);
    children.push_back(j);
  }
  {
    ShardMonitor monitor(&children, static_cast<int>(g.size()), o.quiet);
    RunJobs(&children, jobs, [](const Job&, int) {});
  }
  std::string failed;
  for (const Job& j : children) {
    if (j.exit_code != 0) {
      failed += "\n" + j.label + " exited with " + std::to_string(j.exit_code) + " (" +
                j.output_file + "):" + Tail(j.output_file);
    }
  }
  if (!failed.empty()) throw ExitStatus(1, "sweep: a shard failed:" + failed);
  std::vector<ShardRows> shards;
  for (int i = 0; i < jobs; ++i) shards.push_back(ReadShard(shards_dir / std::to_string(i)).second);
  WriteSweep(set, g, shards, o.figures, o.quiet);
}

// ---- under mpirun: shard rank/K per rank, gathered on rank 0 ----

#ifdef STEPLAB_WITH_MPI
std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  for (const std::string& l : sweep::detail::Split(text, '\n')) {
    if (!l.empty()) lines.push_back(l);
  }
  return lines;
}

std::string JoinLines(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

// `set` is rank 0's (taken before MPI starts; null on the other ranks).
void RunMpi(const SweepOptions& o, const GridSpec& g, ScenarioCache* cache, ResultSet* set) {
  std::exception_ptr failure;
  {
    sweep::MpiSession mpi;
    if (mpi.rank() == 0 && !o.quiet) {
      std::fprintf(stderr, "steplab sweep: %zu runs on %d MPI ranks\n", g.size(), mpi.size());
    }
    ShardRows mine;
    std::string error;
    try {
      mine = RunShard(g, cache, mpi.rank(), mpi.size(), !o.quiet && mpi.rank() == 0);
    } catch (const std::exception& e) {
      error = "rank " + std::to_string(mpi.rank()) + ": " + e.what();
    }
    const std::vector<std::string> errors = sweep::GatherText(error, mpi);
    const std::vector<std::string> rows = sweep::GatherText(JoinLines(mine.rows), mpi);
    const std::vector<std::string> timing = sweep::GatherText(JoinLines(mine.timing), mpi);
    if (mpi.rank() == 0) {
      try {
        std::string failed;
        for (const std::string& e : errors) failed += e.empty() ? "" : "\n" + e;
        if (!failed.empty()) throw ExitStatus(1, "sweep: a rank failed:" + failed);
        std::vector<ShardRows> shards;
        for (int r = 0; r < mpi.size(); ++r) {
          ShardRows s;
          s.source = "MPI rank " + std::to_string(r);
          s.fingerprint = sweep::Fingerprint(g);
          s.shard = r;
          s.shards = mpi.size();
          s.rows = SplitLines(rows[r]);
          s.timing = SplitLines(timing[r]);
          shards.push_back(std::move(s));
        }
        if (set == nullptr) throw std::runtime_error("sweep: rank 0 has no output directory");
        WriteSweep(*set, g, shards, o.figures, o.quiet);
      } catch (...) {
        failure = std::current_exception();
      }
    }
  }  // MPI_Finalize
  if (failure) std::rethrow_exception(failure);
}
#endif

// ---- the commands ----

// Rank 0 of an MPI launch, from the launcher's environment (before MPI_Init).
bool MpiRankZero() {
  for (const char* v : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"}) {
    if (const char* r = std::getenv(v)) return std::string(r) == "0";
  }
  return true;
}

void RunSweep(const SweepOptions& o) {
  // 1. Every flag and every grid point's scenario, before any work or output.
  const std::string text = ReadText(o.scenario);
  scenario::ParseScenario(text, o.scenario);  // the file itself, as given
  const GridSpec g = BuildGrid(o, text);
  std::optional<std::pair<int, int>> shard;
  if (!o.shard.empty()) shard = sweep::ParseShardSpec(o.shard);
  const bool mpi = !shard && sweep::LaunchedByMpi();
  if (mpi && !sweep::kBuiltWithMpi) {
    throw scenario::InputError(
        "command line: mpirun: expected a steplab built with MPI (CMake found no MPI when this "
        "one was built), got a launch under an MPI launcher");
  }
  if (mpi && o.o_jobs->count() > 0) {
    sweep::detail::FlagError("--jobs", "no --jobs under mpirun (each rank runs one shard)",
                             std::to_string(o.jobs));
  }
  CheckUtf8Path("command line: scenario", o.scenario);  // written into grid.json
  ScenarioCache cache(g, text);
  ValidateGrid(g, &cache);
  // The output directory last: taking it is the first write (under mpirun,
  // rank 0's; a refusal there ends the job before MPI starts).
  std::unique_ptr<ResultSet> set;
  if (!mpi || MpiRankZero()) set = std::make_unique<ResultSet>(o.out, shard ? ShardSpec() : SweepSpec());
  // 2. The runs.
  if (shard) {
    ShardRows rows = RunShard(g, &cache, shard->first, shard->second, !o.quiet);
    WriteShard(set->dir(), g, rows);
    set->Commit();
    if (!o.quiet) {
      std::fprintf(stderr, "steplab sweep: shard %s, %zu runs; wrote %s/{rows.csv,timing.csv,"
                   "shard.json}\n", o.shard.c_str(), rows.rows.size(), o.out.c_str());
    }
    return;
  }
#ifdef STEPLAB_WITH_MPI
  if (mpi) {
    RunMpi(o, g, &cache, set.get());
    return;
  }
#endif
  RunLocal(o, g, &cache, *set);
}

void RunSweepMerge(const std::string& out, const std::vector<std::string>& dirs, bool figures,
                   bool quiet) {
  std::vector<ShardRows> shards;
  std::optional<GridSpec> grid;
  for (const std::string& d : dirs) {
    auto [g, s] = ReadShard(d);
    if (!grid) grid = g;
    shards.push_back(std::move(s));
  }
  if (!grid) throw scenario::InputError("sweep-merge: expected shard directories, got none");
  // Shard directories under DIR (DIR/shards/I) are carried into the new set.
  ResultSetSpec spec = SweepSpec();
  spec.flag = "dir";
  for (const std::string& d : dirs) spec.keep.push_back(d);
  ResultSet set(out, spec);
  WriteSweep(set, *grid, shards, figures, quiet);
}

void AddSweepCommand(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Capability maps: run a grid of variations of SCENARIO (its first push gives the pushed\n"
      "footstep, the push duration and the timing base) and write DIR/sweep.csv (one row per\n"
      "run: grid coordinates, each criterion's verdict, metrics), DIR/sweep_timing.csv,\n"
      "DIR/capability_map.csv (per grid point but force, per criterion: the largest force up\n"
      "to which every grid force passed) and DIR/figures/. Runs in --jobs processes, as one\n"
      "--shard I/N (merge with `steplab sweep-merge`), or one shard per rank under mpirun.\n"
      "Lists are comma-separated; ranges START:STOP:STEP include STOP. docs/sweeps.md.\n" +
          std::string(sweep::kBuiltWithMpi ? "MPI: built in (mpirun -n K steplab sweep ...)"
                                           : "MPI: not built in (CMake found no MPI)"));
  cmd->add_option("scenario", o->scenario, "Scenario file (YAML, docs/plant-and-scenarios.md)")
      ->required();
  cmd->add_option("--out", o->out, "Output directory DIR (created; files replaced atomically)")
      ->required();
  std::string controllers;
  for (const std::string& n : RegisteredControllers()) {
    controllers += (controllers.empty() ? "" : "|") + n;
  }
  cmd->add_option("--controllers", o->controllers,
                  "Controllers, a list of the registered ones, " + controllers +
                      " (no unit; default: dcm,ismpc)");
  cmd->add_option("--tails", o->tails,
                  "IS-MPC tails, a list of truncated|periodic|anticipative (no unit; default: "
                  "anticipative)");
  cmd->add_option("--formulations", o->formulations,
                  "IS-MPC QP formulations, a list of condensed|sparse|offset (no unit; default: "
                  "offset)");
  cmd->add_option("--solver", o->solver,
                  "QP solver of both controllers: ipopt|sparse|dense|pdas|auto (default: auto)");
  cmd->add_option("--plants", o->plants,
                  "Plant modes, a list of ideal|physical (no unit; default: physical)");
  cmd->add_option("--directions", o->directions,
                  "Push directions from +x, counter-clockwise [degrees]: a list or a range "
                  "(default: 0:360:10, 36 directions; equal modulo 360 counted once)");
  cmd->add_option("--offsets", o->offsets,
                  "Push start after the pushed footstep's predecessor lands [s], in [0, 100]: a "
                  "list or a range (default: 0.15:0.43:0.07, 5 starts in the seed's single "
                  "support 0.116-0.464 s)");
  cmd->add_option("--forces", o->forces,
                  "Push force magnitudes [N], in [0, 1e5]: a list or a range, sorted (default: "
                  "0:400:20, 21 forces)");
  cmd->add_option("--set", o->sets,
                  "KEY=V1,V2,...: an axis over a scalar scenario key, e.g. "
                  "robot.max_swing_speed_mps=2,3 (units as in the scenario file; each value "
                  "validated as the file would be). Repeatable.")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->expected(1);
  o->o_jobs = cmd->add_option("--jobs,-j", o->jobs,
                              "Worker processes (default: number of cores); not with --shard")
                  ->check(CLI::Range(1, 1024));
  cmd->add_option("--shard", o->shard,
                  "I/N: run only shard I of N (runs with index mod N = I) and write "
                  "DIR/{rows.csv,timing.csv,shard.json} for `steplab sweep-merge`")
      ->excludes(o->o_jobs);
  auto* no_fig = cmd->add_flag("--no-figures", "Do not make the figures");
  cmd->add_flag("--quiet,-q", o->quiet, "No progress on stderr");
  cmd->callback([o, no_fig] {
    o->figures = !*no_fig;
    RunSweep(*o);
  });

  struct MergeOptions {
    std::string out;
    std::vector<std::string> shards;
    bool quiet = false;
  };
  auto m = std::make_shared<MergeOptions>();
  CLI::App* merge = app.add_subcommand(
      "sweep-merge",
      "Merge the shard directories of `steplab sweep --shard I/N` into DIR (sweep.csv,\n"
      "sweep_timing.csv, capability_map.csv, grid.json, figures/). Checks that the shards come\n"
      "from one grid (fingerprint) and cover it exactly once; writes nothing otherwise.");
  merge->add_option("dir", m->out, "Output directory DIR")->required();
  merge->add_option("shard_dirs", m->shards, "Shard directories (each the --out of one shard)")
      ->required();
  auto* merge_no_fig = merge->add_flag("--no-figures", "Do not make the figures");
  merge->add_flag("--quiet,-q", m->quiet, "No summary on stderr");
  merge->callback([m, merge_no_fig] {
    RunSweepMerge(m->out, m->shards, !*merge_no_fig, m->quiet);
  });
}

}  // namespace
}  // namespace steplab::cli

STEPLAB_REGISTER_COMMAND(sweep, steplab::cli::AddSweepCommand);
