// The whole closed-loop seed scenario per controller and solver
// (docs/benchmarks.md): ticks per second and the real-time factor, simulated
// time / wall time of the loop (SimulationResult::wall_time_s; building the
// controller is outside it), and the same on the thread's CPU time of the run
// (which also counts resolving the pushes, a few µs). One benchmark iteration is one run of the
// scenario from the start. IS-MPC runs with its scenario settings (C = 160,
// anticipative tail, sparse QP unless the file says otherwise), the DCM
// controller with its own; only the solver changes. Both are built by the
// `steplab simulate` factories (formulations/cli/*_controller_factory.cc)
// and run by its tick pipeline, sim::RunBuiltController.
//
// Quick mode (--quick or BENCH_QUICK=1): IS-MPC with the sparse solver on the
// sparse and offset formulations, the warm-started dense solver on the
// condensed one and the warm-started pdas solver on the offset and sparse ones
// (several runs: it is fast), and auto on the scenario's formulation (the
// default offset: pdas); the full mode adds Ipopt and the sparse solver on
// the condensed QP.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "closed_loop/bench_common.h"
#include "footsteps/scenario_planning.h"
#include "scenario/scenario.h"
#include "cli/controller_registry.h"
#include "sim/run.h"
#include "sim/simulate_overrides.h"

namespace steplab::bench {
namespace {

struct Setup {
  scenario::Scenario scenario;
  walk::FootstepPlan nominal;
};

const Setup& TheSetup() {
  static const Setup setup = [] {
    Setup s{scenario::LoadScenario(BenchScenarioPath()), {}};
    s.nominal = footsteps::PlanScenario(s.scenario).plan;
    return s;
  }();
  return setup;
}

// The controller as `steplab simulate --controller C --solver S
// [--formulation F]` builds it (cli/controller_registry.h).
control::BuiltController Make(const sim::SimulateOverrides& flags) {
  const Setup& setup = TheSetup();
  return cli::BuildController(flags.controller, setup.scenario, setup.nominal, flags);
}

void BM_ClosedLoop(benchmark::State& state, std::string controller, std::string solver,
                   std::string formulation) {
  const Setup& setup = TheSetup();
  sim::SimulateOverrides flags;
  flags.controller = controller;
  flags.solver = solver;
  if (!formulation.empty()) flags.formulation = formulation;
  double wall_s = 0, cpu_s = 0, simulated_s = 0, ticks = 0, solves = 0;
  sim::RunReport last;
  for (auto _ : state) {
    control::BuiltController c = Make(flags);
    const double cpu0 = ThreadCpuSeconds();
    // The tick pipeline of `steplab simulate` (sim/run.h), QP observer included.
    last = sim::RunBuiltController(setup.scenario, setup.nominal, c, flags);
    cpu_s += ThreadCpuSeconds() - cpu0;
    state.SetIterationTime(last.result.wall_time_s);
    wall_s += last.result.wall_time_s;
    ticks += last.result.ticks;
    simulated_s += last.result.ticks * setup.scenario.timing.control_period_s;
    solves += last.result.solve_time.count;
  }
  state.counters["ticks_per_run"] = last.result.ticks;
  state.counters["ticks_per_s"] = ticks / wall_s;
  state.counters["real_time_factor"] = simulated_s / wall_s;
  // The same on the thread's CPU time (the machine is shared; see bench_common.h).
  state.counters["real_time_factor_cpu"] = simulated_s / cpu_s;
  state.counters["ticks_per_cpu_s"] = ticks / cpu_s;
  state.counters["recovered"] = last.result.verdict.recovered ? 1 : 0;
  state.counters["qp_failures"] = last.result.qp_failures;
  state.counters["solves_per_run"] = solves / state.iterations();
  state.counters["solve_median_us"] = last.result.solve_time.median_us;
  state.counters["solve_p90_us"] = last.result.solve_time.p90_us;
  state.counters["solve_max_us"] = last.result.solve_time.max_us;
  std::string backends;
  for (const std::string& b : last.solver_backends) backends += (backends.empty() ? "" : ",") + b;
  state.SetLabel(last.result.verdict.detail + (backends.empty() ? "" : " [" + backends + "]"));
}

}  // namespace
}  // namespace steplab::bench

int main(int argc, char** argv) {
  using steplab::bench::BM_ClosedLoop;
  const bool quick = steplab::bench::TakeQuickFlag(&argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  struct Case {
    const char* controller;
    const char* solver;
    const char* formulation;
    int iterations;
  };
  // IS-MPC solves ~800 QPs of C = 160 per run (milliseconds each with the
  // sparse formulation, a few hundred with the condensed one): one run per
  // case; quick mode keeps the fastest IS-MPC configurations of bench_ismpc.
  const int n = quick ? 3 : 10;
  std::vector<Case> cases = {
      {"dcm", "dense", "", n},  {"dcm", "sparse", "", n},
      {"dcm", "auto", "", n},   {"dcm", "ipopt", "", 1},
      {"ismpc", "sparse", "sparse", 1}, {"ismpc", "sparse", "offset", 1},
      {"ismpc", "dense", "condensed", 1},
      {"ismpc", "pdas", "offset", n},   {"ismpc", "pdas", "sparse", n},
      {"dcm", "pdas", "", n},           {"ismpc", "auto", "", n},
  };
  if (!quick) {
    cases.push_back({"ismpc", "ipopt", "sparse", 1});
    cases.push_back({"ismpc", "sparse", "condensed", 1});
  }
  for (const Case& c : cases) {
    std::string name = std::string("closed_loop/") + c.controller + "/" + c.solver;
    if (*c.formulation != '\0') name += std::string("/") + c.formulation;
    benchmark::RegisterBenchmark(name.c_str(), BM_ClosedLoop, std::string(c.controller),
                                 std::string(c.solver), std::string(c.formulation))
        ->UseManualTime()
        ->Iterations(c.iterations)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::AddCustomContext("quick", quick ? "1" : "0");
  benchmark::AddCustomContext("scenario", steplab::bench::BenchScenarioPath());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
