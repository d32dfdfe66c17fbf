// The humanoid's whole-body QP and the closed loop on the robot
// (docs/benchmarks.md, docs/humanoid.md; issue 19's speed targets).
//
// wholebody_qp/<contacts>/<solver>: WholeBodyQp::Solve (its Update — mass
// matrix, Jacobians, values written in place — and the solve) on plant
// states recorded along a walk of the whole-body QP alone: the ZMP command is
// the DCM feedback z = ξ + (k/η)(ξ − ξ*) (as in tests/wholebody/standing_test)
// with ξ* moving from the feet's midpoint onto the left foot, a plan of the
// two initial feet and two steps forward, right then left (so the walker
// lifts each foot, swings it and puts it down), ξ* moving onto the landed
// right foot before the second step, then to the final midpoint. Every
// 10th physics tick the state (mjData), the walker's task targets and its
// contact set are kept. One iteration solves, in time order, every recorded
// state of that contact set with a solver made for the benchmark (auto,
// dense, pdas, sparse, ipopt; "auto" reports what it picked in the label).
// Counters: solve_* (Update + solve, wall clock), update_* (Update alone),
// solver_* (the solver's own total, Solution::timing), per solve.
//
// closed_loop_mujoco/<controller>: examples/scenarios/seed_nominal.yaml
// through `steplab simulate --plant mujoco`'s pipeline (sim::ApplyOverrides,
// cli::ScenarioForPlant,
// the nominal plan, cli::BuildController, sim::RunBuiltController with
// flags.plant = "mujoco"): real-time factor = simulated time / wall time of
// the loop (SimulationResult::wall_time_s), and the same on the thread's CPU
// time; one core (the loop is single-threaded).
//
// Quick mode (--quick or BENCH_QUICK=1): Ipopt on the first 20 states of each
// contact set, one closed-loop run per controller.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/controller_registry.h"
#include "cli/multibody_simulation.h"
#include "cli/plan_provider.h"
#include "closed_loop/bench_common.h"
#include "humanoid/humanoid_model.h"
#include "humanoid/mujoco_plant.h"
#include "scenario/scenario.h"
#include "sim/run.h"
#include "sim/simulate_overrides.h"
#include "solvers/registry.h"
#include "walk/robot.h"
#include "wholebody/wholebody_qp.h"
#include "wholebody/wholebody_walker.h"

namespace steplab::bench {
namespace {

bool g_quick = false;

// One recorded physics tick: the state and what the walker asked of the QP.
struct RecordedTick {
  mjData* data = nullptr;
  wholebody::ContactSet contacts = wholebody::ContactSet::kBoth;
  wholebody::WholeBodyTargets targets;
};

struct Recording {
  std::unique_ptr<humanoid::HumanoidModel> model;
  std::vector<RecordedTick> ticks;
  std::string summary;  // what the walk did, for the context
  ~Recording() {
    for (RecordedTick& t : ticks) mj_deleteData(t.data);
  }
};

// The two initial feet (right first) at the model's foot distance, a step of
// the right foot 0.1 m forward and one of the left foot 0.2 m forward: double
// support until 1.16 s, single support on the left foot to 1.64 s, the
// right landing at 1.8 s, single support on the right foot from 2.12 s to
// 3.08 s, the left landing at 3.4 s.
walk::FootstepPlan OneStepPlan(const humanoid::HumanoidModel& model) {
  const double half = 0.5 * model.walking_foot_distance_m();
  walk::FootstepPlan plan;
  walk::Footstep right, left, step;
  right.foot = walk::Foot::kRight;
  right.position = {0.0, -half};
  left.foot = walk::Foot::kLeft;
  left.position = {0.0, half};
  left.t_impact_s = 1.0;
  step = right;
  step.position = {0.1, -half};
  step.t_impact_s = 1.8;
  walk::Footstep step2 = left;
  step2.position = {0.2, half};
  step2.t_impact_s = 5.4;
  plan.steps = {right, left, step, step2};
  plan.double_support_fraction = 0.2;
  return plan;
}

const Recording& TheRecording() {
  static const Recording* recording = [] {
    auto* r = new Recording;
    r->model = std::make_unique<humanoid::HumanoidModel>();
    const humanoid::HumanoidModel& model = *r->model;
    humanoid::MujocoPlant plant(model);
    const walk::FootstepPlan plan = OneStepPlan(model);
    plant.Reset(0.0, plan.steps[1], plan.steps[0]);
    const walk::RobotParams lip = model.LipParams(walk::RobotPreset("hrp4_seed"));
    wholebody::WholeBodyWalker walker(model, lip, wholebody::WalkerSettings(),
                                      wholebody::WholeBodyQpSettings(), "auto");
    walker.Reset(plant);
    const double eta = lip.eta(), gain = 3.0;
    const Eigen::Vector2d mid0 = 0.5 * (plan.steps[0].position + plan.steps[1].position);
    const Eigen::Vector2d left = plan.steps[1].position;
    const Eigen::Vector2d mid2 = 0.5 * (plan.steps[2].position + plan.steps[3].position);
    double t_landed = -1;
    int failures = 0, landed = 0, counts[3] = {0, 0, 0};
    control::ControlCommand command;
    for (int k = 0; k < 6200; ++k) {
      const double t = plant.t_s();
      if (k % 10 == 0) {  // the control tick: 100 Hz
        Eigen::Vector2d target;
        if (landed == 1) {  // onto the right foot that landed
          const double s = std::min(1.0, (t - t_landed) / 0.2);
          target = left + s * (plan.steps[2].position - left);
        } else if (landed >= 2) {  // to the final midpoint
          const double s = std::min(1.0, (t - t_landed) / 0.4);
          target = plan.steps[2].position + s * (mid2 - plan.steps[2].position);
        } else {
          const double s = std::clamp((t - 0.3) / 0.6, 0.0, 1.0);
          target = mid0 + s * (left - mid0);
        }
        const Eigen::Vector2d dcm = plant.com().head<2>() + plant.com_velocity().head<2>() / eta;
        command.zmp = dcm + (gain / eta) * (dcm - target);
        walker.SetCommand(plant, command, plan);
      }
      const humanoid::ContactReading contacts = plant.ReadContacts();
      if (contacts.non_foot_contact) throw std::runtime_error("bench_wholebody: the robot fell");
      const wholebody::PhysicsTick tick = walker.Tick(plant, plan, contacts);
      if (!model::IsSuccess(tick.status)) ++failures;
      if (tick.touchdown.happened) {
        t_landed = t;
        ++landed;
      }
      if (k % 10 == 0) {
        RecordedTick rec;
        rec.data = mj_makeData(model.mj());
        mj_copyData(rec.data, model.mj(), plant.data());
        rec.contacts = tick.contacts;
        rec.targets = walker.targets();
        ++counts[static_cast<int>(tick.contacts)];
        r->ticks.push_back(std::move(rec));
      }
      plant.Step(walker.torques(), Eigen::Vector2d::Zero());
    }
    r->summary = std::to_string(r->ticks.size()) + " states (both " + std::to_string(counts[0]) +
                 ", left " + std::to_string(counts[1]) + ", right " + std::to_string(counts[2]) +
                 "), landings " + std::to_string(landed) + ", failed solves " +
                 std::to_string(failures);
    return r;
  }();
  return *recording;
}

void BM_WholeBodyQp(benchmark::State& state, wholebody::ContactSet set, std::string solver) {
  const Recording& rec = TheRecording();
  const humanoid::HumanoidModel& model = *rec.model;
  std::vector<const RecordedTick*> ticks;
  for (const RecordedTick& t : rec.ticks) {
    if (t.contacts == set) ticks.push_back(&t);
  }
  if (ticks.empty()) {
    state.SkipWithError("no recorded state of this contact set");
    return;
  }
  if (g_quick && solver == "ipopt" && ticks.size() > 20) ticks.resize(20);
  humanoid::MujocoPlant plant(model);
  wholebody::WholeBodyQp qp(model, wholebody::WholeBodyQpSettings(), solver);
  std::vector<double> solve_s, update_s, solver_s;
  int failures = 0;
  std::string backend;
  for (auto _ : state) {
    double iteration_s = 0;
    for (const RecordedTick* t : ticks) {
      mj_copyData(plant.data(), model.mj(), t->data);
      const Clock::time_point t0 = Clock::now();
      qp.Update(plant, set, t->targets);
      update_s.push_back(SecondsSince(t0));
      const Clock::time_point t1 = Clock::now();
      const model::Solution& sol = qp.Solve(plant, set, t->targets);
      const double s = SecondsSince(t1);
      benchmark::DoNotOptimize(sol.objective);
      solve_s.push_back(s);
      solver_s.push_back(sol.timing.total_s);
      iteration_s += s;
      if (!model::IsSuccess(sol.status)) ++failures;
      backend = sol.backend;
    }
    state.SetIterationTime(iteration_s);
  }
  SetTimeCounters(state, "solve", solve_s);
  SetTimeCounters(state, "update", update_s);
  SetTimeCounters(state, "solver", solver_s);
  const model::Problem& p = qp.problem(set);
  state.counters["states"] = static_cast<double>(ticks.size());
  state.counters["failures"] = failures;
  state.counters["n"] = p.num_variables();
  state.SetLabel(backend);
}

void BM_ClosedLoopMujoco(benchmark::State& state, std::string controller) {
  scenario::Scenario loaded = scenario::LoadScenario(
      std::string(STEPLAB_SOURCE_DIR) + "/examples/scenarios/seed_nominal.yaml");
  sim::SimulateOverrides flags;
  flags.controller = controller;
  flags.plant = "mujoco";
  sim::ApplyOverrides(flags, &loaded);  // as `steplab simulate` does before RunSimulation
  const scenario::Scenario s = cli::ScenarioForPlant(loaded, flags);
  const walk::FootstepPlan nominal = cli::NominalPlan(s);
  double wall_s = 0, cpu_s = 0, simulated_s = 0;
  sim::RunReport last;
  for (auto _ : state) {
    control::BuiltController c = cli::BuildController(controller, s, nominal, flags);
    const double cpu0 = ThreadCpuSeconds();
    last = sim::RunBuiltController(s, nominal, c, flags);
    cpu_s += ThreadCpuSeconds() - cpu0;
    state.SetIterationTime(last.result.wall_time_s);
    wall_s += last.result.wall_time_s;
    simulated_s += last.result.ticks * s.timing.control_period_s;
  }
  const sim::MultibodyStats& mb = last.result.multibody;
  state.counters["real_time_factor"] = simulated_s / wall_s;
  state.counters["real_time_factor_cpu"] = simulated_s / cpu_s;
  state.counters["simulated_s"] = last.result.ticks * s.timing.control_period_s;
  state.counters["recovered"] = last.result.verdict.recovered ? 1 : 0;
  state.counters["fell"] = last.result.verdict.fell ? 1 : 0;
  state.counters["qp_failures"] = last.result.qp_failures;
  state.counters["controller_solve_median_us"] = last.result.solve_time.median_us;
  state.counters["wbc_solves"] = mb.wbc_solves;
  state.counters["wbc_failures"] = mb.wbc_failures;
  state.counters["wbc_median_us"] = mb.wbc_time.median_us;
  state.counters["wbc_p90_us"] = mb.wbc_time.p90_us;
  state.counters["wbc_max_us"] = mb.wbc_time.max_us;
  state.SetLabel(last.result.verdict.detail);
}

}  // namespace
}  // namespace steplab::bench

int main(int argc, char** argv) {
  using namespace steplab;
  bench::g_quick = bench::TakeQuickFlag(&argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  const wholebody::ContactSet sets[] = {wholebody::ContactSet::kBoth, wholebody::ContactSet::kLeft,
                                        wholebody::ContactSet::kRight};
  for (wholebody::ContactSet set : sets) {
    for (const char* solver : {"auto", "dense", "pdas", "sparse", "ipopt"}) {
      const std::string name = std::string("wholebody_qp/") + wholebody::ToString(set) + "/" + solver;
      benchmark::RegisterBenchmark(name.c_str(), bench::BM_WholeBodyQp, set, std::string(solver))
          ->UseManualTime()
          ->Iterations(std::string(solver) == "ipopt" ? 1 : (bench::g_quick ? 3 : 10))
          ->Unit(benchmark::kMillisecond);
    }
  }
  for (const char* controller : {"ismpc", "dcm"}) {
    const std::string name = std::string("closed_loop_mujoco/") + controller;
    benchmark::RegisterBenchmark(name.c_str(), bench::BM_ClosedLoopMujoco, std::string(controller))
        ->UseManualTime()
        ->Iterations(bench::g_quick ? 1 : 3)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::AddCustomContext("quick", bench::g_quick ? "1" : "0");
  benchmark::AddCustomContext("recording", bench::TheRecording().summary);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
