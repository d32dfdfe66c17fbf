// IS-MPC does not depend on where the walk starts (docs/ismpc.md, "The frame
// of each tick's QP"): the seed's sagittal push (physical plant) with the
// whole walk moved rigidly, up to ±5 km in x and y and turned by several
// yaws, gives the same verdict, the same footsteps (expressed back in the
// origin run's frame, within 1e-9 m), the same CoM path, the same QP
// iteration counts on every tick, and every tick solved ("solved", never
// solved_inaccurate / iteration_limit), for each formulation with the
// solver `auto` picks for it, with swing_reach off; with the defaults
// (offset, swing_reach on) the same verdict and every tick solved, the
// footsteps within 1 mm (the swing reach amplifies rounding, see below). The moved nominal plan is the origin's moved
// rigidly (the footstep planner's own invariance is not what is tested).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <string>

#include "closed_loop_support.h"

namespace steplab::ismpc {
namespace {

using testing::RunIsmpcOnPlan;
using testing::SeedScenario;

constexpr double kPi = 3.14159265358979323846;

// World = R(yaw) · origin-run coordinates + (x, y).
struct Move {
  double x_m, y_m, yaw_rad;
  Eigen::Vector2d Apply(const Eigen::Vector2d& p) const {
    return Eigen::Rotation2Dd(yaw_rad) * p + Eigen::Vector2d(x_m, y_m);
  }
  Eigen::Vector2d Back(const Eigen::Vector2d& p) const {
    return Eigen::Rotation2Dd(-yaw_rad) * (p - Eigen::Vector2d(x_m, y_m));
  }
  Eigen::Vector2d BackVector(const Eigen::Vector2d& v) const {
    return Eigen::Rotation2Dd(-yaw_rad) * v;
  }
};

double WrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

IsmpcSettings SettingsFor(Formulation f) {
  IsmpcSettings s;  // the defaults (anticipative tail, swing_reach, timing adaptation)
  s.formulation = f;
  s.solver = "auto";  // dense (condensed), sparse (sparse), pdas (offset)
  return s;
}

testing::ClosedLoop RunMoved(Formulation f, bool swing_reach, const Move& move) {
  scenario::Scenario sc = SeedScenario("seed_push_sagittal");
  walk::FootstepPlan nominal = footsteps::PlanScenario(sc).plan;
  for (walk::Footstep& s : nominal.steps) {
    s.position = move.Apply(s.position);
    s.yaw_rad += move.yaw_rad;
  }
  for (lip::Push& p : sc.pushes) p.force_n = Eigen::Rotation2Dd(move.yaw_rad) * p.force_n;
  IsmpcSettings settings = SettingsFor(f);
  settings.swing_reach = swing_reach;
  return RunIsmpcOnPlan(sc, settings, scenario::PlantMode::kPhysical, 0, nominal);
}

// The origin run of each formulation and swing_reach, once.
const testing::ClosedLoop& OriginRun(Formulation f, bool swing_reach) {
  static std::map<std::pair<Formulation, bool>, testing::ClosedLoop> runs;
  auto it = runs.find({f, swing_reach});
  if (it == runs.end()) it = runs.emplace(std::make_pair(f, swing_reach), RunMoved(f, swing_reach, {0, 0, 0})).first;
  return it->second;
}

int Column(const sim::SimulationLog& log, const std::string& name) {
  const auto& c = log.controller_columns();
  const auto it = std::find(c.begin(), c.end(), name);
  EXPECT_NE(it, c.end()) << name;
  return sim::SimulationLog::kNumColumns + static_cast<int>(it - c.begin());
}

struct Case {
  Formulation formulation;
  bool swing_reach;
  Move move;
};

class FrameInvariance : public ::testing::TestWithParam<Case> {};

TEST_P(FrameInvariance, SameVerdictFootstepsAndIterations) {
  const Case& c = GetParam();
  const testing::ClosedLoop& origin = OriginRun(c.formulation, c.swing_reach);
  const testing::ClosedLoop moved = RunMoved(c.formulation, c.swing_reach, c.move);
  // Without swing_reach every datum of the tick is the origin run's up to
  // rounding: 1e-9 m. With it, the earliest touch-down the swing foot allows
  // (walk::TimeToRest of the measured swing foot, which brakes along its
  // stopping curve v² = 2A·d) turns rounding of 1e-16 m into ~1e-9 s, and
  // the later ticks carry that on: up to ~6e-5 m measured (docs/ismpc.md);
  // there the bound is the footstep tolerance of the closed-loop tests, 1 mm.
  const double tolerance_m = c.swing_reach ? 1e-3 : 1e-9;
  // The sparse formulation's interior-point solver stops at a tolerance: on
  // a few ticks rounding moves its stopping test by one iteration (measured:
  // 2-3 of 800 ticks), which moves its solution, and the CoM path, by less
  // than that tolerance (measured: <= 8e-9 m; bound: the closed-loop tests'
  // 1e-6 m). The active-set solvers (dense, pdas) end on the same active set.
  const bool interior_point = c.formulation == Formulation::kSparse;
  const sim::SimulationResult &a = origin.result, &b = moved.result;

  // The verdict, criterion by criterion.
  EXPECT_TRUE(a.verdict.recovered) << a.verdict.detail;
  EXPECT_EQ(a.verdict.recovered, b.verdict.recovered) << b.verdict.detail;
  EXPECT_EQ(a.verdict.fell, b.verdict.fell);
  EXPECT_EQ(a.verdict.capture, b.verdict.capture);
  EXPECT_EQ(a.verdict.vrp_feasible, b.verdict.vrp_feasible) << b.verdict.vrp_feasible_reason;
  EXPECT_EQ(a.verdict.reachable, b.verdict.reachable) << b.verdict.reachable_reason;
  EXPECT_EQ(a.verdict.recovered_strict, b.verdict.recovered_strict);
  ASSERT_EQ(a.ticks, b.ticks);
  EXPECT_EQ(b.qp_failures, 0);
  EXPECT_EQ(b.fallback_ticks, 0);

  // The executed footsteps, back in the origin run's frame.
  ASSERT_EQ(a.executed.size(), b.executed.size());
  double footstep_error = 0, yaw_error = 0, time_error = 0;
  for (int j = 0; j < a.executed.size(); ++j) {
    const walk::Footstep &fa = a.executed.steps[j], &fb = b.executed.steps[j];
    footstep_error = std::max(footstep_error, (c.move.Back(fb.position) - fa.position).norm());
    yaw_error = std::max(yaw_error, std::abs(WrapAngle(fb.yaw_rad - c.move.yaw_rad - fa.yaw_rad)));
    time_error = std::max(time_error, std::abs(fb.t_impact_s - fa.t_impact_s));
  }
  EXPECT_LE(footstep_error, tolerance_m);
  EXPECT_LE(yaw_error, 1e-9);
  EXPECT_LE(time_error, c.swing_reach ? 1e-3 : 1e-9);
  // The run really adapted the footsteps (the comparison is not of the nominal plan).
  double adapted = 0;
  for (int j = 0; j < a.executed.size(); ++j) {
    adapted = std::max(adapted, (a.executed.steps[j].position - origin.nominal.steps[j].position).norm());
  }
  EXPECT_GT(adapted, 1e-3);

  // The CoM path and the QP iterations, tick by tick; every tick solved.
  const int iterations = Column(a.log, "qp_iterations");
  double com_error = 0;
  int iteration_mismatches = 0, unsolved = 0;
  for (int k = 0; k < a.log.rows(); ++k) {
    const Eigen::Vector2d ca(a.log.value(k, sim::SimulationLog::kComX),
                             a.log.value(k, sim::SimulationLog::kComY));
    const Eigen::Vector2d cb(b.log.value(k, sim::SimulationLog::kComX),
                             b.log.value(k, sim::SimulationLog::kComY));
    com_error = std::max(com_error, (c.move.Back(cb) - ca).norm());
    if (a.log.value(k, iterations) != b.log.value(k, iterations)) ++iteration_mismatches;
    for (const sim::SimulationLog* log : {&a.log, &b.log}) {
      if (std::strcmp(log->solver_status(k), "solved") != 0) ++unsolved;
    }
  }
  EXPECT_LE(com_error, interior_point ? std::max(tolerance_m, 1e-6) : tolerance_m);
  if (interior_point) {
    EXPECT_LE(iteration_mismatches, a.log.rows() / 100);
  } else if (!c.swing_reach) {
    EXPECT_EQ(iteration_mismatches, 0);
  }
  EXPECT_EQ(unsolved, 0);
  std::printf("footsteps %.3g m, CoM %.3g m, impacts %.3g s, %d ticks with other iteration counts\n",
              footstep_error, com_error, time_error, iteration_mismatches);
}

std::vector<Case> Cases() {
  const Move moves[] = {{0, 0, 0.7},          {0, 0, -2.5},        {0, 0, kPi},
                        {5000, 5000, 0},      {-5000, 5000, 0.7},  {5000, -5000, -2.5},
                        {-5000, -5000, kPi}};
  std::vector<Case> cases;
  for (Formulation f : {Formulation::kCondensed, Formulation::kSparse, Formulation::kOffset}) {
    for (const Move& m : moves) cases.push_back({f, false, m});
  }
  for (const Move& m : moves) cases.push_back({Formulation::kOffset, true, m});  // the defaults
  return cases;
}

std::string CaseName(const ::testing::TestParamInfo<Case>& info) {
  const Move& m = info.param.move;
  auto part = [](double v) {
    std::string s = std::to_string(static_cast<long>(std::lround(v * 10)));
    if (s[0] == '-') s[0] = 'm';
    return s;
  };
  return std::string(ToString(info.param.formulation)) +
         (info.param.swing_reach ? "_reach" : "") + "_x" + part(m.x_m / 10) + "_y" +
         part(m.y_m / 10) + "_yaw" + part(m.yaw_rad);
}

INSTANTIATE_TEST_SUITE_P(SeedPushMoved, FrameInvariance, ::testing::ValuesIn(Cases()), CaseName);

}  // namespace
}  // namespace steplab::ismpc
