// Per-tick solve time of the IS-MPC QP [IS-MPC §IV] (formulations/ismpc) over
// tails × C × formulation × solver, on QPs recorded along closed-loop runs of
// the seed scenario (docs/benchmarks.md).
//
// 1. Recording: for each (tail, C) the IS-MPC controller runs the scenario in
//    closed loop (sparse formulation, solved by the sparse solver, or by
//    BENCH_RECORD_SOLVER; wrapped in a RecordingSolver) and, at each tick of
//    a window around the push, keeps what the QP of that tick is made from:
//    the measured plant state and the controller's footstep plan after step
//    timing adaptation (IsmpcController::SetTickHook, called just before the
//    solve), and the recording solver's objective.
// 2. Replay: an IsmpcProblem per formulation rebuilds each tick's QP from the
//    snapshot exactly as the controller does (horizon layout, tail and
//    stability constraint, IsmpcProblem::Update, initial guess) -- the
//    "problem update", timed apart -- and the solver under test solves it:
//      warm: the Solution of the previous tick of the window, shifted by
//            one sample (ismpc::ShiftSolutionBySample), is passed in (its
//            duals name the starting active set for dense, x/duals for ipopt
//            with warm_start = 1), the dense solver is told the shift
//            (ismpc::SampleShiftMaps, model::Solver::SetWarmStartShift) and
//            the initial guess is the previous solution's ZMP velocities
//            (IsmpcProblem::ZmpVelocities) shifted by one sample: what
//            IsmpcController does;
//      cold: a fresh Solution, warm starts off, ZMP velocities guessed zero.
//    The sparse interior-point solver has no warm start: it is run once
//    ("cold"). pdas warm gets the same shifted duals and shift maps as dense.
// Each benchmark iteration is one tick; times are per solve (manual time =
// wall time of Solver::Solve). Counters: median/p90/max of the update, the
// solve (wall and thread CPU time), the solver proper
// (Solution::timing.solver_s) and the whole tick;
// failures; fallbacks (pdas solves answered by its interior-point fallback,
// Solution::backend "pdas(sparse)"); the largest relative objective difference to the recording run.
//
// A (tail, C) is recorded when its first benchmark runs, so a
// --benchmark_filter also skips the closed-loop runs it does not need.
// Quick mode (--quick or BENCH_QUICK=1): the anticipative tail, C ∈ {100,
// 160}, a shorter window, no dense solver on the sparse and offset
// formulations. Full:
// every tail, C ∈ {50, 100, 160, 200}, Ipopt everywhere on the first ticks
// of the window, the dense solver on the sparse and offset formulations on those ticks
// for C ≤ 100.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "closed_loop/bench_common.h"
#include "closed_loop/bench_controllers.h"
#include "footsteps/scenario_planning.h"
#include "ismpc/horizon.h"
#include "ismpc/ismpc_controller.h"
#include "ismpc/ismpc_problem.h"
#include "ismpc/ismpc_settings.h"
#include "ismpc/stability_constraint.h"
#include "ismpc/tail.h"
#include "model/solver.h"
#include "qp/qp_solvers.h"
#include "scenario/scenario.h"
#include "scenario/yaml_reader.h"
#include "sim/run.h"
#include "sim/simulate_overrides.h"
#include "solvers/registry.h"

namespace steplab::bench {
namespace {

using ismpc::Formulation;
using ismpc::TailKind;

struct Plan {
  std::vector<TailKind> tails;
  std::vector<int> horizons;  // C
  int window_ticks = 0;       // measured ticks per recording
  int ipopt_ticks = 0;        // Ipopt solves the first ipopt_ticks of them
  std::vector<TailKind> ipopt_tails;
  // The dense solver on the sparse formulation (2C more variables, O(n³)
  // factorisation: ~0.8 s CPU per solve at C = 100 on the benchmark machine)
  // runs only on Ipopt's ticks and up to this C (0: never).
  int dense_sparse_max_C = 0;
};

Plan MakePlan(bool quick) {
  Plan p;
  p.tails = {TailKind::kTruncated, TailKind::kPeriodic, TailKind::kAnticipative};
  if (quick) {
    p.tails = {TailKind::kAnticipative};
    p.horizons = {100, 160};
    p.window_ticks = 30;
    p.ipopt_ticks = 5;
    p.ipopt_tails = {TailKind::kAnticipative};
  } else {
    p.horizons = {50, 100, 160, 200};
    p.window_ticks = 60;
    p.ipopt_ticks = 10;
    p.ipopt_tails = p.tails;
    p.dense_sparse_max_C = 100;
  }
  return p;
}

// What a tick's QP is made from.
struct TickSnapshot {
  int tick = 0;
  sim::PlantState state;
  walk::FootstepPlan plan;  // after step timing adaptation, before the solve
  double objective = 0;     // the recording solver's
  bool solved = false;
};

struct Recording {
  TailKind tail = TailKind::kAnticipative;
  int C = 0;
  ismpc::IsmpcSettings settings;
  std::vector<TickSnapshot> ticks;  // ticks[0] primes the warm start, 1.. are measured
};

struct StopRecording {};

// The solver of the recording runs: BENCH_RECORD_SOLVER, else "sparse".
std::string RecordingSolverName() {
  const char* env = std::getenv("BENCH_RECORD_SOLVER");
  return env != nullptr && *env != '\0' ? env : "sparse";
}

Recording Record(const scenario::Scenario& s, const walk::FootstepPlan& nominal, TailKind tail,
                 int C, int first_tick, int num_ticks) {
  Recording rec;
  rec.tail = tail;
  rec.C = C;
  rec.settings = IsmpcSettingsOf(s);
  rec.settings.tail = tail;
  rec.settings.horizon_s = C * rec.settings.sampling_s;
  rec.settings.preview_s = std::max(rec.settings.preview_s, rec.settings.horizon_s);
  // The sparse formulation: the same minimiser as the condensed one
  // (tests/ismpc), several times cheaper for the sparse solver.
  rec.settings.formulation = Formulation::kSparse;
  auto owned = std::make_unique<RecordingSolver>(solvers::MakeSolver(RecordingSolverName()));
  RecordingSolver* recorder = owned.get();
  ismpc::IsmpcController controller(rec.settings, s.robot, nominal, std::move(owned));
  int tick = -1;
  const int last_tick = first_tick + num_ticks;  // primer + num_ticks measured
  controller.SetTickHook([&](const ismpc::IsmpcController& c, model::Problem&) {
    recorder->recording = tick >= first_tick && tick <= last_tick;
    recorder->tick = tick;
    if (recorder->recording) rec.ticks.push_back({tick, c.state(), c.plan(), 0.0, false});
  });
  sim::QpObserver counted(controller, {}, nullptr, [&](int k, const sim::PlantState&) {
    if (k > last_tick) throw StopRecording{};
    tick = k;
  });
  sim::SimulateOverrides flags;
  flags.controller = "ismpc";
  try {
    sim::RunWithController(s, nominal, counted, flags);
  } catch (const StopRecording&) {
  }
  for (TickSnapshot& t : rec.ticks) {
    for (const RecordedQp& r : recorder->records) {
      if (r.tick != t.tick) continue;
      t.objective = r.solution.objective;
      t.solved = model::IsSuccess(r.solution.status);
    }
  }
  return rec;
}

// Rebuilds a recorded tick's QP the way IsmpcController::Step does.
class Replay {
 public:
  Replay(const Recording& rec, Formulation formulation, const walk::RobotParams& robot,
         const walk::FootstepPlan& nominal)
      : rec_(rec),
        nominal_(nominal),
        C_(rec.settings.control_samples()),
        layout_(C_, rec.settings.preview_samples(),
                ismpc::MaxAdaptableFootsteps(rec.settings.horizon_s, robot.t_min_s, nominal),
                rec.settings.sampling_s, robot.d_zx_m, robot.d_zy_m),
        stability_(ismpc::MakeTail(rec.settings.tail, rec.settings.residual), C_, robot.eta(),
                   rec.settings.sampling_s),
        qp_(Config(rec.settings, formulation, robot, nominal)),
        guess_x_(Eigen::VectorXd::Zero(C_)),
        guess_y_(Eigen::VectorXd::Zero(C_)),
        u_x_(Eigen::VectorXd::Zero(C_)),
        u_y_(Eigen::VectorXd::Zero(C_)) {
    context_.layout = &layout_;
    context_.eta = robot.eta();
    tick_.layout = &layout_;
    tick_.nominal = &nominal_;
    tick_.stability = &stability_;
  }

  // After a solve of the current tick: its ZMP velocities, for the next
  // tick's initial guess (IsmpcController keeps them the same way).
  void AfterSolve(const model::Solution& solution) {
    have_u_ = model::IsSuccess(solution.status);
    if (have_u_) qp_.ZmpVelocities(solution, tick_, &u_x_, &u_y_);
  }

  // Writes snapshot k's values; `previous` (may be null) is the previous
  // tick's solution, shifted into the initial guess and shifted in place
  // (ismpc::ShiftSolutionBySample) as IsmpcController does. Returns the
  // seconds.
  double Update(int k, model::Solution* previous, model::Solver* solver = nullptr) {
    const TickSnapshot& snap = rec_.ticks[k];
    const auto t0 = Clock::now();
    context_.plan = &snap.plan;
    context_.zmp = snap.state.zmp;
    layout_.Update(snap.plan, snap.state.t_s);
    stability_.Update(context_, snap.state.dcm);
    tick_.plan = &snap.plan;
    tick_.zmp = snap.state.zmp;
    qp_.Update(tick_);
    if (previous != nullptr && have_u_) {
      for (int i = 0; i < C_; ++i) {
        const int src = std::min(i + 1, C_ - 1);
        guess_x_[i] = u_x_[src];
        guess_y_[i] = u_y_[src];
      }
    } else {
      guess_x_.setZero();
      guess_y_.setZero();
    }
    qp_.SetInitialGuess(tick_, guess_x_, guess_y_);
    if (previous != nullptr && previous_first_adaptable_ >= 0 &&
        previous->status != model::SolveStatus::kNotSolved) {
      const int slot_shift = layout_.first_adaptable() - previous_first_adaptable_;
      ismpc::ShiftSolutionBySample(qp_, slot_shift, previous);
      if (solver != nullptr) {  // the controller's hint (model::Solver::SetWarmStartShift)
        ismpc::SampleShiftMaps(qp_, slot_shift, &shift_rows_, &shift_columns_);
        solver->SetWarmStartShift(shift_rows_, shift_columns_);
      }
    }
    previous_first_adaptable_ = layout_.first_adaptable();
    return SecondsSince(t0);
  }

  model::Problem& problem() { return qp_.problem(); }
  int num_ticks() const { return static_cast<int>(rec_.ticks.size()); }
  const TickSnapshot& snapshot(int k) const { return rec_.ticks[k]; }

 private:
  static ismpc::IsmpcProblemConfig Config(const ismpc::IsmpcSettings& s, Formulation f,
                                          const walk::RobotParams& robot,
                                          const walk::FootstepPlan& nominal) {
    ismpc::IsmpcProblemConfig c;
    c.control_samples = s.control_samples();
    c.max_footsteps = ismpc::MaxAdaptableFootsteps(s.horizon_s, robot.t_min_s, nominal);
    c.delta_s = s.sampling_s;
    c.beta = s.beta;
    c.formulation = f;
    c.robot = robot;
    return c;
  }

  const Recording& rec_;
  walk::FootstepPlan nominal_;
  int C_;
  ismpc::HorizonLayout layout_;
  ismpc::StabilityConstraint stability_;
  ismpc::IsmpcProblem qp_;
  ismpc::TailContext context_;
  ismpc::IsmpcTick tick_;
  Eigen::VectorXd guess_x_, guess_y_;
  Eigen::VectorXd u_x_, u_y_;  // ZMP velocities of the last solve (AfterSolve)
  bool have_u_ = false;
  int previous_first_adaptable_ = -1;  // the layout's at the last Update
  std::vector<int> shift_rows_, shift_columns_;
};

model::SolverOptions Options(const std::string& solver, bool warm) {
  // warm_start: an int 0/1 in every back-end (sparse accepts it and starts from its own point).
  if (solver == "dense" || solver == "pdas" || solver == "ipopt")
    return {{"warm_start", warm ? 1 : 0}};
  return {};
}

// Recordings are made on first use (so that --benchmark_filter skips the
// closed-loop runs nobody needs) and kept for the other benchmarks.
struct RecordingKey {
  TailKind tail;
  int C;
  bool operator<(const RecordingKey& o) const { return tail != o.tail ? tail < o.tail : C < o.C; }
};

struct RecordingSource {
  const scenario::Scenario* scenario = nullptr;
  const walk::FootstepPlan* nominal = nullptr;
  int first_tick = 0, window_ticks = 0;
  std::map<RecordingKey, std::unique_ptr<Recording>> cache;

  const Recording& Get(TailKind tail, int C) {
    std::unique_ptr<Recording>& r = cache[{tail, C}];
    if (!r) {
      const auto start = Clock::now();
      const double cpu0 = ThreadCpuSeconds();
      r = std::make_unique<Recording>(
          Record(*scenario, *nominal, tail, C, first_tick, window_ticks));
      std::fprintf(stderr,
                   "recorded %s C=%d with %s: %zu ticks from tick %d in %.2f s (CPU %.2f s)\n",
                   ismpc::ToString(tail), C, RecordingSolverName().c_str(), r->ticks.size(),
                   first_tick, SecondsSince(start), ThreadCpuSeconds() - cpu0);
    }
    return *r;
  }
};

void RunCase(benchmark::State& state, RecordingSource* source, TailKind tail, int C,
             Formulation formulation, const std::string& solver_name, bool warm, int wanted) {
  const Recording* rec = &source->Get(tail, C);
  const int recorded = static_cast<int>(rec->ticks.size()) - 1;
  if (recorded < 1) {
    state.SkipWithError("no tick recorded (the run ended before the window)");
    for (auto _ : state) {
    }
    return;
  }
  const int measured = std::min(wanted, recorded);
  Replay replay(*rec, formulation, source->scenario->robot, *source->nominal);
  auto solver = solvers::MakeSolver(solver_name, Options(solver_name, warm));
  model::Solution solution;
  std::vector<double> update_s, lowering_s, solver_s, solve_s, tick_s, solve_cpu_s, update_cpu_s;
  double max_obj_diff = 0, iterations = 0, active = 0;
  int failures = 0, fallbacks = 0, i = 0;
  for (auto _ : state) {
    const int k = 1 + (i++ % measured);
    if (warm && k == 1) {  // prime: the tick before the window
      replay.Update(0, nullptr);
      solver->Solve(replay.problem(), &solution);
      replay.AfterSolve(solution);
    }
    if (!warm) solution = model::Solution();
    const double ucpu0 = ThreadCpuSeconds();
    const double up = replay.Update(k, warm ? &solution : nullptr, warm ? solver.get() : nullptr);
    const double cpu0 = ThreadCpuSeconds();
    const auto t0 = Clock::now();
    const model::SolveStatus status = solver->Solve(replay.problem(), &solution);
    const double wall = SecondsSince(t0);
    solve_cpu_s.push_back(ThreadCpuSeconds() - cpu0);
    replay.AfterSolve(solution);
    update_cpu_s.push_back(cpu0 - ucpu0 + solution.timing.update_s);
    state.SetIterationTime(wall);
    update_s.push_back(up + solution.timing.update_s);
    lowering_s.push_back(solution.timing.update_s);
    solver_s.push_back(solution.timing.solver_s);
    solve_s.push_back(wall);
    tick_s.push_back(up + wall);
    iterations += solution.iterations;
    fallbacks += std::strcmp(solution.backend, "pdas(sparse)") == 0;
    active += static_cast<double>((solution.y_rows.array() != 0).count() +
                                  (solution.y_bounds.array() != 0).count());
    if (!model::IsSuccess(status)) {
      ++failures;
    } else if (replay.snapshot(k).solved) {
      max_obj_diff = std::max(max_obj_diff,
                              RelativeDifference(solution.objective, replay.snapshot(k).objective));
    }
  }
  SetTimeCounters(state, "solve", solve_s);
  SetTimeCounters(state, "solve_cpu", solve_cpu_s);
  SetTimeCounters(state, "solver", solver_s);
  SetTimeCounters(state, "update", update_s);
  SetTimeCounters(state, "update_cpu", update_cpu_s);
  SetTimeCounters(state, "lowering", lowering_s);
  SetTimeCounters(state, "tick", tick_s);
  state.counters["C"] = rec->C;
  state.counters["ticks"] = measured;
  state.counters["failures"] = failures;
  state.counters["fallbacks"] = fallbacks;
  state.counters["iterations_mean"] = iterations / std::max<double>(1, solve_s.size());
  state.counters["active_mean"] = active / std::max<double>(1, solve_s.size());
  state.counters["max_rel_objective_diff"] = max_obj_diff;
  state.counters["n"] = replay.problem().num_variables();
  state.counters["m"] = replay.problem().num_linear_rows() + replay.problem().num_variables();
}

}  // namespace
}  // namespace steplab::bench

int main(int argc, char** argv) {
  using namespace steplab;
  using namespace steplab::bench;
  const bool quick = TakeQuickFlag(&argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  const Plan plan = MakePlan(quick);
  static scenario::Scenario s = scenario::LoadScenario(BenchScenarioPath());
  static walk::FootstepPlan nominal = footsteps::PlanScenario(s).plan;
  // The window: from 5 ticks before the first push (the primer one earlier).
  const std::vector<lip::TimedPush> pushes = sim::ResolvePushes(s, nominal);
  const double t0 = nominal.steps[0].t_impact_s;
  const double t_push = pushes.empty() ? t0 + 2.0 : pushes[0].t_begin_s;
  const int first_tick =
      std::max(0, static_cast<int>(std::lround((t_push - t0) / s.timing.control_period_s)) - 6);

  static RecordingSource source;
  source.scenario = &s;
  source.nominal = &nominal;
  source.first_tick = first_tick;
  source.window_ticks = plan.window_ticks;

  struct Variant {
    const char* solver;
    bool warm;
  };
  const std::vector<Variant> variants = {
      {"sparse", false}, {"dense", true},  {"dense", false},
      {"pdas", true},    {"pdas", false},  {"ipopt", true}, {"ipopt", false}};
  auto has = [](const std::vector<TailKind>& v, TailKind t) {
    return std::find(v.begin(), v.end(), t) != v.end();
  };
  for (TailKind tail : plan.tails) {
    for (int C : plan.horizons) {
      for (Formulation f : {Formulation::kCondensed, Formulation::kSparse, Formulation::kOffset}) {
        for (const Variant& v : variants) {
          const bool is_ipopt = std::string(v.solver) == "ipopt";
          if (is_ipopt && !has(plan.ipopt_tails, tail)) continue;
          const bool dense_on_sparse =
              std::string(v.solver) == "dense" && f != Formulation::kCondensed;
          if (dense_on_sparse && C > plan.dense_sparse_max_C) continue;
          const bool few = is_ipopt || dense_on_sparse;
          const int measured = few ? plan.ipopt_ticks : plan.window_ticks;
          const std::string name = std::string("ismpc/") + ismpc::ToString(tail) +
                                   "/C:" + std::to_string(C) + "/" + ismpc::ToString(f) + "/" +
                                   v.solver + "/" + (v.warm ? "warm" : "cold");
          const std::string solver = v.solver;
          const bool warm = v.warm;
          benchmark::RegisterBenchmark(name.c_str(),
                                       [=](benchmark::State& st) {
                                         RunCase(st, &source, tail, C, f, solver, warm, measured);
                                       })
              ->UseManualTime()
              ->Iterations(measured)
              ->Unit(benchmark::kMicrosecond);
          // Native solvers also on Ipopt's ticks only, for the speed-up ratio.
          if (!is_ipopt && has(plan.ipopt_tails, tail) && plan.ipopt_ticks < measured) {
            const int sub = plan.ipopt_ticks;
            benchmark::RegisterBenchmark(
                (name + "/ipopt_ticks").c_str(),
                [=](benchmark::State& st) { RunCase(st, &source, tail, C, f, solver, warm, sub); })
                ->UseManualTime()
                ->Iterations(sub)
                ->Unit(benchmark::kMicrosecond);
          }
        }
      }
    }
  }
  benchmark::AddCustomContext("recording_solver", RecordingSolverName());
  benchmark::AddCustomContext("quick", quick ? "1" : "0");
  benchmark::AddCustomContext("scenario", BenchScenarioPath());
  benchmark::AddCustomContext("window_first_tick", std::to_string(first_tick));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
