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

// The seed sagittal push in the physical plant (the plant's feet are the
// robot's). The controller restricts its ZMP by margin_m through
// RestrictZmpRegion, or (believes_smaller_feet) is told feet 2·margin_m
// smaller instead.
MarginRun RunWithMargin(double margin_m, Formulation formulation,
                        bool believes_smaller_feet = false) {
  const scenario::Scenario sc = SeedScenario("seed_push_sagittal");
  const walk::FootstepPlan nominal = footsteps::PlanScenario(sc).plan;
  IsmpcSettings s;
  s.solver = "auto";
  s.formulation = formulation;
  s.sampling_s = sc.timing.control_period_s;
  walk::RobotParams controller_robot = sc.robot;
  if (believes_smaller_feet) {
    controller_robot.d_zx_m -= 2 * margin_m;
    controller_robot.d_zy_m -= 2 * margin_m;
  }
  IsmpcController c(s, controller_robot, nominal, solvers::MakeSolver("auto"));
  if (margin_m > 0 && !believes_smaller_feet) c.RestrictZmpRegion(margin_m, margin_m);
  sim::SimulationConfig config = sim::MakeSimulationConfig(sc, nominal);
  config.plant = scenario::PlantMode::kPhysical;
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

// The margin reaches everything in the controller that the foot size
// does: a controller with the margin runs exactly as one told its feet are
// 2·margin smaller (same plant), footstep for footstep — with 1 cm both
// recover, with 2 cm both fall (measured: the issue's "smaller feet
// recovered" does not hold on this tree; d_z = 4 cm falls too).
TEST(IsmpcZmpMargin, IsTheSameAsAControllerToldItsFeetAreSmaller) {
  for (const double margin : {0.01, 0.02}) {
    const MarginRun restricted = RunWithMargin(margin, Formulation::kOffset);
    const MarginRun smaller = RunWithMargin(margin, Formulation::kOffset, true);
    EXPECT_EQ(restricted.result.verdict.fell, smaller.result.verdict.fell) << margin;
    EXPECT_EQ(restricted.failures, smaller.failures) << margin;
    EXPECT_EQ(restricted.timing_changes, smaller.timing_changes) << margin;
    EXPECT_EQ(restricted.box, smaller.box) << margin;
    const walk::FootstepPlan& a = restricted.result.executed;
    const walk::FootstepPlan& b = smaller.result.executed;
    ASSERT_EQ(a.size(), b.size()) << margin;
    for (int j = 0; j < a.size(); ++j) {
      EXPECT_NEAR((a.steps[j].position - b.steps[j].position).norm(), 0.0, 1e-9)
          << margin << " " << j;
      EXPECT_NEAR(a.steps[j].t_impact_s, b.steps[j].t_impact_s, 1e-9) << margin << " " << j;
    }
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
