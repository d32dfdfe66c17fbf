// `steplab plan SCENARIO [--timing greedy|ceres|ipopt] --out DIR`: the
// scenario's nominal footstep plan (formulations/footsteps,
// docs/footstep-planning.md) written to DIR/plan.csv and DIR/plan.json.
//
// This file also registers the planner as the plan provider of `steplab
// simulate` (cli/plan_provider.h): the scenario's walk planned with its
// `planner:` settings (greedy unless the section sets `timing:`).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "cli/command_registry.h"
#include "cli/result_set.h"
#include "footsteps/plan_output.h"
#include "footsteps/scenario_planning.h"
#include "scenario/input_error.h"
#include "scenario/scenario.h"
#include "sim/output_files.h"
#include "cli/plan_provider.h"

namespace steplab::cli {
namespace {

walk::FootstepPlan PlanFromScenario(const scenario::Scenario& scenario) {
  return footsteps::PlanScenario(scenario).plan;
}

struct PlanOptions {
  std::string scenario, timing, out;
  bool quiet = false;
  CLI::Option* o_timing = nullptr;
};

void RunPlan(const PlanOptions& o) {
  // Everything is validated (and planned: an infeasible planner setting is an
  // input error) before anything is written.
  const scenario::Scenario s = scenario::LoadScenario(o.scenario);
  CheckUtf8Path("command line: scenario", o.scenario);  // written into plan.json
  ResultSet set(o.out, {"--out", "plan", {"plan.json"}, {}});  // the first write
  footsteps::PlanResult result =
      o.o_timing->count() > 0 ? footsteps::PlanScenario(s, footsteps::ParseTimingMethod(o.timing))
                              : footsteps::PlanScenario(s);
  const std::string dir = set.dir().string();
  sim::WriteFileAtomically(dir + "/plan.csv", footsteps::PlanCsv(result.plan));
  nlohmann::ordered_json json = footsteps::PlanJson(result);
  json["scenario"] = o.scenario;
  sim::WriteFileAtomically(dir + "/plan.json", JsonText(json));
  set.Commit();
  if (!o.quiet) {
    std::cerr << "steplab plan: " << footsteps::ToString(result.method) << ", "
              << result.plan.size() << " footsteps, cost " << result.cost << " (greedy "
              << result.greedy_cost << "), largest violation " << result.violation.Largest() << ", "
              << result.solve_time_s << " s [" << result.status << "]\n"
              << "steplab plan: wrote " << o.out << "/{plan.csv,plan.json}\n";
  }
}

void AddPlanCommand(CLI::App& app) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* cmd = app.add_subcommand(
      "plan",
      "Plan the scenario's footsteps (unicycle planner, seed §2.1.1) and write DIR/plan.csv "
      "(index, foot, x [m], y [m], theta [rad], t_impact [s]) and DIR/plan.json (method, cost, "
      "largest constraint violation, solve time [s]).");
  cmd->add_option("scenario", o->scenario, "Scenario file (YAML, docs/plant-and-scenarios.md)")
      ->required();
  o->o_timing = cmd->add_option("--timing", o->timing,
                                "Impact times: greedy (the seed's search), ceres or ipopt (all "
                                "impact times optimised jointly from the greedy plan); default: "
                                "the scenario's planner.timing, else greedy")
                    ->check(CLI::IsMember({"greedy", "ceres", "ipopt"}));
  cmd->add_option("--out", o->out, "Output directory DIR (created or replaced as a whole, docs/file-formats.md)")
      ->required();
  cmd->add_flag("--quiet,-q", o->quiet, "No summary on stderr");
  cmd->callback([o] { RunPlan(*o); });
}

}  // namespace
}  // namespace steplab::cli

STEPLAB_REGISTER_COMMAND(plan, steplab::cli::AddPlanCommand);
STEPLAB_REGISTER_PLAN_PROVIDER(footsteps_planner, steplab::cli::PlanFromScenario);
