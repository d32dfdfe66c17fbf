// `steplab compare`: the seed report's push-recovery comparison (seed §4) as
// one command, and `steplab capability`: the largest recoverable push, by
// bisection. Both run `steplab simulate` in child processes, in parallel
// (docs/results.md shows what they produce).

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdlib>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/command_registry.h"
#include "cli/process_pool.h"
#include "scenario/input_error.h"
#include "scenario/scenario.h"

namespace fs = std::filesystem;
using nlohmann::json;

#ifndef STEPLAB_SOURCE_DIR
#define STEPLAB_SOURCE_DIR "."
#endif
#ifndef STEPLAB_DATA_DIR
#define STEPLAB_DATA_DIR "."
#endif

namespace steplab::cli {


struct CompareOptions {
  std::vector<std::string> scenarios;  // default: the three seed scenarios
  std::string out_dir = "results";
  std::vector<std::string> controllers{"dcm", "ismpc"};
  std::vector<std::string> tails{"truncated", "periodic", "anticipative"};
  std::vector<std::string> plants{"ideal", "physical"};
  std::string solver = "auto";
  // IS-MPC's formulation: offset (the ZMP box as variable bounds), the
  // controller's default, which `auto` solves with pdas (docs/benchmarks.md).
  std::string ismpc_formulation = "offset";
  // IS-MPC tails the capability search covers (each costs ~10 runs).
  std::vector<std::string> capability_tails{"anticipative"};
  bool capability = true;               // also the recoverable-push table
  std::string capability_scenario;      // default: seed_push_sagittal
  double capability_max_force_n = 400;  // bisection upper end
  int jobs = 0;                         // 0: number of cores
  bool figures = true;
  bool quiet = false;
};

// Returns the process exit status (0 ok, 1 some run failed, 2 bad input).
int RunCompare(const CompareOptions& options);

struct CapabilityOptions {
  std::string scenario;
  std::string controller;
  std::string tail;          // IS-MPC only; "" = scenario default
  std::string direction;     // x | y | degrees
  std::string solver = "auto";
  std::string formulation;   // IS-MPC only; "" = scenario default
  std::string out_dir;
  double max_force_n = 400;  // bisection upper end
  double resolution_n = 1;
  bool quiet = false;
};

int RunCapability(const CapabilityOptions& options);

// A scenario path as given, or else relative to the source tree's
// examples/scenarios/ (so `steplab compare` works from anywhere).
std::string ResolveScenarioPath(const std::string& path);


namespace {

const char* kSeedScenarios[] = {"seed_nominal.yaml", "seed_push_sagittal.yaml",
                                "seed_push_lateral.yaml"};

std::string Stem(const std::string& path) { return fs::path(path).stem().string(); }

json ReadJson(const fs::path& p) {
  std::ifstream f(p);
  if (!f) return json();
  try {
    return json::parse(f);
  } catch (const std::exception&) {
    return json();
  }
}

void WriteFileAtomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp);
    f << text;
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

std::string Fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

std::string NumberOr(const json& j, const char* key, int digits) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return "–";
  return Fixed(j[key].get<double>(), digits);
}

struct Run {
  std::string scenario_path, scenario, controller, tail, plant, dir;
  int exit_code = -1;
  double wall_time_s = 0;
};

std::string RunName(const Run& r) {
  std::string n = r.scenario + "__" + r.controller;
  if (!r.tail.empty()) n += "-" + r.tail;
  return n + "__" + r.plant;
}

std::string Verdict(const json& s) {
  if (!s.is_object()) return "error";
  if (s.value("recovered", false)) return "recovered";
  if (s.value("fell", false)) return "**fell**";
  return "not settled";
}

bool MatplotlibAvailable() {
  return access("/usr/bin/python3", X_OK) == 0 &&
         std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0;
}

std::string PlotScript() {
  const fs::path in_tree = fs::path(STEPLAB_SOURCE_DIR) / "lib/cli/plot_compare.py";
  if (fs::exists(in_tree)) return in_tree.string();
  return (fs::path(STEPLAB_DATA_DIR) / "plot_compare.py").string();
}

// The seed report's numbers for the capability table (seed §4.3.1).
std::string SeedCapability(const std::string& controller, const std::string& direction) {
  if (controller == "dcm") return direction == "x" ? "≈95 N" : (direction == "y" ? "≈70 N" : "–");
  return direction == "x" ? "> 94 N" : (direction == "y" ? "> 78 N" : "–");
}

}  // namespace

std::string ResolveScenarioPath(const std::string& path) {
  if (fs::exists(path)) return path;
  const fs::path in_tree = fs::path(STEPLAB_SOURCE_DIR) / "examples/scenarios" / path;
  if (fs::exists(in_tree)) return in_tree.string();
  const fs::path installed = fs::path(STEPLAB_DATA_DIR) / "scenarios" / path;
  if (fs::exists(installed)) return installed.string();
  return path;
}

int RunCompare(const CompareOptions& in) {
  CompareOptions o = in;
  if (o.scenarios.empty())
    for (const char* s : kSeedScenarios) o.scenarios.push_back(s);
  for (auto& s : o.scenarios) s = ResolveScenarioPath(s);
  if (o.capability_scenario.empty()) o.capability_scenario = "seed_push_sagittal.yaml";
  o.capability_scenario = ResolveScenarioPath(o.capability_scenario);
  // Validate every input before any output exists.
  for (const auto& s : o.scenarios) scenario::LoadScenario(s);
  if (o.capability) scenario::LoadScenario(o.capability_scenario);
  const int jobs = o.jobs > 0 ? o.jobs : DefaultJobs();
  const std::string self = SelfExecutable();

  std::vector<Run> runs;
  for (const auto& s : o.scenarios)
    for (const auto& c : o.controllers)
      for (const auto& p : o.plants) {
        const std::vector<std::string> tails =
            c == "ismpc" ? o.tails : std::vector<std::string>{""};
        for (const auto& t : tails) {
          Run r{s, Stem(s), c, t, p, "", -1, 0};
          r.dir = "runs/" + RunName(r);
          runs.push_back(r);
        }
      }
  struct Cap {
    std::string controller, tail, direction, dir;
    int exit_code = -1;
  };
  std::vector<Cap> caps;
  if (o.capability)
    for (const auto& c : o.controllers) {
      const std::vector<std::string> tails =
          c == "ismpc" ? o.capability_tails : std::vector<std::string>{""};
      for (const auto& t : tails)
        for (const char* d : {"x", "y"})
          caps.push_back({c, t, d, "capability/" + c + (t.empty() ? "" : "-" + t) + "__" + d});
    }

  const fs::path out(o.out_dir);
  fs::create_directories(out / "runs");
  if (o.capability) fs::create_directories(out / "capability");

  std::vector<Job> all;
  for (const auto& r : runs) {
    Job j;
    j.argv = {self, "simulate", r.scenario_path, "--controller", r.controller, "--plant", r.plant,
              "--solver", o.solver, "--out", (out / r.dir).string(), "--quiet"};
    if (!r.tail.empty())
      j.argv.insert(j.argv.end(), {"--tail", r.tail, "--formulation", o.ismpc_formulation});
    j.output_file = (out / (r.dir + ".stderr.txt")).string();
    j.label = RunName(r);
    all.push_back(j);
  }
  for (const auto& c : caps) {
    Job j;
    j.argv = {self, "capability", o.capability_scenario, "--controller", c.controller,
              "--direction", c.direction, "--solver", o.solver, "--max-force",
              Fixed(o.capability_max_force_n, 1), "--out", (out / c.dir).string(), "--quiet"};
    if (!c.tail.empty())
      j.argv.insert(j.argv.end(), {"--tail", c.tail, "--formulation", o.ismpc_formulation});
    j.output_file = (out / (c.dir + ".stderr.txt")).string();
    j.label = "capability " + fs::path(c.dir).filename().string();
    all.push_back(j);
  }
  if (!o.quiet)
    std::fprintf(stderr, "steplab compare: %zu simulations and %zu capability searches on %d cores\n",
                 runs.size(), caps.size(), jobs);
  Progress progress(static_cast<int>(all.size()), o.quiet);
  RunJobs(&all, jobs, [&](const Job& j, int done) {
    std::string what = j.label;
    if (j.exit_code != 0) what += " FAILED (exit " + std::to_string(j.exit_code) + ")";
    what += " " + Fixed(j.wall_time_s, 1) + " s";
    progress.Report(done, what);
  });
  progress.Finish();
  for (size_t i = 0; i < runs.size(); ++i) {
    runs[i].exit_code = all[i].exit_code;
    runs[i].wall_time_s = all[i].wall_time_s;
  }
  for (size_t i = 0; i < caps.size(); ++i) caps[i].exit_code = all[runs.size() + i].exit_code;

  // runs.json: the index the figure script reads.
  json index;
  index["runs"] = json::array();
  int failures = 0;
  for (const auto& r : runs) {
    index["runs"].push_back({{"scenario", r.scenario}, {"controller", r.controller},
                             {"tail", r.tail}, {"plant", r.plant}, {"dir", r.dir},
                             {"exit_code", r.exit_code}});
    failures += r.exit_code != 0;
  }
  for (const auto& c : caps) failures += c.exit_code != 0;
  WriteFileAtomically(out / "runs.json", index.dump(2) + "\n");

  // comparison.md
  std::ostringstream md;
  md << "# Push-recovery comparison\n\n"
     << "Made by `steplab compare` (solver `" << o.solver << "`). One row per run; "
     << "each run's files are in `runs/<name>/` (log.csv, footsteps.csv, summary.json).\n\n"
     << "| scenario | controller | tail | plant | verdict | max ZMP violation [mm] | "
        "steps adapted | max step change [mm] | max timing change [ms] | "
        "solve median / p99 / max [µs] | QP failures | wall [s] |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    const json s = ReadJson(out / r.dir / "summary.json");
    md << "| " << r.scenario << " | " << r.controller << " | " << (r.tail.empty() ? "–" : r.tail)
       << " | " << r.plant << " | ";
    if (r.exit_code != 0 || !s.is_object()) {
      md << "error (exit " << r.exit_code << ", see `" << r.dir << ".stderr.txt`) | | | | | | | |\n";
      continue;
    }
    const json st = s.value("solve_time_us", json::object());
    auto mm = [&](const char* k) {
      return s.contains(k) && s[k].is_number() ? Fixed(1000 * s[k].get<double>(), 1) : "–";
    };
    md << Verdict(s) << " | " << mm("max_zmp_violation_m") << " | "
       << NumberOr(s, "steps_adapted", 0) << " | " << mm("max_step_change_m") << " | "
       << mm("max_timing_change_s") << " | " << NumberOr(st, "median", 0) << " / "
       << NumberOr(st, "p99", 0) << " / " << NumberOr(st, "max", 0) << " | "
       << NumberOr(s, "qp_failures", 0) << " | " << NumberOr(s, "wall_time_s", 2) << " |\n";
  }
  if (o.capability) {
    md << "\n## Largest recoverable push (physical plant, push timed as in "
       << Stem(o.capability_scenario) << ")\n\n"
       << "Found by `steplab capability` (bisection to 1 N); `capability/<name>/capability.json` "
          "lists the runs tried.\n\n"
       << "| controller | tail | direction | max recoverable force [N] | seed report |\n"
       << "|---|---|---|---|---|\n";
    for (const auto& c : caps) {
      const json j = ReadJson(out / c.dir / "capability.json");
      md << "| " << c.controller << " | " << (c.tail.empty() ? "–" : c.tail) << " | "
         << c.direction << " | ";
      if (c.exit_code != 0 || !j.is_object())
        md << "error (exit " << c.exit_code << ")";
      else
        md << (j.value("bracketed", true) ? "" : "≥ ") << NumberOr(j, "max_recoverable_force_n", 0);
      md << " | " << SeedCapability(c.controller, c.direction) << " |\n";
    }
  }
  WriteFileAtomically(out / "comparison.md", md.str());
  if (!o.quiet) std::fprintf(stderr, "steplab compare: table in %s\n", (out / "comparison.md").c_str());

  if (o.figures) {
    if (MatplotlibAvailable()) {
      const std::string cmd = "/usr/bin/python3 '" + PlotScript() + "' '" + out.string() +
                              "' > '" + (out / "figures.txt").string() + "' 2>&1";
      if (std::system(cmd.c_str()) == 0) {
        if (!o.quiet) std::fprintf(stderr, "steplab compare: figures in %s/ (list in %s)\n",
                                   (out / "figures").c_str(), (out / "figures.txt").c_str());
      } else {
        std::fprintf(stderr, "steplab compare: the figure script failed, see %s\n",
                     (out / "figures.txt").c_str());
        ++failures;
      }
    } else {
      std::fprintf(stderr,
                   "steplab compare: matplotlib not found, no figures. Install it "
                   "(apt-get install python3-matplotlib) and run\n  /usr/bin/python3 %s %s\n",
                   PlotScript().c_str(), out.c_str());
    }
  }
  if (failures > 0) {
    std::fprintf(stderr, "steplab compare: %d run(s) failed; see the *.stderr.txt files in %s\n",
                 failures, out.c_str());
    return 1;
  }
  return 0;
}

int RunCapability(const CapabilityOptions& o) {
  const std::string scen = ResolveScenarioPath(o.scenario);
  scenario::LoadScenario(scen);  // validates; throws InputError
  if (!(o.max_force_n > 0) || !std::isfinite(o.max_force_n))
    throw scenario::InputError("--max-force: expected a force > 0 N, got " + Fixed(o.max_force_n, 3));
  if (!(o.resolution_n > 0) || !std::isfinite(o.resolution_n))
    throw scenario::InputError("--resolution: expected > 0 N, got " + Fixed(o.resolution_n, 3));
  const fs::path out(o.out_dir);
  fs::create_directories(out / "runs");
  const std::string self = SelfExecutable();
  json tried = json::array();
  // One probe: simulate with the given force; returns recovered?
  auto probe = [&](double force) -> bool {
    Job j;
    const std::string name = "force_" + Fixed(force, 1);
    j.argv = {self, "simulate", scen, "--controller", o.controller, "--plant", "physical",
              "--solver", o.solver, "--push-force", Fixed(force, 3), "--push-direction",
              o.direction, "--out", (out / "runs" / name).string(), "--quiet"};
    if (!o.tail.empty()) j.argv.insert(j.argv.end(), {"--tail", o.tail});
    if (!o.formulation.empty()) j.argv.insert(j.argv.end(), {"--formulation", o.formulation});
    j.output_file = (out / "runs" / (name + ".stderr.txt")).string();
    std::vector<Job> one{j};
    RunJobs(&one, 1, [](const Job&, int) {});
    const json s = ReadJson(out / "runs" / name / "summary.json");
    if (one[0].exit_code != 0 || !s.is_object()) {
      std::ifstream err(j.output_file);
      std::stringstream msg;
      msg << err.rdbuf();
      throw std::runtime_error("capability: the run at " + Fixed(force, 1) + " N failed (exit " +
                               std::to_string(one[0].exit_code) + "): " + msg.str());
    }
    const bool recovered = s.value("recovered", false);
    tried.push_back({{"force_n", force}, {"recovered", recovered}, {"fell", s.value("fell", false)},
                     {"dir", "runs/" + name}});
    if (!o.quiet)
      std::fprintf(stderr, "  %s %s: %6.1f N -> %s\n", o.controller.c_str(), o.direction.c_str(),
                   force, recovered ? "recovered" : "not recovered");
    return recovered;
  };
  double lo = 0, hi = o.max_force_n;
  bool bracketed = true;
  const bool nominal_ok = probe(0.0);
  if (!nominal_ok) {
    lo = hi = 0;
  } else if (probe(hi)) {
    lo = hi;
    bracketed = false;  // recovers even the largest force tried
  } else {
    while (hi - lo > o.resolution_n) {
      const double mid = std::round(0.5 * (lo + hi));
      if (mid <= lo || mid >= hi) break;
      (probe(mid) ? lo : hi) = mid;
    }
  }
  json result = {{"scenario", scen},        {"controller", o.controller},
                 {"tail", o.tail},          {"direction", o.direction},
                 {"plant", "physical"},     {"solver", o.solver},
                 {"resolution_n", o.resolution_n}, {"max_force_tried_n", o.max_force_n},
                 {"max_recoverable_force_n", lo}, {"first_unrecovered_force_n", bracketed ? hi : -1},
                 {"bracketed", bracketed},  {"nominal_recovered", nominal_ok},
                 {"runs", tried}};
  WriteFileAtomically(out / "capability.json", result.dump(2) + "\n");
  if (!o.quiet)
    std::fprintf(stderr, "steplab capability: %s%.0f N (%s)\n", bracketed ? "" : "≥ ", lo,
                 (out / "capability.json").c_str());
  return 0;
}

}  // namespace steplab::cli

namespace steplab::cli {
namespace {

void CheckDirection(const std::string& d) {
  if (d == "x" || d == "y") return;
  char* end = nullptr;
  const double deg = std::strtod(d.c_str(), &end);
  if (d.empty() || *end != '\0' || !std::isfinite(deg))
    throw scenario::InputError("--direction: expected x, y or an angle in degrees, got '" + d +
                               "'");
}

void AddCompareCommand(CLI::App& app) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "The seed report's push-recovery comparison: both controllers from the same nominal plan\n"
      "on the seed scenarios (nominal, 94 N sagittal, 78 N lateral), in ideal and physical plant\n"
      "modes, IS-MPC with each tail; plus the largest recoverable push per controller, tail and\n"
      "direction. Writes DIR/comparison.md, DIR/runs/*/, DIR/capability/*/ and DIR/figures/*.png.");
  cmd->add_option("scenarios", o->scenarios,
                  "Scenario files (default: the seed's three, examples/scenarios/seed_*.yaml)");
  cmd->add_option("--out", o->out_dir, "Output directory (default: results)");
  cmd->add_option("--solver", o->solver,
                  "QP solver for both controllers: ipopt|sparse|dense|pdas|auto (default: auto)");
  cmd->add_option("--controllers", o->controllers, "Controllers to run (default: dcm ismpc)")
      ->check(CLI::IsMember({"dcm", "ismpc"}));
  cmd->add_option("--tails", o->tails,
                  "IS-MPC tails (default: truncated periodic anticipative)")
      ->check(CLI::IsMember({"truncated", "periodic", "anticipative"}));
  cmd->add_option("--plants", o->plants, "Plant modes (default: ideal physical)")
      ->check(CLI::IsMember({"ideal", "physical"}));
  cmd->add_option("--ismpc-formulation", o->ismpc_formulation,
                  "IS-MPC QP formulation: condensed|sparse|offset (same minimiser; docs/ismpc.md; default: offset)")
      ->check(CLI::IsMember({"condensed", "sparse", "offset"}));
  cmd->add_option("--capability-tails", o->capability_tails,
                  "IS-MPC tails of the recoverable-push search (default: anticipative, the seed's)")
      ->check(CLI::IsMember({"truncated", "periodic", "anticipative"}));
  cmd->add_option("--capability-scenario", o->capability_scenario,
                  "Scenario whose push timing the capability search uses "
                  "(default: seed_push_sagittal.yaml)");
  cmd->add_option("--max-force", o->capability_max_force_n,
                  "Largest push force the capability search tries [N] (default: 400)")
      ->check(CLI::Range(1.0, 1e5));
  cmd->add_option("--jobs,-j", o->jobs, "Parallel runs (default: number of cores)")
      ->check(CLI::Range(1, 256));
  auto* no_cap = cmd->add_flag("--no-capability", "Skip the recoverable-push searches");
  auto* no_fig = cmd->add_flag("--no-figures", "Do not make the PNG figures");
  cmd->add_flag("--quiet,-q", o->quiet, "No progress on stderr");
  cmd->callback([o, no_cap, no_fig] {
    o->capability = !*no_cap;
    o->figures = !*no_fig;
    const int rc = RunCompare(*o);
    if (rc != 0) throw ExitStatus(rc, "");
  });
}

void AddCapabilityCommand(CLI::App& app) {
  auto o = std::make_shared<CapabilityOptions>();
  CLI::App* cmd = app.add_subcommand(
      "capability",
      "Largest recoverable push force, to --resolution N by bisection, for a push timed as the\n"
      "scenario's, in physical plant mode. Writes DIR/capability.json (max_recoverable_force_n\n"
      "and the runs it tried). Assumes recovery is monotone in the force.");
  cmd->add_option("scenario", o->scenario, "Scenario file (its first push gives the timing)")
      ->required();
  cmd->add_option("--controller", o->controller, "dcm|ismpc")
      ->required()
      ->check(CLI::IsMember({"dcm", "ismpc"}));
  cmd->add_option("--tail", o->tail, "IS-MPC tail: truncated|periodic|anticipative")
      ->check(CLI::IsMember({"truncated", "periodic", "anticipative"}));
  cmd->add_option("--direction", o->direction,
                  "Push direction: x, y, or an angle in degrees from +x (counter-clockwise)")
      ->required();
  cmd->add_option("--solver", o->solver, "QP solver: ipopt|sparse|dense|pdas|auto (default: auto)");
  cmd->add_option("--formulation", o->formulation, "IS-MPC QP formulation: condensed|sparse|offset (same minimiser; docs/ismpc.md)")
      ->check(CLI::IsMember({"condensed", "sparse", "offset"}));
  cmd->add_option("--max-force", o->max_force_n, "Largest force tried [N] (default: 400)");
  cmd->add_option("--resolution", o->resolution_n, "Bisection resolution [N] (default: 1)");
  cmd->add_option("--out", o->out_dir, "Output directory DIR")->required();
  cmd->add_flag("--quiet,-q", o->quiet, "No progress on stderr");
  cmd->callback([o] {
    CheckDirection(o->direction);
    RunCapability(*o);
  });
}

}  // namespace

STEPLAB_REGISTER_COMMAND(compare, AddCompareCommand);
STEPLAB_REGISTER_COMMAND(capability, AddCapabilityCommand);

}  // namespace steplab::cli
