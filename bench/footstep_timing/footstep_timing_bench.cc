// The footstep-timing problem (formulations/footsteps; seed §2.1.1,
// docs/footstep-planning.md) solved by the greedy search and by the two
// offline timing optimizers, Ceres and Ipopt, on the seed scenario's walk
// (docs/benchmarks.md). One benchmark iteration is one FootstepPlanner::Plan
// call (unicycle trajectory, greedy search, then the optimizer); the counters
// give the time of the solve proper (PlanResult::solve_time_s: the greedy
// search, or the optimizer), its iterations and the cost φ reached.
// A greedy replan from a footstep in the middle of the walk (what the DCM
// controller does after an adaptation) is timed too.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>
#include <vector>

#include "closed_loop/bench_common.h"
#include "footsteps/planner.h"
#include "footsteps/scenario_planning.h"
#include "scenario/scenario.h"

namespace steplab::bench {
namespace {

using footsteps::TimingMethod;

const scenario::Scenario& Scenario() {
  static const scenario::Scenario s = scenario::LoadScenario(BenchScenarioPath());
  return s;
}

void RecordPlan(benchmark::State& state, const footsteps::PlanResult& r,
                const std::vector<double>& solve_s, double iterations) {
  SetTimeCounters(state, "solve", solve_s);
  state.counters["iterations_mean"] = iterations / std::max<double>(1, solve_s.size());
  state.counters["cost"] = r.cost;
  state.counters["greedy_cost"] = r.greedy_cost;
  state.counters["violation"] = r.violation.Largest();
  state.counters["footsteps"] = r.plan.size();
  state.SetLabel(r.status);
}

void BM_Plan(benchmark::State& state, TimingMethod method) {
  const scenario::Scenario& s = Scenario();
  footsteps::FootstepPlanner planner(footsteps::PlannerSettingsFromScenario(s));
  const footsteps::WalkRequest walk = footsteps::WalkFromScenario(s);
  std::vector<double> solve_s;
  double iterations = 0;
  footsteps::PlanResult last;
  for (auto _ : state) {
    last = planner.Plan(walk, method);
    solve_s.push_back(last.solve_time_s);
    iterations += last.iterations;
  }
  RecordPlan(state, last, solve_s, iterations);
}

void BM_ReplanGreedy(benchmark::State& state) {
  const scenario::Scenario& s = Scenario();
  footsteps::FootstepPlanner planner(footsteps::PlannerSettingsFromScenario(s));
  const footsteps::WalkRequest walk = footsteps::WalkFromScenario(s);
  const walk::FootstepPlan plan = planner.Plan(walk, TimingMethod::kGreedy).plan;
  const int last_kept = plan.size() / 2;
  std::vector<double> solve_s;
  footsteps::PlanResult last;
  for (auto _ : state) {
    last = planner.Replan(plan, last_kept, walk, TimingMethod::kGreedy);
    solve_s.push_back(last.solve_time_s);
  }
  RecordPlan(state, last, solve_s, 0);
  state.counters["last_kept"] = last_kept;
}

}  // namespace
}  // namespace steplab::bench

int main(int argc, char** argv) {
  using namespace steplab::bench;
  const bool quick = TakeQuickFlag(&argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  const int optimizer_iterations = quick ? 10 : 50;
  benchmark::RegisterBenchmark("footstep_timing/plan/greedy", BM_Plan, TimingMethod::kGreedy)
      ->Unit(benchmark::kMillisecond)
      ->MinTime(quick ? 0.2 : 1.0);
  benchmark::RegisterBenchmark("footstep_timing/plan/ceres", BM_Plan, TimingMethod::kCeres)
      ->Unit(benchmark::kMillisecond)
      ->Iterations(optimizer_iterations);
  benchmark::RegisterBenchmark("footstep_timing/plan/ipopt", BM_Plan, TimingMethod::kIpopt)
      ->Unit(benchmark::kMillisecond)
      ->Iterations(optimizer_iterations);
  benchmark::RegisterBenchmark("footstep_timing/replan/greedy", BM_ReplanGreedy)
      ->Unit(benchmark::kMillisecond)
      ->MinTime(quick ? 0.2 : 1.0);
  benchmark::AddCustomContext("quick", quick ? "1" : "0");
  benchmark::AddCustomContext("scenario", BenchScenarioPath());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
