// The feasibility region [IS-MPC Prop. 4] and step timing adaptation
// [TIMING]: the width for fixed footsteps, the region against the QP's
// actual feasibility, and the closed-form shortening.
#include <gtest/gtest.h>

#include <cmath>

#include "ismpc/step_timing_adaptation.h"
#include "seed_tick.h"
#include "solvers/registry.h"

namespace steplab::ismpc {
namespace {

using testing::SeedTick;
using testing::TimingSettings;

// A tick in single support on a foot of the seed walk (no double support on
// data feet in the horizon), ZMP at the foot centre.
void SingleSupportTick(SeedTick* t, double t_k, const Eigen::Vector2d& dcm_offset) {
  ASSERT_FALSE(walk::PhaseAt(t->plan, t_k).double_support) << t_k;
  const Eigen::Vector2d foot = t->plan.steps[walk::PhaseAt(t->plan, t_k).stance].position;
  t->At(t_k, foot, foot + dcm_offset);
}

TEST(IsmpcFeasibility, AnticipativeWidthForFixedFootsteps) {
  const double eta = walk::RobotPreset("hrp4_seed").eta();
  for (const double horizon : {0.5, 1.0, 1.6}) {
    SeedTick t(TailKind::kAnticipative, horizon, 3.2);
    SingleSupportTick(&t, 1.3, {0.02, 0.0});
    const Eigen::Vector2d w = t.Region().width();
    // d_z (1 − e^{−ηT_c}) times the sampling factor (1 − e^{−ηδ})/(ηδ).
    const double kappa = (1 - std::exp(-eta * t.delta)) / (eta * t.delta);
    EXPECT_NEAR(w.x(), 0.08 * (1 - std::exp(-eta * horizon)) * kappa, 1e-12) << horizon;
    EXPECT_NEAR(w.y(), 0.08 * (1 - std::exp(-eta * horizon)) * kappa, 1e-12) << horizon;
    // Independent of the state.
    SingleSupportTick(&t, 1.3, {-0.05, 0.04});
    EXPECT_NEAR(t.Region().width().x(), w.x(), 1e-12);
  }
}

TEST(IsmpcFeasibility, WidthTendsToThePapersAsDeltaShrinks) {
  const double eta = walk::RobotPreset("hrp4_seed").eta();
  SeedTick t(TailKind::kAnticipative, 1.0, 1.5, 0.001);
  SingleSupportTick(&t, 1.3, {0.02, 0.0});
  const double paper = 0.08 * (1 - std::exp(-eta * 1.0));
  EXPECT_NEAR(t.Region().width().x() / paper, 1.0, 2e-3);
}

TEST(IsmpcFeasibility, TruncatedAndPeriodicRegionsAreWider) {
  SeedTick a(TailKind::kAnticipative, 0.5, 1.0);
  SeedTick tr(TailKind::kTruncated, 0.5, 0.5);
  SeedTick pe(TailKind::kPeriodic, 0.5, 0.5);
  for (SeedTick* t : {&a, &tr, &pe}) SingleSupportTick(t, 1.3, {0.02, 0.0});
  EXPECT_GT(tr.Region().width().x(), a.Region().width().x() + 0.005);
  EXPECT_GT(pe.Region().width().x(), tr.Region().width().x());
}

// With the footsteps pinned, the QP is feasible just inside the region and
// infeasible just outside it (native sparse solver and Ipopt agree).
TEST(IsmpcFeasibility, RegionIsTheQpFeasibleSet) {
  for (const char* solver_name : {"sparse", "ipopt"}) {
    for (const TailKind kind : {TailKind::kAnticipative, TailKind::kTruncated}) {
      SeedTick t(kind, 0.5, 1.0);
      IsmpcProblemConfig config;
      config.control_samples = t.C;
      config.max_footsteps = t.layout.max_adaptable();
      config.formulation = Formulation::kSparse;
      config.robot = t.robot;
      IsmpcProblem qp(config);
      auto solver = solvers::MakeSolver(solver_name, {});
      SingleSupportTick(&t, 1.3, {0.02, 0.0});
      const FeasibilityRegion region = t.Region();
      for (const double dx : {-0.002, 0.002, 0.02}) {  // inside, outside, far outside
        for (int side = 0; side < 2; ++side) {
          Eigen::Vector2d dcm(side == 0 ? region.max.x() + dx : region.min.x() - dx,
                              0.5 * (region.min.y() + region.max.y()));
          t.At(1.3, t.zmp, dcm);
          qp.Update(t.Tick());
          // Pin the footstep slots at the plan's positions.
          const int F = config.max_footsteps;
          Eigen::VectorXd fx(F), fy(F);
          for (int s = 0; s < F; ++s) {
            const int j = std::min(t.layout.first_adaptable() + s, t.plan.size() - 1);
            fx[s] = t.plan.steps[j].position.x();
            fy[s] = t.plan.steps[j].position.y();
          }
          qp.problem().SetVariableBounds(qp.blocks().footstep_x, fx, fx);
          qp.problem().SetVariableBounds(qp.blocks().footstep_y, fy, fy);
          model::Solution sol;
          const model::SolveStatus status = solver->Solve(qp.problem(), &sol);
          if (dx < 0) {
            EXPECT_TRUE(model::IsSuccess(status))
                << solver_name << " " << ToString(kind) << " " << model::ToString(status);
          } else {
            EXPECT_FALSE(model::IsSuccess(status))
                << solver_name << " " << ToString(kind) << " dx " << dx;
          }
        }
      }
    }
  }
}

TEST(IsmpcTiming, NoChangeInsideTheRegion) {
  SeedTick t(TailKind::kAnticipative, 1.6, 3.2);
  SingleSupportTick(&t, 1.3, {0.0, 0.0});
  const FeasibilityRegion r = t.Region();
  const Eigen::Vector2d inside = 0.5 * (r.min + r.max);
  t.At(1.3, t.zmp, inside);
  const TimingDecision d = DecideStepTiming(TimingSettings(t), t.plan, 1.3, inside, t.Region());
  EXPECT_FALSE(d.triggered);
  EXPECT_FALSE(d.change);
}

TEST(IsmpcTiming, ShorterStepRestoresFeasibilityAfterAForwardPush) {
  SeedTick t(TailKind::kAnticipative, 1.6, 3.2);
  const double t_k = 1.3;  // single support on foot j, the impact of j + 1 ahead
  SingleSupportTick(&t, t_k, {0.0, 0.0});
  const walk::SupportPhase phase = walk::PhaseAt(t.plan, t_k);
  ASSERT_FALSE(phase.double_support);
  const int j = phase.stance;
  const FeasibilityRegion before = t.Region();
  Eigen::Vector2d xu(before.max.x() + 0.01, 0.5 * (before.min.y() + before.max.y()));
  t.At(t_k, t.zmp, xu);
  const TimingDecision d = DecideStepTiming(TimingSettings(t), t.plan, t_k, xu, t.Region());
  ASSERT_TRUE(d.triggered);
  ASSERT_TRUE(d.change);
  EXPECT_EQ(d.step, j + 1);
  EXPECT_LT(d.shift_s, -0.01);
  const double old_impact = t.plan.steps[j + 1].t_impact_s;
  const double later = t.plan.steps[j + 2].t_impact_s;
  ApplyStepTiming(d, &t.plan);
  EXPECT_NEAR(t.plan.steps[j + 1].t_impact_s, old_impact + d.shift_s, 1e-12);
  EXPECT_NEAR(t.plan.steps[j + 2].t_impact_s, later + d.shift_s, 1e-12);
  EXPECT_GE(t.plan.steps[j + 1].t_impact_s - t.plan.steps[j].t_impact_s,
            t.robot.t_min_s - 1e-12);
  // The region with the new timing contains x_u (up to the model's neglect of
  // the double-support ramp: 2 mm).
  t.At(t_k, t.zmp, xu);
  const FeasibilityRegion after = t.Region();
  EXPECT_GT(after.max.x(), before.max.x() + 0.005);
  EXPECT_GT(after.max.x(), xu.x() - 0.002);
}

TEST(IsmpcTiming, ClippedAtTheShortestStep) {
  SeedTick t(TailKind::kAnticipative, 1.6, 3.2);
  const double t_k = 1.3;
  SingleSupportTick(&t, t_k, {0.0, 0.0});
  const FeasibilityRegion r = t.Region();
  const Eigen::Vector2d xu(r.max.x() + 0.5, 0.5 * (r.min.y() + r.max.y()));  // hopeless
  t.At(t_k, t.zmp, xu);
  const TimingDecision d = DecideStepTiming(TimingSettings(t), t.plan, t_k, xu, t.Region());
  ASSERT_TRUE(d.change);
  EXPECT_TRUE(d.clipped);
  // T_min, or the earliest the double support can start (the next sample).
  const int j = walk::PhaseAt(t.plan, t_k).stance;
  const double t_j = t.plan.steps[j].t_impact_s, f = t.plan.double_support_fraction;
  const double earliest = std::max(t_j + t.robot.t_min_s, (t_k + t.delta - f * t_j) / (1 - f));
  EXPECT_NEAR(d.new_impact_s, earliest, 1e-12);
}

}  // namespace
}  // namespace steplab::ismpc
