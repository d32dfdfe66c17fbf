// Plans the seed walk (examples/scenarios/seed_nominal.yaml: 9 steps after the
// two initial feet along +x, Table 3's footsteps 1..10; formulations.md §4) and a turning
// walk (goal off the x axis) with the greedy search and both timing
// optimizers, printing each plan as a table and the three costs.
//
//   ./plan_walks            (from the build tree: examples/plan_walks/plan_walks)
#include <cstdio>
#include <exception>
#include <string>

#include "footsteps/planner.h"
#include "walk/robot.h"

namespace {

using steplab::footsteps::FootstepPlanner;
using steplab::footsteps::PlanResult;
using steplab::footsteps::TimingMethod;
using steplab::footsteps::WalkRequest;

void PrintPlan(const PlanResult& r) {
  std::printf("  %-5s %-4s %9s %9s %9s %9s %9s\n", "index", "foot", "x [m]", "y [m]", "theta",
              "t_imp [s]", "dt [s]");
  for (int j = 0; j < r.plan.size(); ++j) {
    const auto& s = r.plan.steps[j];
    const double dt = j >= 2 ? s.t_impact_s - r.plan.steps[j - 1].t_impact_s : 0.0;
    std::printf("  %-5d %-4c %9.4f %9.4f %9.4f %9.3f %9.3f\n", j, steplab::walk::FootLetter(s.foot),
                s.position.x(), s.position.y(), s.yaw_rad, s.t_impact_s, dt);
  }
}

void PlanWalk(const char* title, const WalkRequest& walk, FootstepPlanner* planner) {
  std::printf("== %s: goal (%.2f, %.2f), %d steps\n", title, walk.goal.x(), walk.goal.y(),
              walk.num_steps);
  const PlanResult greedy = planner->Plan(walk, TimingMethod::kGreedy);
  std::printf("greedy plan (reached goal: %s, %.4f s):\n", greedy.reached_goal ? "yes" : "no",
              greedy.solve_time_s);
  PrintPlan(greedy);
  for (TimingMethod m : {TimingMethod::kCeres, TimingMethod::kIpopt}) {
    try {
      const PlanResult opt = planner->Plan(walk, m);
      std::printf("%s plan:\n", steplab::footsteps::ToString(m));
      PrintPlan(opt);
      std::printf(
          "  %-6s cost %.6f  greedy %.6f  improvement %.3f %%  violation %.2e  "
          "%d iterations  %.3f s  [%s]\n",
          steplab::footsteps::ToString(m), opt.cost, opt.greedy_cost,
          100.0 * (opt.greedy_cost - opt.cost) / opt.greedy_cost, opt.violation.Largest(),
          opt.iterations, opt.solve_time_s, opt.status.c_str());
    } catch (const std::exception& e) {
      std::printf("%s: %s\n", steplab::footsteps::ToString(m), e.what());
    }
  }
  std::printf("  greedy cost %.6f, violation %.2e\n\n", greedy.cost, greedy.violation.Largest());
}

}  // namespace

int main() {
  try {
    const steplab::walk::RobotParams robot = steplab::walk::RobotPreset("hrp4_seed");
    FootstepPlanner planner(steplab::footsteps::DefaultPlannerSettings(robot));
    WalkRequest seed;
    seed.goal = {2.0, 0.0};
    seed.num_steps = 9;
    PlanWalk("seed walk", seed, &planner);
    WalkRequest turn;
    turn.goal = {1.5, 0.8};
    PlanWalk("turning walk", turn, &planner);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "plan_walks: %s\n", e.what());
    return 1;
  }
  return 0;
}
