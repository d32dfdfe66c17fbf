// The step adapter's per-tick path allocates nothing with a native QP
// back-end, the swing reach's re-solves included (Ipopt allocates per solve),
// nor does the DCM controller's tick with a tick hook updating a user term.
#include <gtest/gtest.h>

#include <cmath>

#include "dcm/dcm_controller.h"
#include "dcm/step_adapter.h"
#include "counting_malloc.h"
#include "min_step_width.h"
#include "solvers/registry.h"
#include "test_plans.h"
#include "walk/robot.h"

namespace steplab::dcm {
namespace {

TEST(StepAdapterAllocation, SolvesWithTheSwingReachAllocateNothing) {
  constexpr double kOmega = 3.6165;
  StepAdapter adapter(kOmega, {}, solvers::MakeSolver("dense", {}));
  StepAdapterInput in;
  in.stance.position = {0.5, 0.1};
  in.stance.t_impact_s = 1.0;
  in.end_of_ss_zmp = in.current_vrp = in.stance.position;
  in.next_step_nominal = {0.67, -0.1};
  in.dcm_eos_nominal = {0.6, 0.02};
  in.next_impact_nominal_s = 1.58;
  in.swing_measured = true;
  in.swing_position = {0.2, -0.1};  // far behind the target
  in.swing_velocity = {-1.0, 0.3};  // and moving away: the reach re-solves
  auto tick = [&](int i) {
    in.t_s = 1.15 + 0.001 * i;
    in.dcm = in.stance.position + Eigen::Vector2d(0.12, -0.01);
    return adapter.Solve(in).solves;
  };
  tick(0);  // first solve: the back-end's workspace
  const long before = test_support::AllocationCount();
  ASSERT_GT(before, 0);  // the counter counts (building the problem allocates)
  int solves = 0;
  for (int i = 1; i <= 100; ++i) solves += tick(i);
  EXPECT_EQ(test_support::AllocationCount() - before, 0);
  EXPECT_GT(solves, 100);  // the reach did re-solve
}

// Ticks of the controller in single support with a DCM error that makes the
// adapter replan, and a user's minimum step width whose bounds the tick hook
// sets (min_step_width.h): no allocation (shift policy: the planner, which
// allocates, is an event of its own).
TEST(StepAdapterAllocation, ControllerTicksWithATickHookAllocateNothing) {
  const walk::RobotParams robot = walk::RobotPreset("hrp4_seed");
  const walk::FootstepPlan plan = testing::StraightPlan(8);
  DcmSettings settings;
  settings.later_steps = LaterSteps::kShift;
  DcmController controller(robot, plan, settings, solvers::MakeSolver("dense", {}), {}, 0.01);
  model::LinearConstraint* width = testing::AddMinStepWidth(&controller, 0.19);
  std::vector<double> log(controller.LogColumns().size());
  sim::PlantState state;
  sim::ControlCommand command;
  int ticks = 0;
  auto run = [&](double t0, double t1) {
    for (double t = t0; t < t1; t += 0.01, ++ticks) {
      state.t_s = t;
      // Pushed sideways towards the stance foot: the adapter narrows the step.
      state.dcm = controller.reference().Evaluate(t).xi + Eigen::Vector2d(0.02, 0.03);
      controller.Step(state, &command, log.data());
    }
  };
  run(plan.steps[3].t_impact_s, plan.steps[4].t_impact_s);  // warm-up: workspaces, first replan
  const int replans_before = controller.stats().replans;
  const int solves_before = controller.stats().adapter_solves;
  const long before = test_support::AllocationCount();
  run(plan.steps[4].t_impact_s, plan.steps[6].t_impact_s);
  EXPECT_EQ(test_support::AllocationCount() - before, 0);
  EXPECT_GT(controller.stats().adapter_solves - solves_before, 40);
  EXPECT_GT(controller.stats().replans, replans_before);  // replanning was on the path
  EXPECT_EQ(controller.stats().adapter_failures, 0);
  EXPECT_TRUE(std::isfinite(width->lower()(0)) || std::isfinite(width->upper()(0)));
}

}  // namespace
}  // namespace steplab::dcm
