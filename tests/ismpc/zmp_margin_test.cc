// A ZMP margin given through IsmpcController::RestrictZmpRegion reaches the
// QP's boxes, the feasibility region and the step timing adaptation, and
// the seed sagittal push recovers with a 1 cm one (closed loop, physical
// plant): the margin is the ZMP restriction IS-MPC's stability theory covers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <cstdio>

#include "closed_loop_support.h"

namespace steplab::ismpc {
namespace {

using testing::SeedScenario;

int Column(const sim::SimulationLog& log, const std::string& name) {
  const auto& c = log.controller_columns();
  const auto it = std::find(c.begin(), c.end(), name);
  EXPECT_NE(it, c.end()) << name;
  return sim::SimulationLog::kNumColumns + static_cast<int>(it - c.begin());
}

struct MarginRun {
  sim::SimulationResult result;
  Eigen::Vector2d box, timing_box;
  double first_region_width_x = 0, first_region_width_y = 0;
  int failures = 0, timing_changes = 0;
};

MarginRun RunWithMargin(double margin_m, Formulation formulation) {
  const scenario::Scenario sc = SeedScenario("seed_push_sagittal");
  const walk::FootstepPlan nominal = footsteps::PlanScenario(sc).plan;
  IsmpcSettings s;
  s.solver = "auto";
  s.formulation = formulation;
  s.sampling_s = sc.timing.control_period_s;
  IsmpcController c(s, sc.robot, nominal, solvers::MakeSolver("auto"));
  if (margin_m > 0) c.RestrictZmpRegion(margin_m, margin_m);
  sim::SimulationConfig config;
  config.robot = sc.robot;
  config.plant = scenario::PlantMode::kPhysical;
  config.control_period_s = sc.timing.control_period_s;
  config.ticks = sc.timing.ticks();
  config.pushes = sim::ResolvePushes(sc, nominal);
  config.verdict = sc.verdict;
  MarginRun out;
  out.result = sim::Simulate(config, nominal, c);
  out.box = c.zmp_box();
  out.timing_box = {c.timing_settings().d_zx_m, c.timing_settings().d_zy_m};
  const sim::SimulationLog& log = out.result.log;
  const int min_x = Column(log, "xu_min_x"), max_x = Column(log, "xu_max_x");
  const int min_y = Column(log, "xu_min_y"), max_y = Column(log, "xu_max_y");
  out.first_region_width_x = log.value(0, max_x) - log.value(0, min_x);
  out.first_region_width_y = log.value(0, max_y) - log.value(0, min_y);
  out.failures = out.result.qp_failures;
  out.timing_changes = c.num_timing_changes();
  return out;
}

TEST(IsmpcZmpMargin, ReachesTheRegionAndTheTimingAndOneCentimetreRecovers) {
  const scenario::Scenario sc = SeedScenario("seed_push_sagittal");
  const MarginRun plain = RunWithMargin(0.0, Formulation::kOffset);
  ASSERT_FALSE(plain.result.verdict.fell);
  for (const double margin : {0.01, 0.02}) {
    const MarginRun r = RunWithMargin(margin, Formulation::kOffset);
    std::printf("margin %.3f m: %s, %d failed QPs, %d timing changes, first region %.4f x %.4f m "
                "(plain %.4f x %.4f)\n",
                margin, r.result.verdict.fell ? "fell" : "recovered", r.failures,
                r.timing_changes, r.first_region_width_x, r.first_region_width_y,
                plain.first_region_width_x, plain.first_region_width_y);
    // Measured: 1 cm recovers with no failed QP (the 1 cm through a
    // hook constraint: 42 infeasible QPs); 2 cm falls (108 failed QPs, at
    // 4.04 s) on this push: the narrower box leaves too little room, with
    // the theory's region and timing aware of it. Only the 1 cm run is
    // asserted to recover.
    if (margin < 0.015) {
      EXPECT_FALSE(r.result.verdict.fell) << margin << ": " << r.result.verdict.detail;
      EXPECT_EQ(r.failures, 0) << margin;
    }
    // The box of the QP and of the timing adaptation is the foot minus the margins.
    EXPECT_NEAR(r.box.x(), sc.robot.d_zx_m - 2 * margin, 1e-12);
    EXPECT_NEAR(r.box.y(), sc.robot.d_zy_m - 2 * margin, 1e-12);
    EXPECT_EQ(r.timing_box, r.box);
    // The region of the first tick (same state as the plain run) is narrower.
    EXPECT_LT(r.first_region_width_x, plain.first_region_width_x - 1e-4) << margin;
    EXPECT_LT(r.first_region_width_y, plain.first_region_width_y - 1e-4) << margin;
  }
}

TEST(IsmpcZmpMargin, BadMarginsAreRefused) {
  const scenario::Scenario sc = SeedScenario("seed_push_sagittal");
  IsmpcSettings s;
  s.solver = "sparse";
  IsmpcController c(s, sc.robot, footsteps::PlanScenario(sc).plan, solvers::MakeSolver("sparse"));
  EXPECT_THROW(c.RestrictZmpRegion(-0.01, 0), std::invalid_argument);
  EXPECT_THROW(c.RestrictZmpRegion(0, 0.5 * sc.robot.d_zy_m), std::invalid_argument);
  EXPECT_THROW(c.RestrictZmpRegion(std::nan(""), 0), std::invalid_argument);
}

}  // namespace
}  // namespace steplab::ismpc
