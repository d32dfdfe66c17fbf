// The closed loop allocates nothing per tick: the number of heap allocations
// of a run does not depend on how many ticks it has.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <utility>

#include "capture_point_controller.h"
#include "sim/simulation.h"
#include "walk/robot.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace steplab::sim {
namespace {

// The verdict's reasons are strings made once after the loop: both runs of a
// comparison are left undecided (settling longer than the runs) so that
// they say the same.
constexpr double kUndecided_s = 100.0;

long AllocationsOfARun(int ticks) {
  const walk::RobotParams robot = walk::RobotPreset("hrp4_seed");
  walk::FootstepPlan plan = testing::StandingPlan();
  testing::CapturePointController controller(plan, robot.eta(), 3.0, 0.08, 0.08);
  SimulationConfig config;
  config.robot = robot;
  config.plant = scenario::PlantMode::kPhysical;
  config.ticks = ticks;
  config.pushes = {{0.2, 0.3, {30.0, 10.0}}};
  config.verdict.settle_time_s = kUndecided_s;
  const long before = g_allocations.load();
  const SimulationResult r = Simulate(config, plan, controller);
  const long after = g_allocations.load();
  EXPECT_EQ(r.ticks, ticks);
  return after - before;
}

// Stepping in place, 0.5 s per step for 12 s: the swing foot lifts off and
// lands every step.
walk::FootstepPlan SteppingInPlace() {
  walk::FootstepPlan plan = testing::StandingPlan();
  for (int j = 2; j < 26; ++j) {
    walk::Footstep s = plan.steps[j - 2];
    s.t_impact_s = 0.5 * (j - 1);
    plan.steps.push_back(s);
  }
  return plan;
}

std::pair<long, int> AllocationsOfAWalk(int ticks) {
  walk::RobotParams robot = walk::RobotPreset("hrp4_seed");
  robot.com_height_m = 10.0;  // a slow pendulum: the crude test law does not fall
  const walk::FootstepPlan plan = SteppingInPlace();
  testing::CapturePointController controller(plan, robot.eta(), 3.0, 0.08, 0.08);
  SimulationConfig config;
  config.robot = robot;
  config.plant = scenario::PlantMode::kPhysical;
  config.ticks = ticks;
  config.verdict.settle_time_s = kUndecided_s;
  const long before = g_allocations.load();
  const SimulationResult r = Simulate(config, plan, controller);
  const long after = g_allocations.load();
  EXPECT_EQ(r.ticks, ticks);
  return {after - before, static_cast<int>(r.landings.size())};
}

TEST(Simulate, LandingsAllocateNothingEither) {
  const auto [short_run, short_landings] = AllocationsOfAWalk(150);
  const auto [long_run, long_landings] = AllocationsOfAWalk(1000);
  EXPECT_GE(short_landings, 1);
  EXPECT_GE(long_landings, short_landings + 10);
  EXPECT_EQ(short_run, long_run);
}

TEST(Simulate, AllocationsDoNotGrowWithTicks) {
  const long short_run = AllocationsOfARun(100);
  const long long_run = AllocationsOfARun(1000);
  EXPECT_GT(short_run, 0);  // set-up allocates (the log)
  EXPECT_EQ(short_run, long_run);
}

}  // namespace
}  // namespace steplab::sim
