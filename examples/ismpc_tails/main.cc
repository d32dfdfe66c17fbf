// The tails of IS-MPC differ where [IS-MPC §VII] says they do: with a short
// control horizon (T_c = 0.5 s) and no step timing adaptation, the
// truncated tail (the robot must be able to stop at t_k + T_c) loses
// feasibility during the nominal seed walk, while the anticipative tail
// (candidate footsteps up to T_p = 1 s) keeps it at every tick.
//
//   ismpc_tails [SOLVER] [SCENARIO.yaml]      (default: sparse, seed_nominal)
#include <cstdio>
#include <string>

#include "footsteps/scenario_planning.h"
#include "ismpc/ismpc_controller.h"
#include "scenario/scenario.h"
#include "sim/run.h"
#include "sim/simulation.h"
#include "solvers/registry.h"

using namespace steplab;

int main(int argc, char** argv) {
  const std::string solver = argc > 1 ? argv[1] : "sparse";
  const std::string file = argc > 2 ? argv[2]
                                    : std::string(STEPLAB_SOURCE_DIR) +
                                          "/examples/scenarios/seed_nominal.yaml";
  try {
    scenario::Scenario sc = scenario::LoadScenario(file);
    sc.plant = scenario::PlantMode::kPhysical;
    const walk::FootstepPlan nominal = footsteps::PlanScenario(sc).plan;
    std::printf("%s, T_c = 0.5 s, T_p = 1.0 s, timing adaptation off, solver %s\n\n",
                file.c_str(), solver.c_str());
    std::printf("%-13s %10s %13s %10s %11s  %s\n", "tail", "qp_fails", "region_exits",
                "fallbacks", "max_viol_m", "verdict");
    for (const ismpc::TailKind tail : {ismpc::TailKind::kTruncated, ismpc::TailKind::kPeriodic,
                                       ismpc::TailKind::kAnticipative}) {
      ismpc::IsmpcSettings s;
      s.tail = tail;
      s.horizon_s = 0.5;
      s.preview_s = 1.0;
      s.timing_adaptation = false;
      s.solver = solver;
      s.formulation = ismpc::Formulation::kSparse;
      s.sampling_s = sc.timing.control_period_s;
      ismpc::IsmpcController controller(s, sc.robot, nominal, solvers::MakeSolver(solver));
      const sim::SimulationConfig config = sim::MakeSimulationConfig(sc, nominal);
      const sim::SimulationResult r = sim::Simulate(config, nominal, controller);
      std::printf("%-13s %10d %13d %10d %11.2e  %s\n", ismpc::ToString(tail), r.qp_failures,
                  controller.num_region_exits(), r.fallback_ticks, r.max_zmp_violation_m,
                  r.verdict.detail.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ismpc_tails: %s\n", e.what());
    return 2;
  }
  return 0;
}
