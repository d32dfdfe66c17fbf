// Downstream use of IS-MPC's extension API against the installed headers:
// for each formulation, a lateral CoM-velocity bound over the horizon
// (formulation-independent quantities, ismpc/quantity.h) and a 1 cm ZMP
// margin (IsmpcController::RestrictZmpRegion), with the `auto` solver, in
// closed loop on the seed sagittal push (physical plant). Checks that the
// walk does not fall and that the logged lateral CoM velocity stays within
// the bound outside the push and the second after it.
//
//   ismpc_user_constraints PATH/TO/seed_push_sagittal.yaml
//
// Returns 0 on success, 1 on a failed check, 2 on bad input. The bound,
// 0.2 m/s, is above the 0.171 m/s peak measured with the margin (plain
// IS-MPC: 0.149 m/s): the run checks that the two work together in every
// formulation, not a binding limit (examples/ismpc_custom_constraint has one).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <steplab/footsteps/scenario_planning.h>
#include <steplab/ismpc/ismpc_controller.h>
#include <steplab/scenario/scenario.h>
#include <steplab/sim/run.h>
#include <steplab/sim/simulation.h>
#include <steplab/solvers/registry.h>

using namespace steplab;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: ismpc_user_constraints SCENARIO.yaml\n");
    return 2;
  }
  constexpr double kBoundMps = 0.2, kMarginM = 0.01;
  scenario::Scenario sc;
  walk::FootstepPlan nominal;
  try {
    sc = scenario::LoadScenario(argv[1]);
    nominal = footsteps::PlanScenario(sc).plan;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ismpc_user_constraints: %s\n", e.what());
    return 2;
  }
  int failed = 0;
  for (const ismpc::Formulation f : {ismpc::Formulation::kCondensed, ismpc::Formulation::kSparse,
                                     ismpc::Formulation::kOffset}) {
    try {
      ismpc::IsmpcSettings s;
      s.solver = "auto";
      s.formulation = f;
      s.sampling_s = sc.timing.control_period_s;
      ismpc::IsmpcController controller(s, sc.robot, nominal, solvers::MakeSolver("auto"));
      std::vector<ismpc::Row> rows;
      for (int i = 10; i <= s.control_samples(); i += 10)
        rows.emplace_back(ismpc::ComVelocityAt(i, ismpc::Axis::kY));
      const int R = static_cast<int>(rows.size());
      ismpc::Parameter& v = controller.AddParameter("v_com", kBoundMps);
      controller.AddLinearConstraint("com_velocity_limit", rows,
                                     ismpc::Bound::Scaled(v, -Eigen::VectorXd::Ones(R)),
                                     ismpc::Bound::Scaled(v, Eigen::VectorXd::Ones(R)));
      controller.RestrictZmpRegion(kMarginM, kMarginM);
      sim::SimulationConfig config = sim::MakeSimulationConfig(sc, nominal);
      config.plant = scenario::PlantMode::kPhysical;
      const sim::SimulationResult r = sim::Simulate(config, nominal, controller);
      double peak = 0;
      for (int k = 0; k < r.log.rows(); ++k) {
        const double t = r.log.value(k, sim::SimulationLog::kT);
        bool near_push = false;
        for (const lip::TimedPush& p : r.pushes)
          near_push = near_push || (t >= p.t_begin_s && t <= p.t_end_s + 1.0);
        if (!near_push)
          peak = std::max(peak, std::abs(r.log.value(k, sim::SimulationLog::kComdotY)));
      }
      const bool ok = !r.verdict.fell && peak <= kBoundMps;
      std::printf("%s: %s, max |com velocity y| %.3f m/s (bound %.3f), %d failed QPs: %s\n",
                  ismpc::ToString(f), r.verdict.fell ? "fell" : "recovered", peak, kBoundMps,
                  r.qp_failures, ok ? "ok" : "FAILED");
      failed += ok ? 0 : 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "ismpc_user_constraints (%s): %s\n", ismpc::ToString(f), e.what());
      ++failed;
    }
  }
  return failed == 0 ? 0 : 1;
}
