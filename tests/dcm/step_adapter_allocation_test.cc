// The step adapter's per-tick path allocates nothing with a native QP
// back-end, the swing reach's re-solves included (Ipopt allocates per solve).
#include <gtest/gtest.h>

#include <cmath>

#include "dcm/step_adapter.h"
#include "counting_malloc.h"
#include "solvers/registry.h"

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

}  // namespace
}  // namespace steplab::dcm
