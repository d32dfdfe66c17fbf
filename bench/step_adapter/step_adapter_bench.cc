// Per-solve time of the DCM step adapter QP (formulations/dcm/step_adapter.h;
// seed Eqs. 21–24) per solver, on the QPs the DCM controller solves along a
// closed-loop run of the seed scenario (docs/benchmarks.md).
//
// Recording: the DCM controller runs the scenario with a RecordingSolver
// (bench_common.h) around the dense solver, which keeps a copy of every
// lowered step-adapter QP (5 variables) and its solution.
// Replay: the QPs are written, in order, into one model::Problem of the same
// structure (RebuiltQp::SetValues, timed as the "update", plus the solver's
// own lowering) and solved by each solver, warm (the Solution of the previous
// solve passed in, as in the controller) or cold (fresh Solution, warm starts
// off). Each benchmark iteration is one solve.
//
// The step adapter's own per-tick update (StepAdapter::Update from the DCM
// controller's input) is not replayed: the controller does not expose the
// input of the tick (docs/benchmarks.md, "Accessors").
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "closed_loop/bench_common.h"
#include "closed_loop/bench_controllers.h"
#include "dcm/dcm_from_scenario.h"
#include "footsteps/scenario_planning.h"
#include "scenario/scenario.h"
#include "sim/run.h"
#include "sim/simulate_overrides.h"
#include "solvers/registry.h"

namespace steplab::bench {
namespace {

model::SolverOptions Options(const std::string& solver, bool warm) {
  // warm_start: an int 0/1 in every back-end (sparse accepts it and starts from its own point).
  if (solver == "dense" || solver == "pdas" || solver == "ipopt")
    return {{"warm_start", warm ? 1 : 0}};
  return {};
}

void RunCase(benchmark::State& state, const std::vector<RecordedQp>* records,
             const std::string& solver_name, bool warm, int measured) {
  RebuiltQp rebuilt((*records)[0].qp);
  auto solver = solvers::MakeSolver(solver_name, Options(solver_name, warm));
  model::Solution solution;
  std::vector<double> update_s, solver_s, solve_s, tick_s, solve_cpu_s;
  double max_obj_diff = 0, iterations = 0;
  int failures = 0, fallbacks = 0, i = 0;
  for (auto _ : state) {
    const RecordedQp& r = (*records)[i++ % measured];
    if (!warm) solution = model::Solution();
    const auto tu = Clock::now();
    rebuilt.SetValues(r.qp);
    const double up = SecondsSince(tu);
    const double cpu0 = ThreadCpuSeconds();
    const auto t0 = Clock::now();
    const model::SolveStatus status = solver->Solve(rebuilt.problem(), &solution);
    const double wall = SecondsSince(t0);
    solve_cpu_s.push_back(ThreadCpuSeconds() - cpu0);
    state.SetIterationTime(wall);
    update_s.push_back(up + solution.timing.update_s);
    solver_s.push_back(solution.timing.solver_s);
    solve_s.push_back(wall);
    tick_s.push_back(up + wall);
    iterations += solution.iterations;
    fallbacks += std::strcmp(solution.backend, "pdas(sparse)") == 0;
    if (!model::IsSuccess(status)) {
      ++failures;
    } else if (model::IsSuccess(r.solution.status)) {
      max_obj_diff =
          std::max(max_obj_diff, RelativeDifference(solution.objective, r.solution.objective));
    }
  }
  SetTimeCounters(state, "solve", solve_s);
  SetTimeCounters(state, "solve_cpu", solve_cpu_s);
  SetTimeCounters(state, "solver", solver_s);
  SetTimeCounters(state, "update", update_s);
  SetTimeCounters(state, "tick", tick_s);
  state.counters["ticks"] = measured;
  state.counters["failures"] = failures;
  state.counters["fallbacks"] = fallbacks;
  state.counters["iterations_mean"] = iterations / std::max<double>(1, solve_s.size());
  state.counters["max_rel_objective_diff"] = max_obj_diff;
  state.counters["n"] = (*records)[0].qp.n();
  state.counters["m"] = (*records)[0].qp.m();
}

}  // namespace
}  // namespace steplab::bench

int main(int argc, char** argv) {
  using namespace steplab;
  using namespace steplab::bench;
  const bool quick = TakeQuickFlag(&argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  const scenario::Scenario s = scenario::LoadScenario(BenchScenarioPath());
  const walk::FootstepPlan nominal = footsteps::PlanScenario(s).plan;
  auto owned = std::make_unique<RecordingSolver>(solvers::MakeSolver("dense"));
  RecordingSolver* recorder = owned.get();
  recorder->recording = true;
  auto controller = dcm::MakeDcmController(s, nominal, DcmSettingsOf(s), std::move(owned));
  sim::QpObserver counted(*controller, {}, nullptr,
                          [&](int k, const sim::PlantState&) { recorder->tick = k; });
  sim::SimulateOverrides flags;
  flags.controller = "dcm";
  const auto start = Clock::now();
  sim::RunWithController(s, nominal, counted, flags);
  static std::vector<RecordedQp> records = std::move(recorder->records);
  std::fprintf(stderr, "recorded %zu step-adapter QPs over %d ticks in %.2f s\n", records.size(),
               counted.ticks(), SecondsSince(start));
  if (records.empty()) {
    std::fprintf(stderr, "no step-adapter QP recorded\n");
    return 1;
  }
  // Keep the QPs of the first structure (the adapter's is fixed).
  const model::QpData first = records.front().qp;
  records.erase(std::remove_if(records.begin(), records.end(),
                               [&first](const RecordedQp& r) { return !SameStructure(r.qp, first); }),
                records.end());
  const int all = static_cast<int>(records.size());
  const int ipopt_ticks = std::min(all, quick ? 30 : 200);
  struct Variant {
    const char* solver;
    bool warm;
  };
  for (const Variant& v : {Variant{"dense", true}, Variant{"dense", false},
                           Variant{"sparse", false}, Variant{"pdas", true},
                           Variant{"pdas", false}, Variant{"ipopt", true},
                           Variant{"ipopt", false}}) {
    const std::string solver = v.solver;
    const bool warm = v.warm;
    const bool is_ipopt = solver == "ipopt";
    const int measured = is_ipopt ? ipopt_ticks : all;
    const std::string name =
        std::string("step_adapter/") + solver + "/" + (warm ? "warm" : "cold");
    benchmark::RegisterBenchmark(name.c_str(),
                                 [=](benchmark::State& st) {
                                   RunCase(st, &records, solver, warm, measured);
                                 })
        ->UseManualTime()
        ->Iterations(measured)
        ->Unit(benchmark::kMicrosecond);
    if (!is_ipopt && measured > ipopt_ticks) {
      benchmark::RegisterBenchmark((name + "/ipopt_ticks").c_str(),
                                   [=](benchmark::State& st) {
                                     RunCase(st, &records, solver, warm, ipopt_ticks);
                                   })
          ->UseManualTime()
          ->Iterations(ipopt_ticks)
          ->Unit(benchmark::kMicrosecond);
    }
  }
  benchmark::AddCustomContext("quick", quick ? "1" : "0");
  benchmark::AddCustomContext("scenario", BenchScenarioPath());
  benchmark::AddCustomContext("recorded_qps", std::to_string(all));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
