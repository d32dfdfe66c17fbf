// The closed loop allocates nothing per tick: the number of heap allocations
// of a run does not depend on how many ticks it has.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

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

long AllocationsOfARun(int ticks) {
  const walk::RobotParams robot = walk::RobotPreset("hrp4_seed");
  walk::FootstepPlan plan = testing::StandingPlan();
  testing::CapturePointController controller(plan, robot.eta(), 3.0, 0.08, 0.08);
  SimulationConfig config;
  config.robot = robot;
  config.plant = scenario::PlantMode::kPhysical;
  config.ticks = ticks;
  config.pushes = {{0.2, 0.3, {30.0, 10.0}}};
  const long before = g_allocations.load();
  const SimulationResult r = Simulate(config, plan, controller);
  const long after = g_allocations.load();
  EXPECT_EQ(r.ticks, ticks);
  return after - before;
}

TEST(Simulate, AllocationsDoNotGrowWithTicks) {
  const long short_run = AllocationsOfARun(100);
  const long long_run = AllocationsOfARun(1000);
  EXPECT_GT(short_run, 0);  // set-up allocates (the log)
  EXPECT_EQ(short_run, long_run);
}

}  // namespace
}  // namespace steplab::sim
