// `steplab compare`: the seed report's push-recovery comparison (seed §4) as
// one command, judged under every recovery criterion, and `steplab
// capability`: the largest push each criterion survives, by a coarse sweep
// and a bisection per criterion that does not assume recovery is monotone in
// the force (docs/capability.md). Both run `steplab simulate` in child
// processes, in parallel (docs/results.md shows what they produce).

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdlib>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/capability_search.h"
#include "cli/command_registry.h"
#include "cli/controller_registry.h"
#include "cli/plot_script.h"
#include "cli/process_pool.h"
#include "cli/result_set.h"
#include "scenario/input_error.h"
#include "scenario/scenario.h"
#include "sim/output_files.h"
#include "cli/plan_provider.h"
#include "sim/run.h"
#include "solvers/registry.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace steplab::cli {

struct CompareOptions {
  std::vector<std::string> scenarios;  // default: the seed scenarios and the −y push
  std::string out_dir = "results";
  std::vector<std::string> controllers{"dcm", "ismpc"};
  std::vector<std::string> tails{"truncated", "periodic", "anticipative"};
  std::vector<std::string> plants{"ideal", "physical"};
  std::string solver = "auto";
  // IS-MPC's formulation: offset (the ZMP box as variable bounds), the
  // controller's default, which `auto` solves with pdas (docs/benchmarks.md).
  std::string ismpc_formulation = "offset";
  // IS-MPC tails the capability search covers (each costs ~50 runs a direction).
  std::vector<std::string> capability_tails{"anticipative"};
  // x, y (the seed's pushes) and 270 (−y: the lateral push mirrored).
  std::vector<std::string> capability_directions{"x", "y", "270"};
  std::string criterion = "all";        // the tables' criteria: one or all
  bool capability = true;               // also the recoverable-push table
  std::string capability_scenario;      // default: seed_push_sagittal
  double capability_max_force_n = 400;  // coarse sweep's upper end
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
  std::string criterion = "all";  // a name of CapabilityCriteria() or "all"
  std::string plant = "physical";  // physical | mujoco
  double max_force_n = 400;       // coarse sweep's upper end
  double coarse_step_n = 10;
  double resolution_n = 1;        // bisection stops at brackets this narrow
  int jobs = 0;                   // 0: number of cores
  bool quiet = false;
};

int RunCapability(const CapabilityOptions& options);

// A scenario path as given, or else relative to the source tree's
// examples/scenarios/ (so `steplab compare` works from anywhere).
std::string ResolveScenarioPath(const std::string& path);

namespace {

const char* kSeedScenarios[] = {"seed_nominal.yaml", "seed_push_sagittal.yaml",
                                "seed_push_lateral.yaml", "seed_push_lateral_neg.yaml"};

// At most this many coarse forces per search.
constexpr int kMaxCoarseForces = 1000;

void CheckCapabilityOptions(const CapabilityOptions& o);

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

// --solver: one of the registry's names (checked here, before any child runs).
void CheckSolverName(const std::string& solver) {
  std::string names;
  for (const std::string& n : solvers::SolverNames()) {
    if (n == solver) return;
    names += (names.empty() ? "" : "|") + n;
  }
  throw scenario::InputError("command line: --solver: expected one of " + names + ", got '" +
                             solver + "'");
}

// The scenario whose first push times the capability search must have one.
void CheckHasPush(const std::string& flag, const std::string& path) {
  const scenario::Scenario s = scenario::LoadScenario(path);  // throws InputError
  if (s.pushes.empty())
    throw scenario::InputError(flag + path + ": pushes: expected at least one push (its timing is "
                               "the capability search's), got none");
  // A push that starts after the run would be "survived" at any force.
  sim::ResolvePushes(s, NominalPlan(s));  // throws InputError
}

const std::vector<std::string>& CompareLegacyFiles() {
  static const std::vector<std::string> f{"comparison.md", "runs.json"};
  return f;
}

std::string Fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

// A force as a short name part: "95", "302.5".
std::string ForceName(double force_n) {
  std::ostringstream s;
  s << std::setprecision(10) << std::round(force_n * 1000) / 1000;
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

// Short column names of the criteria.
std::string CriterionLabel(const std::string& criterion) {
  return criterion == "recovered_strict" ? "strict" : criterion;
}

// One run's verdict under a criterion, for the per-run table.
std::string VerdictCell(const json& s, const std::string& criterion) {
  const bool ok = s.at("criteria").at(criterion).get<bool>();
  if (ok) return "yes";
  if (criterion != "capture") return "**no**";
  return s.value("fell", false) ? "**fell**" : "**not settled**";
}

bool HasEveryCriterion(const json& s) {
  const json c = s.value("criteria", json());
  for (const auto& name : CapabilityCriteria())
    if (!c.is_object() || !c.contains(name) || !c[name].is_boolean()) return false;
  return true;
}

// "needed / limit" swing speed; the needed one is null when infinite.
std::string SwingSpeedCell(const json& s) {
  const json swing = s.value("swing", json());
  if (!swing.is_object()) return "–";
  const json needed = swing.value("max_needed_speed_mps", json());
  return (needed.is_null() ? std::string("∞") : NumberOr(swing, "max_needed_speed_mps", 2)) +
         " / " + NumberOr(swing, "max_speed_mps", 2);
}

// A capability table cell: the largest force with every force tried up to
// it recovered, "≥" when none failed, "fails at 0" when even 0 N fails.
std::string CapabilityCell(const CriterionCapability& c) {
  if (!c.max_recoverable_force_n) return "fails at 0";
  return (c.bracketed ? "" : "≥ ") + ForceName(*c.max_recoverable_force_n);
}

CriterionCapability CapabilityFromJson(const json& j) {
  CriterionCapability c;
  if (j.value("max_recoverable_force_n", json()).is_number())
    c.max_recoverable_force_n = j["max_recoverable_force_n"].get<double>();
  if (j.value("first_failure_n", json()).is_number())
    c.first_failure_n = j["first_failure_n"].get<double>();
  c.bracketed = j.value("bracketed", false);
  c.monotone = j.value("monotone", true);
  c.recovered_above_failure_n = j.value("recovered_above_failure_n", std::vector<double>{});
  return c;
}

std::string PlotScript() { return PlotScriptPath("plot_compare.py"); }

std::vector<std::string> SearchedCriteria(const std::string& criterion) {
  if (criterion == "all") return CapabilityCriteria();
  return {criterion};
}

// The seed report's numbers (seed §4.3.1). For the DCM controller they are
// where its commanded VRP left the support polygon: limits under
// vrp_feasible. For IS-MPC they are the pushes the seed recovered.
std::string SeedCapability(const std::string& controller, const std::string& direction) {
  if (controller == "dcm") return direction == "x" ? "≈95" : (direction == "y" ? "≈70" : "–");
  return direction == "x" ? "> 94" : (direction == "y" ? "> 78" : "–");
}

std::string DirectionLabel(const std::string& direction) {
  if (direction == "270") return "−y (270°)";
  if (direction == "180") return "−x (180°)";
  if (direction == "x" || direction == "y") return direction;
  return direction + "°";
}

struct Cap {
  std::string controller, tail, direction, dir;
  std::string plant = "physical";  // physical (the LIP) | mujoco (the humanoid)
  int exit_code = -1;
  json result;  // capability.json, once run
};

std::string CapName(const Cap& c) {
  return c.controller + (c.tail.empty() ? "" : " (" + c.tail + ")");
}

std::vector<Run> PlanRuns(const CompareOptions& o) {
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
  return runs;
}

// The plants of the capability searches: always the physical LIP (the
// comparison's reference), and the humanoid when --plants has mujoco.
std::vector<std::string> CapabilityPlants(const CompareOptions& o) {
  std::vector<std::string> plants{"physical"};
  if (std::find(o.plants.begin(), o.plants.end(), "mujoco") != o.plants.end())
    plants.push_back("mujoco");
  return plants;
}

std::vector<Cap> PlanCaps(const CompareOptions& o) {
  std::vector<Cap> caps;
  if (!o.capability) return caps;
  for (const auto& plant : CapabilityPlants(o))
    for (const auto& c : o.controllers) {
      const std::vector<std::string> tails =
          c == "ismpc" ? o.capability_tails : std::vector<std::string>{""};
      for (const auto& t : tails)
        for (const auto& d : o.capability_directions)
          caps.push_back({c, t, d,
                          "capability/" + c + (t.empty() ? "" : "-" + t) + "__" + d +
                              (plant == "physical" ? "" : "__" + plant),
                          plant, -1, json()});
    }
  return caps;
}

Job SimulateJob(const CompareOptions& o, const fs::path& out, const std::string& self,
                const Run& r) {
  Job j;
  j.argv = {self, "simulate", r.scenario_path, "--controller", r.controller, "--plant", r.plant,
            "--solver", o.solver, "--out", (out / r.dir).string(), "--quiet"};
  if (!r.tail.empty())
    j.argv.insert(j.argv.end(), {"--tail", r.tail, "--formulation", o.ismpc_formulation});
  j.output_file = (out / (r.dir + ".stderr.txt")).string();
  j.label = RunName(r);
  return j;
}

// One search per child, each serial (--jobs 1): the pool runs several at once.
Job CapabilityJob(const CompareOptions& o, const fs::path& out, const std::string& self,
                  const Cap& c) {
  Job j;
  j.argv = {self, "capability", o.capability_scenario, "--controller", c.controller,
            "--direction", c.direction, "--solver", o.solver, "--criterion", o.criterion,
            "--max-force", Fixed(o.capability_max_force_n, 1), "--jobs", "1", "--plant", c.plant,
            "--out", (out / c.dir).string(), "--quiet"};
  if (!c.tail.empty())
    j.argv.insert(j.argv.end(), {"--tail", c.tail, "--formulation", o.ismpc_formulation});
  j.output_file = (out / (c.dir + ".stderr.txt")).string();
  j.label = "capability " + fs::path(c.dir).filename().string();
  return j;
}

// The per-run table; returns how many rows are errors.
int WriteRunTable(std::ostream& md, const std::vector<Run>& runs, const fs::path& out,
                  const std::vector<std::string>& criteria) {
  md << "| scenario | controller | tail | plant |";
  for (const auto& c : criteria) md << " " << CriterionLabel(c) << " |";
  md << " max ZMP violation [mm] | unreached steps | swing speed needed / limit [m/s] | "
        "steps adapted | max step change [mm] | max timing change [ms] | "
        "solve median / p99 / max [µs] | QP failures | wall [s] |\n|---|---|---|---|";
  for (size_t k = 0; k < criteria.size() + 9; ++k) md << "---|";
  md << "\n";
  int errors = 0;
  for (const auto& r : runs) {
    const json s = ReadJson(out / r.dir / "summary.json");
    md << "| " << r.scenario << " | " << r.controller << " | " << (r.tail.empty() ? "–" : r.tail)
       << " | " << r.plant << " | ";
    if (r.exit_code != 0 || !s.is_object() || !HasEveryCriterion(s)) {
      ++errors;
      md << "error (exit " << r.exit_code << ", "
         << (r.exit_code == 0 ? "summary.json has no per-criterion verdicts"
                              : "see `" + r.dir + ".stderr.txt`")
         << ") |\n";
      continue;
    }
    const json st = s.value("solve_time_us", json::object());
    auto mm = [&](const char* k) {
      return s.contains(k) && s[k].is_number() ? Fixed(1000 * s[k].get<double>(), 1) : "–";
    };
    for (const auto& c : criteria) md << VerdictCell(s, c) << " | ";
    md << mm("max_zmp_violation_m") << " | "
       << NumberOr(s.value("swing", json()), "unreached_steps", 0) << " | " << SwingSpeedCell(s)
       << " | " << NumberOr(s, "steps_adapted", 0) << " | " << mm("max_step_change_m") << " | "
       << mm("max_timing_change_s") << " | " << NumberOr(st, "median", 0) << " / "
       << NumberOr(st, "p99", 0) << " / " << NumberOr(st, "max", 0) << " | "
       << NumberOr(s, "qp_failures", 0) << " | " << NumberOr(s, "wall_time_s", 2) << " |\n";
  }
  return errors;
}

bool CapOk(const Cap& c) { return c.exit_code == 0 && c.result.is_object(); }

CriterionCapability CapFor(const Cap& c, const std::string& criterion) {
  return CapabilityFromJson(
      c.result.value("criteria", json::object()).value(criterion, json::object()));
}

std::string ForceList(const std::vector<double>& forces_n) {
  std::string s;
  for (size_t i = 0; i < forces_n.size(); ++i) s += (i ? ", " : "") + ForceName(forces_n[i]);
  return s;
}

std::string JoinCriteria(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i)
    s += (i == 0 ? "" : (i + 1 == names.size() ? " and " : ", ")) + names[i];
  return s;
}

// The capability table; returns how many searches failed.
int WriteCapabilityTable(std::ostream& md, const std::vector<Cap>& caps,
                         const CompareOptions& o, const std::vector<std::string>& criteria,
                         const std::string& plant = "physical") {
  const json search =
      caps.empty() || !CapOk(caps[0]) ? json() : caps[0].result.value("search", json());
  md << "\n## Largest recoverable push ("
     << (plant == "mujoco" ? "the humanoid in MuJoCo, docs/humanoid.md" : "physical plant")
     << ", push timed as in " << Stem(o.capability_scenario) << ")\n\n"
     << "Found by `steplab capability`: every force 0, " << NumberOr(search, "coarse_step_n", 0)
     << ", … " << NumberOr(search, "max_force_n", 0) << " N is run, then each criterion's "
     << "bracket is bisected to " << NumberOr(search, "resolution_n", 0)
     << " N (docs/capability.md). A cell is the largest force F such that every force tried "
        "≤ F was recovered under that criterion; \"≥\" when no force tried failed; † when a "
        "force above the first failure was recovered again (listed under the table). The "
        "seed's numbers for the DCM controller (≈) are where its commanded VRP left the "
        "support polygon: compare them with vrp_feasible; for IS-MPC (>) they are the pushes "
        "the seed recovered, not limits; it gives none along −y. "
        "`capability/<name>/capability.json` lists every run.\n\n"
     << "| controller | tail | direction |";
  for (const auto& c : criteria) {
    md << " " << CriterionLabel(c) << " [N] |";
    if (c == "vrp_feasible") md << " seed report [N] (VRP in the polygon) |";
  }
  const bool seed_shown =
      std::find(criteria.begin(), criteria.end(), "vrp_feasible") != criteria.end();
  if (!seed_shown) md << " seed report [N] (VRP in the polygon) |";
  md << "\n|---|---|---|";
  for (size_t k = 0; k < criteria.size() + 1; ++k) md << "---|";
  md << "\n";
  int errors = 0;
  std::vector<std::string> notes;
  for (const auto& c : caps) {
    md << "| " << c.controller << " | " << (c.tail.empty() ? "–" : c.tail) << " | "
       << DirectionLabel(c.direction) << " |";
    const std::string seed = SeedCapability(c.controller, c.direction);
    for (const auto& name : criteria) {
      if (!CapOk(c)) {
        md << " error (exit " << c.exit_code << ", see `" << c.dir << ".stderr.txt`) |";
      } else {
        const CriterionCapability cc = CapFor(c, name);
        md << " " << CapabilityCell(cc) << (cc.monotone ? "" : " †") << " |";
        if (!cc.monotone)
          notes.push_back(CapName(c) + ", " + DirectionLabel(c.direction) + ", " + name +
                          ": first failure at " + ForceName(*cc.first_failure_n) +
                          " N, recovered again at " + ForceList(cc.recovered_above_failure_n) +
                          " N");
      }
      if (name == "vrp_feasible") md << " " << seed << " |";
    }
    if (!seed_shown) md << " " << seed << " |";
    md << "\n";
    errors += !CapOk(c);
  }
  if (!notes.empty()) md << "\n";
  for (const auto& n : notes) md << "† " << n << ".\n";
  return errors;
}

// For each direction and criterion, which controller is more robust, and a
// sentence when the criteria rank them differently.
void WriteRankings(std::ostream& md, const std::vector<Cap>& caps, const CompareOptions& o,
                   const std::vector<std::string>& criteria,
                   const std::string& plant = "physical") {
  md << (plant == "mujoco" ? "\n## Rankings on the humanoid\n\n" : "\n## Rankings\n\n")
     << "Generated from the table above. \"A > B\": A recovered every force tried up to one at "
        "which B had already failed; \"≈\": their brackets overlap at the search's resolution. "
        "Stated about the forces tried (docs/capability.md).\n";
  for (const auto& d : o.capability_directions) {
    std::map<std::string, std::vector<std::string>> by_ranking;  // key → criteria
    std::vector<std::string> order;
    md << "\n- **" << DirectionLabel(d) << "**:";
    for (const auto& name : criteria) {
      std::vector<RankedCapability> entries;
      for (const auto& c : caps)
        if (c.direction == d && CapOk(c)) entries.push_back({CapName(c), CapFor(c, name)});
      if (entries.size() < 2) continue;
      const CapabilityRanking r = RankByCapability(entries);
      md << "\n  - " << name << ": ";
      for (size_t i = 0; i < r.order.size(); ++i) {
        md << r.order[i].name << " (" << CapabilityCell(r.order[i].capability) << " N"
           << (r.order[i].capability.monotone ? "" : " †") << ")";
        if (i + 1 < r.order.size()) md << (r.strictly_more[i] ? " > " : " ≈ ");
      }
      const std::string key = RankingKey(r);
      if (!by_ranking.count(key)) order.push_back(key);
      by_ranking[key].push_back(name);
    }
    if (by_ranking.size() > 1) {
      md << "\n  - The ranking depends on the criterion:";
      for (size_t i = 0; i < order.size(); ++i) {
        const auto& names = by_ranking[order[i]];
        md << (i ? ";" : "") << " " << JoinCriteria(names)
           << (names.size() > 1 ? " give " : " gives ") << order[i];
      }
      md << ".";
    }
  }
  md << "\n";
}

// With the humanoid among the plants: per scenario and controller, the LIP
// runs and the robot's overlaid
// (plot_plants.py), figures/plants_<scenario>__<controller>.png and .pdf;
// IS-MPC with the last of --tails (anticipative by default).
// Returns how many figures failed.
int MakePlantOverlays(const CompareOptions& o, const std::vector<Run>& runs, const fs::path& out) {
  if (std::find(o.plants.begin(), o.plants.end(), "mujoco") == o.plants.end()) return 0;
  int failures = 0;
  std::map<std::string, std::vector<const Run*>> groups;  // scenario__controller → runs
  for (const Run& r : runs) {
    if (r.exit_code != 0) continue;
    if (r.controller == "ismpc" && !o.tails.empty() && r.tail != o.tails.back()) continue;
    groups[r.scenario + "__" + r.controller].push_back(&r);
  }
  for (const auto& [name, group] : groups) {
    if (group.size() < 2) continue;
    std::vector<std::string> argv = {"/usr/bin/python3", PlotScriptPath("plot_plants.py")};
    for (const Run* r : group) {
      argv.push_back("--run");
      argv.push_back(r->plant + "=" + r->dir);
    }
    argv.push_back("--out");
    argv.push_back("figures/plants_" + name + ".png");
    fs::create_directories(out / "figures");
    if (RunChild(argv, (out / ("figures/plants_" + name + ".txt")).string(), out.string()) != 0) {
      std::fprintf(stderr, "steplab compare: the plant overlay of %s failed, see figures/plants_%s.txt\n",
                   name.c_str(), name.c_str());
      ++failures;
    } else {
      fs::remove(out / ("figures/plants_" + name + ".txt"));
    }
  }
  return failures;
}

// Runs the figure script; returns 1 when it failed.
int MakeFigures(const CompareOptions& o, const fs::path& out) {
  if (!MatplotlibFound()) {
    std::fprintf(stderr,
                 "steplab compare: matplotlib not found, no figures. Install it "
                 "(apt-get install python3-matplotlib) and run\n  /usr/bin/python3 %s %s\n",
                 PlotScript().c_str(), out.c_str());
    return 0;
  }
  if (RunFigureScript(PlotScript(), out.string(), (out / "figures.txt").string()) != 0) {
    std::fprintf(stderr, "steplab compare: the figure script failed, see %s/figures.txt\n",
                 o.out_dir.c_str());
    return 1;
  }
  if (!o.quiet)
    std::fprintf(stderr, "steplab compare: figures in %s/figures/ (list in figures.txt)\n",
                 o.out_dir.c_str());
  return 0;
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
  CheckSolverName(o.solver);
  std::map<std::string, std::string> by_stem;
  for (const auto& s : o.scenarios) {
    CheckUtf8Path("command line: scenario", s);
    scenario::LoadScenario(s);
    const auto [it, fresh] = by_stem.emplace(Stem(s), s);
    if (!fresh)
      throw scenario::InputError(
          "command line: scenarios: expected files with distinct names (runs/ is named by the "
          "file's stem), got '" + it->second + "' and '" + s + "' (both '" + it->first + "')");
  }
  if (o.capability) {
    CheckUtf8Path("command line: --capability-scenario", o.capability_scenario);
    CheckHasPush("command line: --capability-scenario: ", o.capability_scenario);
    // Each search steps 10 N (capability's default) and runs at most
    // kMaxCoarseForces coarse forces.
    const double most_n = 10.0 * kMaxCoarseForces;
    if (!(o.capability_max_force_n >= 1 && o.capability_max_force_n <= most_n))
      throw scenario::InputError("command line: --max-force: expected a force in [1, " +
                                 Fixed(most_n, 0) + "] N (the searches step 10 N, at most " +
                                 std::to_string(kMaxCoarseForces) + " coarse runs), got " +
                                 Fixed(o.capability_max_force_n, 3));
    CapabilityOptions child;  // what each search gets
    child.max_force_n = std::stod(Fixed(o.capability_max_force_n, 1));
    CheckCapabilityOptions(child);
  }
  const int jobs = o.jobs > 0 ? o.jobs : DefaultJobs();
  const std::string self = SelfExecutable();
  const std::vector<std::string> criteria = SearchedCriteria(o.criterion);

  std::vector<Run> runs = PlanRuns(o);
  std::vector<Cap> caps = PlanCaps(o);
  // The whole result set is made in a temporary directory and swapped in.
  ResultSet set(o.out_dir, {"--out", "compare", CompareLegacyFiles(), {}});
  const fs::path out = set.dir();
  fs::create_directories(out / "runs");
  if (o.capability) fs::create_directories(out / "capability");

  // The searches first: they are the longest jobs.
  std::vector<Job> all;
  for (const auto& c : caps) all.push_back(CapabilityJob(o, out, self, c));
  for (const auto& r : runs) all.push_back(SimulateJob(o, out, self, r));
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
  for (size_t i = 0; i < caps.size(); ++i) {
    caps[i].exit_code = all[i].exit_code;
    caps[i].result = ReadJson(out / caps[i].dir / "capability.json");
  }
  for (size_t i = 0; i < runs.size(); ++i) {
    runs[i].exit_code = all[caps.size() + i].exit_code;
    runs[i].wall_time_s = all[caps.size() + i].wall_time_s;
  }

  // runs.json: the index the figure script reads.
  json index;
  index["criteria"] = criteria;
  index["runs"] = json::array();
  for (const auto& r : runs)
    index["runs"].push_back({{"scenario", r.scenario}, {"controller", r.controller},
                             {"tail", r.tail}, {"plant", r.plant}, {"dir", r.dir},
                             {"exit_code", r.exit_code}});
  index["capability"] = json::array();
  for (const auto& c : caps)
    index["capability"].push_back({{"controller", c.controller}, {"tail", c.tail},
                                   {"direction", c.direction}, {"plant", c.plant},
                                   {"dir", c.dir},
                                   {"exit_code", c.exit_code}});
  sim::WriteFileAtomically((out / "runs.json").string(), JsonText(index));

  std::ostringstream md;
  md << "# Push-recovery comparison\n\n"
     << "Made by `steplab compare` (solver `" << o.solver << "`). One row per run; "
     << "each run's files are in `runs/<name>/` (log.csv, footsteps.csv, summary.json). "
     << "Criteria: capture — the LIP's DCM caught by the feet; vrp_feasible — the commanded "
        "ZMP/VRP inside the support polygon at every tick (the seed's test) and not fallen; "
        "reachable — every landed footstep reached by the swing foot within its limits; "
        "strict — all three.\n\n";
  int failures = WriteRunTable(md, runs, out, criteria);
  if (o.capability) {
    for (const auto& plant : CapabilityPlants(o)) {
      std::vector<Cap> of_plant;
      for (const auto& c : caps)
        if (c.plant == plant) of_plant.push_back(c);
      failures += WriteCapabilityTable(md, of_plant, o, criteria, plant);
      WriteRankings(md, of_plant, o, criteria, plant);
    }
  }
  sim::WriteFileAtomically((out / "comparison.md").string(), md.str());
  if (o.figures) failures += MakeFigures(o, out);
  if (o.figures && MatplotlibFound()) failures += MakePlantOverlays(o, runs, out);
  // Runs that failed are errors in the tables: the set is complete, so it
  // replaces the previous one (exit 1 says that some run failed).
  set.Commit();
  if (!o.quiet)
    std::fprintf(stderr, "steplab compare: table in %s/comparison.md\n", o.out_dir.c_str());
  if (failures > 0) {
    std::fprintf(stderr, "steplab compare: %d run(s) failed; see the *.stderr.txt files in %s\n",
                 failures, o.out_dir.c_str());
    return 1;
  }
  return 0;
}

namespace {

// summary.json's criteria as verdicts; every criterion must be there (no
// missing key is taken for a pass).
CriterionVerdicts ReadCriteria(const json& summary, const std::string& where) {
  const json c = summary.is_object() ? summary.value("criteria", json()) : json();
  CriterionVerdicts v;
  for (const auto& name : CapabilityCriteria()) {
    if (!c.is_object() || !c.contains(name) || !c[name].is_boolean())
      throw std::runtime_error(where + ": summary.json has no boolean criteria." + name +
                               " (a steplab without the per-criterion verdicts?)");
    v[name] = c[name].get<bool>();
  }
  return v;
}

void CheckCapabilityOptions(const CapabilityOptions& o) {
  // The largest push `steplab simulate --push-force` takes is 1e5 N.
  if (!(o.max_force_n > 0) || !(o.max_force_n <= 1e5))
    throw scenario::InputError("command line: --max-force: expected a force in (0, 1e5] N, got " +
                               Fixed(o.max_force_n, 3));
  if (!(o.coarse_step_n > 0) || !(o.coarse_step_n <= o.max_force_n))
    throw scenario::InputError("--coarse-step: expected a force in (0, --max-force = " +
                               Fixed(o.max_force_n, 1) + "] N, got " + Fixed(o.coarse_step_n, 3));
  if (o.max_force_n / o.coarse_step_n > kMaxCoarseForces)
    throw scenario::InputError("--coarse-step: expected at least --max-force / " +
                               std::to_string(kMaxCoarseForces) + " = " +
                               Fixed(o.max_force_n / kMaxCoarseForces, 3) + " N (at most " +
                               std::to_string(kMaxCoarseForces) + " coarse runs), got " +
                               Fixed(o.coarse_step_n, 3));
  if (!(o.resolution_n > 0) || !(o.resolution_n <= o.coarse_step_n))
    throw scenario::InputError("--resolution: expected a force in (0, --coarse-step = " +
                               Fixed(o.coarse_step_n, 1) + "] N, got " + Fixed(o.resolution_n, 3));
}

json CriterionJson(const CriterionCapability& c) {
  auto or_null = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  return {{"max_recoverable_force_n", or_null(c.max_recoverable_force_n)},
          {"first_failure_n", or_null(c.first_failure_n)},
          {"bracketed", c.bracketed},
          {"monotone", c.monotone},
          {"recovered_above_failure_n", c.recovered_above_failure_n}};
}

std::string VerdictLine(const CriterionVerdicts& v) {
  std::string line;
  for (const auto& name : CapabilityCriteria())
    line += " " + name + (v.at(name) ? " yes" : " NO");
  return line;
}

}  // namespace

int RunCapability(const CapabilityOptions& o) {
  CheckCapabilityOptions(o);
  CheckSolverName(o.solver);
  const std::string scen = ResolveScenarioPath(o.scenario);
  CheckUtf8Path("command line: scenario", scen);
  CheckHasPush("", scen);  // validates; throws InputError
  ResultSet set(o.out_dir, {"--out", "capability", {"capability.json"}, {}});
  const fs::path out = set.dir();
  fs::create_directories(out / "runs");
  const std::string self = SelfExecutable();
  const int jobs = o.jobs > 0 ? o.jobs : DefaultJobs();
  std::map<double, json> run_records;  // force → its entry in "runs"
  // Runs the forces in parallel; each run's verdict under every criterion.
  auto probe = [&](const std::vector<double>& forces) {
    std::vector<Job> batch;
    for (double force : forces) {
      Job j;
      const std::string name = "force_" + ForceName(force);
      j.argv = {self, "simulate", scen, "--controller", o.controller, "--plant", o.plant,
                "--solver", o.solver, "--push-force", Fixed(force, 3), "--push-direction",
                o.direction, "--out", (out / "runs" / name).string(), "--quiet"};
      if (!o.tail.empty()) j.argv.insert(j.argv.end(), {"--tail", o.tail});
      if (!o.formulation.empty()) j.argv.insert(j.argv.end(), {"--formulation", o.formulation});
      j.output_file = (out / "runs" / (name + ".stderr.txt")).string();
      j.label = name;
      batch.push_back(j);
    }
    RunJobs(&batch, jobs, [](const Job&, int) {});
    std::vector<CriterionVerdicts> verdicts;
    for (size_t i = 0; i < batch.size(); ++i) {
      const Job& j = batch[i];
      const std::string dir = "runs/" + j.label;
      const json s = ReadJson(out / dir / "summary.json");
      if (j.exit_code != 0 || !s.is_object()) {
        std::ifstream err(j.output_file);
        std::stringstream msg;
        msg << err.rdbuf();
        throw std::runtime_error("capability: the run at " + Fixed(forces[i], 1) +
                                 " N failed (exit " + std::to_string(j.exit_code) + "): " +
                                 msg.str());
      }
      verdicts.push_back(ReadCriteria(s, (out / dir).string()));
      const json swing = s.value("swing", json::object());
      run_records[forces[i]] = {{"force_n", forces[i]},
                                {"criteria", verdicts.back()},
                                {"fell", s.value("fell", false)},
                                {"max_zmp_violation_m", s.value("max_zmp_violation_m", json())},
                                {"unreached_steps", swing.value("unreached_steps", json())},
                                {"dir", dir}};
      if (!o.quiet)
        std::fprintf(stderr, "  %s %s %7.1f N:%s\n", o.controller.c_str(), o.direction.c_str(),
                     forces[i], VerdictLine(verdicts.back()).c_str());
    }
    return verdicts;
  };
  CapabilitySearchParams params;
  params.max_force_n = o.max_force_n;
  params.coarse_step_n = o.coarse_step_n;
  params.resolution_n = o.resolution_n;
  params.criteria = SearchedCriteria(o.criterion);
  if (!o.quiet)
    std::fprintf(stderr,
                 "steplab capability: coarse sweep 0..%.1f N every %.1f N, %d run(s) at a time\n",
                 o.max_force_n, o.coarse_step_n, jobs);
  const CapabilitySearchResult found = SearchCapability(params, probe);

  json runs = json::array();
  for (const CapabilityTrial& t : found.trials) {
    json r = run_records.at(t.force_n);
    r["stage"] = t.coarse ? "coarse" : "refinement";
    runs.push_back(r);
  }
  json criteria = json::object();
  for (const auto& [name, c] : found.criteria) criteria[name] = CriterionJson(c);
  const json result = {
      {"scenario", scen},
      {"controller", o.controller},
      {"tail", o.tail},
      {"formulation", o.formulation},
      {"direction", o.direction},
      {"plant", o.plant},
      {"solver", o.solver},
      {"search",
       {{"method", "coarse sweep, then bisection per criterion inside its bracket"},
        {"max_force_n", o.max_force_n},
        {"coarse_step_n", o.coarse_step_n},
        {"resolution_n", o.resolution_n},
        {"criteria", params.criteria}}},
      {"criteria", criteria},
      {"runs", runs}};
  sim::WriteFileAtomically((out / "capability.json").string(), JsonText(result));
  set.Commit();
  if (!o.quiet) {
    for (const auto& name : params.criteria) {
      const CriterionCapability& c = found.criteria.at(name);
      std::fprintf(stderr, "steplab capability: %s: %s N%s\n", name.c_str(),
                   CapabilityCell(c).c_str(), c.monotone ? "" : " (not monotone in the force)");
    }
    std::fprintf(stderr, "steplab capability: %zu runs, %s/capability.json\n", runs.size(),
                 o.out_dir.c_str());
  }
  return 0;
}

}  // namespace steplab::cli

namespace steplab::cli {
namespace {

void CheckDirection(const std::string& d, const std::string& flag) {
  if (d == "x" || d == "y") return;
  char* end = nullptr;
  const double deg = std::strtod(d.c_str(), &end);
  if (d.empty() || *end != '\0' || !std::isfinite(deg))
    throw scenario::InputError(flag + ": expected x, y or an angle in degrees, got '" + d + "'");
}

// --criterion: one of the criteria or all.
CLI::Option* AddCriterionOption(CLI::App* cmd, std::string* criterion, const char* what) {
  std::vector<std::string> names = CapabilityCriteria();
  names.push_back("all");
  return cmd->add_option("--criterion", *criterion, what)->check(CLI::IsMember(names));
}

// "dcm|ismpc|...": the registered controllers (cli/controller_registry.h).
std::string ControllerChoices() {
  std::string names;
  for (const std::string& n : RegisteredControllers()) names += (names.empty() ? "" : "|") + n;
  return names;
}

void AddCompareCommand(CLI::App& app) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "The seed report's push-recovery comparison: both controllers from the same nominal plan\n"
      "on the seed scenarios (nominal, 94 N sagittal, 78 N lateral, and the lateral push along\n"
      "-y), in ideal and physical plant modes, IS-MPC with each tail, judged under every\n"
      "criterion (capture, vrp_feasible, reachable, strict); plus the largest recoverable push\n"
      "per controller, tail, direction and criterion, and which controller each criterion ranks\n"
      "first. Writes DIR/comparison.md, DIR/runs/*/, DIR/capability/*/ and DIR/figures/*.png\n"
      "(and a PDF of each).");
  cmd->add_option("scenarios", o->scenarios,
                  "Scenario files (default: examples/scenarios/seed_*.yaml, the seed's three "
                  "and seed_push_lateral_neg)");
  cmd->add_option("--out", o->out_dir, "Output directory (default: results)");
  cmd->add_option("--solver", o->solver,
                  "QP solver for both controllers: ipopt|sparse|dense|pdas|auto (default: auto)");
  cmd->add_option("--controllers", o->controllers,
                  "Controllers to run: any registered ones, " + ControllerChoices() +
                      " (default: dcm ismpc)")
      ->check(CLI::IsMember(RegisteredControllers()));
  cmd->add_option("--tails", o->tails,
                  "IS-MPC tails (default: truncated periodic anticipative)")
      ->check(CLI::IsMember({"truncated", "periodic", "anticipative"}));
  cmd->add_option("--plants,--plant", o->plants,
                  "Plant modes: ideal, physical (the LIP), mujoco (the humanoid, docs/humanoid.md: "
                  "its runs and capability searches beside the LIP ones) (default: ideal physical)")
      ->check(CLI::IsMember({"ideal", "physical", "mujoco"}));
  cmd->add_option("--ismpc-formulation", o->ismpc_formulation,
                  "IS-MPC QP formulation: condensed|sparse|offset (same minimiser; docs/ismpc.md; default: offset)")
      ->check(CLI::IsMember({"condensed", "sparse", "offset"}));
  AddCriterionOption(cmd, &o->criterion,
                     "Criterion of the tables and rankings: capture|vrp_feasible|reachable|"
                     "recovered_strict|all (default: all)");
  cmd->add_option("--capability-tails", o->capability_tails,
                  "IS-MPC tails of the recoverable-push search (default: anticipative, the seed's)")
      ->check(CLI::IsMember({"truncated", "periodic", "anticipative"}));
  cmd->add_option("--capability-directions", o->capability_directions,
                  "Push directions of the recoverable-push search: x, y or degrees from +x "
                  "(default: x y 270)");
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
    for (const auto& d : o->capability_directions) CheckDirection(d, "--capability-directions");
    const int rc = RunCompare(*o);
    if (rc != 0) throw ExitStatus(rc, "");
  });
}

void AddCapabilityCommand(CLI::App& app) {
  auto o = std::make_shared<CapabilityOptions>();
  CLI::App* cmd = app.add_subcommand(
      "capability",
      "Largest recoverable push force per criterion, for a push timed as the scenario's, in\n"
      "physical plant mode (or on the humanoid, --plant mujoco): every force 0, step, 2 step, ... --max-force is run (in parallel),\n"
      "then each criterion's bracket (its largest force with every force below it recovered,\n"
      "its first failure) is bisected to --resolution. Does not assume recovery is monotone in\n"
      "the force: reports where it is not. Writes DIR/capability.json (docs/capability.md).");
  cmd->add_option("scenario", o->scenario, "Scenario file (its first push gives the timing)")
      ->required();
  cmd->add_option("--controller", o->controller, ControllerChoices())
      ->required()
      ->check(CLI::IsMember(RegisteredControllers()));
  cmd->add_option("--tail", o->tail, "IS-MPC tail: truncated|periodic|anticipative")
      ->check(CLI::IsMember({"truncated", "periodic", "anticipative"}));
  cmd->add_option("--direction", o->direction,
                  "Push direction: x, y, or an angle in degrees from +x (counter-clockwise)")
      ->required();
  cmd->add_option("--solver", o->solver, "QP solver: ipopt|sparse|dense|pdas|auto (default: auto)");
  cmd->add_option("--formulation", o->formulation, "IS-MPC QP formulation: condensed|sparse|offset (same minimiser; docs/ismpc.md)")
      ->check(CLI::IsMember({"condensed", "sparse", "offset"}));
  AddCriterionOption(cmd, &o->criterion,
                     "Criterion searched: capture|vrp_feasible|reachable|recovered_strict|all "
                     "(default: all; every run records every criterion's verdict)");
  cmd->add_option("--max-force", o->max_force_n,
                  "Largest force tried, the coarse sweep's end [N] (default: 400)");
  cmd->add_option("--plant", o->plant,
                  "Plant of every run: physical (the LIP, default) | mujoco (the humanoid "
                  "through the whole-body QP, docs/humanoid.md)")
      ->check(CLI::IsMember({"physical", "mujoco"}));
  cmd->add_option("--coarse-step", o->coarse_step_n,
                  "Coarse sweep step [N], in (0, --max-force] (default: 10)");
  cmd->add_option("--resolution", o->resolution_n,
                  "Bisection resolution [N], in (0, --coarse-step] (default: 1)");
  cmd->add_option("--jobs,-j", o->jobs, "Parallel runs (default: number of cores)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--out", o->out_dir, "Output directory DIR")->required();
  cmd->add_flag("--quiet,-q", o->quiet, "No progress on stderr");
  cmd->callback([o] {
    CheckDirection(o->direction, "--direction");
    RunCapability(*o);
  });
}

}  // namespace

STEPLAB_REGISTER_COMMAND(compare, AddCompareCommand);
STEPLAB_REGISTER_COMMAND(capability, AddCapabilityCommand);

}  // namespace steplab::cli
