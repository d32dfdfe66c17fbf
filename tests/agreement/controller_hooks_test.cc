// The controller registry's hook (cli/controller_registry.h,
// sim/qp_observer.h): the `steplab simulate` factories show their QP and
// tail, the observer sees every QP a run solves and can stop the run, and
// summary.json names the tail actually used.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "agreement_common.h"
#include "sim/output_files.h"
#include "cli/plan_provider.h"
#include "cli/run_simulation.h"

namespace steplab::agreement {
namespace {

sim::SimulateOverrides Flags(const std::string& controller, const std::string& solver) {
  sim::SimulateOverrides f;
  f.controller = controller;
  f.solver = solver;
  return f;
}

// RunSimulation takes the nominal plan from the registered plan provider;
// registered once per process (a second registration throws).
void UseScenarioPlanner() {
  if (!cli::HasPlanProvider()) {
    cli::RegisterPlanProvider("agreement_test", [](const scenario::Scenario& sc) {
      return footsteps::PlanScenario(sc).plan;
    });
  }
}

TEST(ControllerHooks, ObserverSeesEveryQpTheRunSolves) {
  const ObservedRun run = RunObserved(SeedScenario("seed_push_sagittal"), Flags("dcm", "dense"));
  const sim::SimulationLog& log = run.report.result.log;
  int solving_ticks = 0;
  for (int r = 0; r < log.rows(); ++r) {
    if (std::string(log.solver_status(r)) != "not_solved") ++solving_ticks;
  }
  EXPECT_GT(solving_ticks, 100);  // the step adapter in every single support
  EXPECT_LT(solving_ticks, log.rows());  // but not in double support
  EXPECT_EQ(run.qps, solving_ticks);
  EXPECT_EQ(run.solver_name, "dense");
  EXPECT_EQ(run.auto_backends, std::set<std::string>{"dense"});  // 5 variables
  EXPECT_FALSE(run.tail.has_value());
}

TEST(ControllerHooks, BeforeTickCanStopTheRun) {
  const scenario::Scenario s = SeedScenario("seed_nominal");
  const walk::FootstepPlan nominal = footsteps::PlanScenario(s).plan;
  const sim::SimulateOverrides f = Flags("ismpc", "sparse");
  sim::BuiltController built = cli::BuildController("ismpc", s, nominal, f);
  struct Stop {};
  int qps = 0;
  sim::QpObserver observer(
      built, [&](int, const sim::PlantState&, model::Problem&, const model::Solution&) { ++qps; },
      [](int tick, const sim::PlantState&) {
        if (tick == 3) throw Stop{};
      });
  EXPECT_THROW(sim::RunWithController(s, nominal, observer, f), Stop);
  EXPECT_EQ(observer.ticks(), 3);
  EXPECT_EQ(qps, 3);  // IS-MPC solves every tick
}

TEST(ControllerHooks, FactoriesShowTheirQpAndTail) {
  scenario::Scenario s = SeedScenario("seed_nominal");
  const walk::FootstepPlan nominal = footsteps::PlanScenario(s).plan;
  sim::BuiltController ismpc = cli::BuildController("ismpc", s, nominal, Flags("ismpc", "auto"));
  EXPECT_TRUE(ismpc.qp.available());
  EXPECT_STREQ(ismpc.qp.solver->name(), "auto");
  EXPECT_EQ(ismpc.tail, "anticipative");  // the default, not given anywhere
  sim::SimulateOverrides periodic = Flags("ismpc", "sparse");
  periodic.tail = "periodic";
  EXPECT_EQ(cli::BuildController("ismpc", s, nominal, periodic).tail, "periodic");

  sim::BuiltController dcm = cli::BuildController("dcm", s, nominal, Flags("dcm", "dense"));
  EXPECT_TRUE(dcm.qp.available());
  EXPECT_FALSE(dcm.tail.has_value());
  // Without the step adapter the DCM controller has no QP to show.
  s.controller["dcm"] = YAML::Load("{step_adapter: {enabled: false}}");
  sim::BuiltController plain = cli::BuildController("dcm", s, nominal, Flags("dcm", "dense"));
  EXPECT_FALSE(plain.qp.available());
  const auto on_qp = [](int, const sim::PlantState&, model::Problem&, const model::Solution&) {};
  EXPECT_THROW(sim::QpObserver(plain, on_qp), std::invalid_argument);
  EXPECT_NO_THROW(sim::QpObserver(plain, nullptr));
}

TEST(ControllerHooks, SummaryNamesTheTailUsed) {
  UseScenarioPlanner();
  scenario::Scenario s = SeedScenario("seed_nominal");
  s.timing.duration_s = 0.05;  // 5 ticks: only the report matters here
  sim::SimulateOverrides f = Flags("ismpc", "sparse");
  f.formulation = "sparse";
  const sim::RunReport ismpc = cli::RunSimulation(s, f);
  EXPECT_EQ(ismpc.tail, "anticipative");
  EXPECT_EQ(sim::SummaryJson(ismpc)["tail"], "anticipative");
  const sim::RunReport dcm = cli::RunSimulation(s, Flags("dcm", "dense"));
  EXPECT_TRUE(sim::SummaryJson(dcm)["tail"].is_null());
}

TEST(ControllerHooks, SummaryNamesTheBackendsThatSolved) {
  UseScenarioPlanner();
  scenario::Scenario s = SeedScenario("seed_nominal");
  s.timing.duration_s = 0.05;
  sim::SimulateOverrides f = Flags("ismpc", "auto");
  f.formulation = "sparse";  // 414+ variables: auto picks the sparse solver
  const sim::RunReport ismpc = cli::RunSimulation(s, f);
  EXPECT_EQ(ismpc.solver_backends, (std::vector<std::string>{"sparse"}));
  EXPECT_EQ(sim::SummaryJson(ismpc)["solver_backends"], (std::vector<std::string>{"sparse"}));
  s.timing.duration_s = 1.5;  // the DCM step adapter solves from the first single support on
  const sim::RunReport dcm = cli::RunSimulation(s, Flags("dcm", "auto"));  // 5 variables
  EXPECT_EQ(dcm.solver_backends, (std::vector<std::string>{"dense"}));
  const sim::RunReport ipopt = cli::RunSimulation(s, Flags("dcm", "ipopt"));
  EXPECT_EQ(ipopt.solver_backends, (std::vector<std::string>{"ipopt"}));
}

}  // namespace
}  // namespace steplab::agreement
