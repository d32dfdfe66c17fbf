// Per-solve time of the sparse interior-point and dense Goldfarb–Idnani
// solvers after set-up (the real-time path): Maros–Meszaros small problems
// from tests/data and random QPs (test_problems.h) re-solved with new values.
#include <benchmark/benchmark.h>

#include <string>

#include "qp/dense_active_set_solver.h"
#include "qp/mat_io.h"
#include "qp/sparse_ipm_solver.h"
#include "test_problems.h"

namespace steplab::qp {
namespace {

template <typename Solver>
void SolveRepeatedly(benchmark::State& state, const model::QpData& qp) {
  Solver solver;
  solver.Setup(qp);
  QpResult r;
  solver.Solve(qp, &r);
  for (auto _ : state) {
    solver.Solve(qp, &r);
    benchmark::DoNotOptimize(r.objective);
  }
  state.counters["iterations"] = r.iterations;
  state.counters["solved"] = model::IsSuccess(r.status) ? 1 : 0;
}

void MarosMeszaros(benchmark::State& state, const char* name, bool dense) {
  const model::QpData qp =
      ReadQpMat(std::string(STEPLAB_SOURCE_DIR) + "/tests/data/maros_meszaros/" + name + ".mat");
  if (dense) SolveRepeatedly<DenseActiveSetSolver>(state, qp);
  else SolveRepeatedly<SparseIpmSolver>(state, qp);
}

void Random(benchmark::State& state, bool dense) {
  const int n = static_cast<int>(state.range(0));
  const model::QpData qp = testing::RandomQp(n, n / 2 + 1, n, 42);
  if (dense) SolveRepeatedly<DenseActiveSetSolver>(state, qp);
  else SolveRepeatedly<SparseIpmSolver>(state, qp);
}

}  // namespace

#define STEPLAB_MM(name)                                                      \
  BENCHMARK_CAPTURE(MarosMeszaros, sparse_##name, #name, false)->Unit(benchmark::kMicrosecond); \
  BENCHMARK_CAPTURE(MarosMeszaros, dense_##name, #name, true)->Unit(benchmark::kMicrosecond)

STEPLAB_MM(HS21);
STEPLAB_MM(HS118);
STEPLAB_MM(QAFIRO);
STEPLAB_MM(CVXQP1_S);
STEPLAB_MM(QPCBLEND);
STEPLAB_MM(QSC205);
BENCHMARK_CAPTURE(Random, sparse, false)->Arg(5)->Arg(20)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Random, dense, true)->Arg(5)->Arg(20)->Arg(100)->Unit(benchmark::kMicrosecond);

}  // namespace steplab::qp
