// Shared pieces of steplab's benchmarks (bench/README.md, docs/benchmarks.md):
// the quick mode, the seed scenario, per-solve time statistics as Google
// Benchmark counters, and a generic model::Problem rebuilt from a recorded QP
// (sim/recording_solver.h) so that any solver can re-solve it.
//
// Header-only; included by the bench/<name>/ binaries as
// "closed_loop/bench_common.h".
#ifndef STEPLAB_BENCH_BENCH_COMMON_H_
#define STEPLAB_BENCH_BENCH_COMMON_H_

#include <benchmark/benchmark.h>
#include <time.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "model/problem.h"
#include "model/qp_data.h"
#include "model/solution.h"
#include "model/solver.h"
#include "sim/qp_observer.h"
#include "sim/recording_solver.h"
#include "sim/solve_stats.h"

namespace steplab::bench {

using Clock = std::chrono::steady_clock;
inline double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU time of the calling thread [s]: unlike wall time, it does not grow
// when other processes share the cores (the benchmark machine is shared).
inline double ThreadCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Quick mode: BENCH_QUICK=1 in the environment or --quick on the command line
// (removed from argv so that benchmark::Initialize does not see it).
inline bool TakeQuickFlag(int* argc, char** argv) {
  bool quick = false;
  const char* env = std::getenv("BENCH_QUICK");
  if (env != nullptr && std::strcmp(env, "") != 0 && std::strcmp(env, "0") != 0) quick = true;
  int out = 1;
  for (int i = 1; i < *argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
    } else {
      argv[out++] = argv[i];
    }
  }
  *argc = out;
  argv[out] = nullptr;
  return quick;
}

// The scenario the benchmarks record along: BENCH_SCENARIO, else the seed's
// sagittal push (examples/scenarios/seed_push_sagittal.yaml).
inline std::string BenchScenarioPath() {
  const char* env = std::getenv("BENCH_SCENARIO");
  if (env != nullptr && *env != '\0') return env;
  return std::string(STEPLAB_SOURCE_DIR) + "/examples/scenarios/seed_push_sagittal.yaml";
}

// Writes median, p90 and max of `seconds` as counters "<prefix>_median_us" ...
inline void SetTimeCounters(benchmark::State& state, const std::string& prefix,
                            const std::vector<double>& seconds) {
  std::vector<double> us(seconds.size());
  for (size_t i = 0; i < seconds.size(); ++i) us[i] = seconds[i] * 1e6;
  const sim::SolveTimeStats s = sim::ComputeSolveTimeStats(us);
  state.counters[prefix + "_median_us"] = s.median_us;
  state.counters[prefix + "_p90_us"] = s.p90_us;
  state.counters[prefix + "_max_us"] = s.max_us;
}

// The recorder of the QPs a controller solves (installed: sim/recording_solver.h)
// and the tick counter (sim/qp_observer.h with before_tick only).
using sim::RecordedQp;
using sim::RecordingSolver;

// True when a and b have the same dimensions and sparsity patterns.
inline bool SameStructure(const model::QpData& a, const model::QpData& b) {
  auto same = [](const model::SparseMatrix& x, const model::SparseMatrix& y) {
    if (x.rows() != y.rows() || x.cols() != y.cols() || x.nonZeros() != y.nonZeros()) return false;
    for (int j = 0; j <= x.outerSize(); ++j)
      if (x.outerIndexPtr()[j] != y.outerIndexPtr()[j]) return false;
    for (int k = 0; k < x.nonZeros(); ++k)
      if (x.innerIndexPtr()[k] != y.innerIndexPtr()[k]) return false;
    return true;
  };
  return a.n() == b.n() && a.m() == b.m() && same(a.P, b.P) && same(a.A, b.A);
}

// A recorded QP as a model::Problem with one block "x", one linear
// constraint "rows" (the first m − n rows of A) and one cost "cost"; the last
// n rows of A (the identity, as Problem::LowerToQp writes them) become the
// block's bounds. SetValues() writes another QP of the same structure into it
// without allocating, the way a formulation's per-tick update does.
class RebuiltQp {
 public:
  explicit RebuiltQp(const model::QpData& qp) : reference_(qp) {
    const int n = qp.n(), rows = qp.m() - n;
    if (rows < 0) throw std::invalid_argument("RebuiltQp: fewer rows than variables");
    x_ = problem_.AddVariables("x", n, qp.l.tail(n), qp.u.tail(n), Eigen::VectorXd::Zero(n));
    if (rows > 0) {
      const model::SparseMatrix top = qp.A.topRows(rows);
      rows_ = &problem_.AddLinearConstraint("rows", {x_}, top, qp.l.head(rows), qp.u.head(rows));
    }
    cost_ = &problem_.AddQuadraticCost("cost", {x_}, qp.P, qp.q, qp.r);
  }

  // Throws std::invalid_argument if `qp`'s structure differs from the first.
  void SetValues(const model::QpData& qp) {
    if (!SameStructure(qp, reference_)) throw std::invalid_argument("RebuiltQp: new structure");
    const int n = qp.n(), rows = qp.m() - n;
    problem_.SetVariableBounds(x_, qp.l.tail(n), qp.u.tail(n));
    if (rows_ != nullptr) {
      // A's top rows: the CSC values of column j that lie in rows < `rows`.
      double* v = rows_->mutable_values();
      int k_out = 0;
      for (int j = 0; j < qp.A.outerSize(); ++j)
        for (int k = qp.A.outerIndexPtr()[j]; k < qp.A.outerIndexPtr()[j + 1]; ++k)
          if (qp.A.innerIndexPtr()[k] < rows) v[k_out++] = qp.A.valuePtr()[k];
      rows_->SetBounds(qp.l.head(rows), qp.u.head(rows));
    }
    std::copy(qp.P.valuePtr(), qp.P.valuePtr() + qp.P.nonZeros(), cost_->mutable_hessian_values());
    cost_->SetLinear(qp.q, qp.r);
  }

  model::Problem& problem() { return problem_; }

 private:
  model::QpData reference_;
  model::Problem problem_;
  model::BlockId x_ = -1;
  model::LinearConstraint* rows_ = nullptr;
  model::QuadraticCost* cost_ = nullptr;
};

// |a − b| / max(1, |b|)
inline double RelativeDifference(double a, double b) {
  return std::abs(a - b) / std::max(1.0, std::abs(b));
}

}  // namespace steplab::bench

#endif  // STEPLAB_BENCH_BENCH_COMMON_H_
