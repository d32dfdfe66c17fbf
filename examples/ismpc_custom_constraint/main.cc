// Extending the IS-MPC problem without editing formulations/: a user
// constraint added to the controller's model::Problem after construction,
// its values written every tick by the controller's hook.
//
//   "zmp_velocity_limit": |ẋ_z^{k+i}|, |ẏ_z^{k+i}| ≤ v_max(t) for all i, identity
//   rows on the blocks zmp_velocity_x / zmp_velocity_y. The hook sets the
//   bounds each tick: loose (2 v_max) for the first second of the walk, then
//   v_max, to show that anything the hook sees (time, state, layout) can
//   drive the term's values.
//
//   ismpc_custom_constraint [V_MAX_MPS] [SOLVER]
//   (defaults 1.5 m/s, sparse; the sagittal seed push scenario; plain IS-MPC
//   reaches 2.6 m/s there, and 0.8 m/s makes some QPs infeasible)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "footsteps/scenario_planning.h"
#include "ismpc/ismpc_controller.h"
#include "scenario/scenario.h"
#include "sim/run.h"
#include "sim/simulation.h"
#include "solvers/registry.h"

using namespace steplab;

namespace {

struct Outcome {
  sim::SimulationResult result;
  double max_zmp_speed_mps = 0;
};

Outcome Run(const scenario::Scenario& sc, const walk::FootstepPlan& nominal,
            const std::string& solver, bool constrained, double v_max) {
  ismpc::IsmpcSettings s;
  s.solver = solver;
  s.formulation = ismpc::Formulation::kSparse;
  s.sampling_s = sc.timing.control_period_s;
  ismpc::IsmpcController controller(s, sc.robot, nominal, solvers::MakeSolver(solver));
  if (constrained) {
    model::Problem& p = controller.qp().problem();
    const ismpc::IsmpcBlocks& b = controller.qp().blocks();
    const int C = s.control_samples();
    model::SparseMatrix I(2 * C, 2 * C);
    I.setIdentity();
    // The term is the user's: keep the reference (its address is stable).
    model::LinearConstraint* limit = &p.AddLinearConstraint(
        "zmp_velocity_limit", {b.zmp_velocity_x, b.zmp_velocity_y}, I,
        Eigen::VectorXd::Constant(2 * C, -2 * v_max), Eigen::VectorXd::Constant(2 * C, 2 * v_max));
    const double t0 = nominal.steps[0].t_impact_s;
    controller.SetTickHook([v_max, t0, limit](const ismpc::IsmpcController& c, model::Problem&) {
      const double v = c.state().t_s < t0 + 1.0 ? 2 * v_max : v_max;
      limit->mutable_lower().setConstant(-v);  // in place: no allocation
      limit->mutable_upper().setConstant(v);
    });
  }
  sim::SimulationConfig config;
  config.robot = sc.robot;
  config.plant = scenario::PlantMode::kPhysical;
  config.control_period_s = sc.timing.control_period_s;
  config.ticks = sc.timing.ticks();
  config.pushes = sim::ResolvePushes(sc, nominal);
  config.verdict = sc.verdict;
  Outcome o;
  o.result = sim::Simulate(config, nominal, controller);
  const sim::SimulationLog& log = o.result.log;
  const int first = static_cast<int>(std::lround(1.0 / config.control_period_s));
  for (int k = first; k + 1 < log.rows(); ++k) {
    const Eigen::Vector2d z0(log.value(k, sim::SimulationLog::kZmpX),
                             log.value(k, sim::SimulationLog::kZmpY));
    const Eigen::Vector2d z1(log.value(k + 1, sim::SimulationLog::kZmpX),
                             log.value(k + 1, sim::SimulationLog::kZmpY));
    o.max_zmp_speed_mps = std::max(o.max_zmp_speed_mps,
                                   ((z1 - z0) / config.control_period_s).lpNorm<Eigen::Infinity>());
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const double v_max = argc > 1 ? std::atof(argv[1]) : 1.5;
  const std::string solver = argc > 2 ? argv[2] : "sparse";
  if (!(v_max > 0)) {
    std::fprintf(stderr, "ismpc_custom_constraint: V_MAX_MPS must be > 0\n");
    return 2;
  }
  try {
    const scenario::Scenario sc = scenario::LoadScenario(
        std::string(STEPLAB_SOURCE_DIR) + "/examples/scenarios/seed_push_sagittal.yaml");
    const walk::FootstepPlan nominal = footsteps::PlanScenario(sc).plan;
    std::printf("seed_push_sagittal, physical plant, solver %s; v_max = %.2f m/s\n",
                solver.c_str(), v_max);
    for (const bool constrained : {false, true}) {
      const Outcome o = Run(sc, nominal, solver, constrained, v_max);
      std::printf("%-15s max |zmp velocity| after 1 s %.3f m/s, qp fails %d, %s\n",
                  constrained ? "with the limit" : "plain IS-MPC", o.max_zmp_speed_mps,
                  o.result.qp_failures, o.result.verdict.detail.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ismpc_custom_constraint: %s\n", e.what());
    return 2;
  }
  return 0;
}
