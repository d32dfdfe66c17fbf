// The offset formulation of the IS-MPC QP (ismpc_problem.h): the ZMP box as
// bounds of the offsets v, the same minimiser (u, f, objective) as the
// condensed and sparse formulations on ticks recorded along the closed-loop
// seed push run (single and double support), the same ticks rotated and
// with turning feet, pinned footsteps; the structure the sparse solvers
// see, and IsmpcProblem::ZmpVelocities.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "closed_loop_support.h"
#include "ismpc/horizon.h"
#include "ismpc/ismpc_problem.h"
#include "model/problem.h"
#include "seed_tick.h"
#include "sim/simulation.h"
#include "solvers/registry.h"

namespace steplab::ismpc {
namespace {

using testing::SeedTick;

constexpr Formulation kAll[] = {Formulation::kCondensed, Formulation::kSparse,
                                Formulation::kOffset};

// The plan rotated by psi about the origin (positions and yaws).
walk::FootstepPlan Rotated(walk::FootstepPlan plan, double psi) {
  const Eigen::Rotation2Dd R(psi);
  for (walk::Footstep& s : plan.steps) {
    s.position = R * s.position;
    s.yaw_rad += psi;
  }
  return plan;
}

// The plan with foot j's yaw changed by ±yaw (alternating): the box yaw
// changes across every double support.
walk::FootstepPlan Turning(walk::FootstepPlan plan, double yaw) {
  for (int j = 0; j < plan.size(); ++j) plan.steps[j].yaw_rad += (j % 2 == 0 ? yaw : -yaw);
  return plan;
}

// Sets the tick at t_k with the ZMP at the centre of the current box and
// the DCM dcm_offset from it (structure tests: no solve).
void At(SeedTick* t, double t_k, const Eigen::Vector2d& dcm_offset) {
  t->At(t_k, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  const Eigen::Vector2d zmp = SupportCentre(t->plan, t->layout.sample(0));
  t->At(t_k, zmp, zmp + dcm_offset);
}

// The data of an IS-MPC tick of the closed loop (C = 100, anticipative).
struct RecordedTick {
  walk::FootstepPlan plan;  // the controller's, adapted footsteps and timing
  double t_k = 0;
  Eigen::Vector2d zmp, dcm;
};

// Ticks of the seed sagittal push run (push during 2.3–2.9 s), recorded
// from the controller's tick hook.
const std::vector<RecordedTick>& RecordedTicks() {
  static const std::vector<RecordedTick> ticks = [] {
    const scenario::Scenario scenario = testing::SeedScenario("seed_push_sagittal");
    IsmpcSettings s;
    s.horizon_s = 1.0;
    s.solver = "sparse";
    const walk::FootstepPlan nominal = footsteps::PlanScenario(scenario).plan;
    IsmpcController controller(s, scenario.robot, nominal, solvers::MakeSolver(s.solver, {}));
    const std::vector<int> record = {0,   20,  45,  70,  100, 130, 160, 200,
                                     235, 245, 255, 265, 275, 290, 310};
    std::vector<RecordedTick> out;
    int tick = 0;
    controller.SetTickHook([&](const IsmpcController& c, model::Problem&) {
      if (std::find(record.begin(), record.end(), tick++) == record.end()) return;
      out.push_back({c.plan(), c.state().t_s, c.state().zmp, c.state().dcm});
    });
    sim::SimulationConfig config;
    config.robot = scenario.robot;
    config.plant = scenario.plant;
    config.control_period_s = scenario.timing.control_period_s;
    config.ticks = 320;
    config.pushes = sim::ResolvePushes(scenario, nominal);
    sim::Simulate(config, nominal, controller);
    return out;
  }();
  return ticks;
}

// A SeedTick at a recorded tick, its plan, ZMP and DCM rotated by psi about
// the origin and its feet's yaws changed by ±turn.
void Replay(const RecordedTick& r, double psi, double turn, SeedTick* t) {
  const Eigen::Rotation2Dd R(psi);
  t->plan = Turning(Rotated(r.plan, psi), turn);
  t->At(r.t_k, R * r.zmp, R * r.dcm);
}

struct Pins {
  Eigen::VectorXd fx, fy;
};

struct Minimiser {
  Eigen::VectorXd ux, uy, fx, fy;
  double objective = 0;   // ½xᵀPx + qᵀx + r of the lowered QP
  double max_offset = 0;  // max_i ‖R(θ_i)ᵀ(z_i − c_i)‖∞ / half extent (offset only)
};

double LoweredObjective(model::Problem& p, const Eigen::VectorXd& x) {
  const model::QpData& qp = p.LowerToQp();
  const Eigen::MatrixXd P = Eigen::MatrixXd(qp.P).selfadjointView<Eigen::Upper>();
  return 0.5 * x.dot(P * x) + qp.q.dot(x) + qp.r;
}

Minimiser Solve(const SeedTick& t, Formulation f, const Pins* pins = nullptr) {
  IsmpcProblem qp(t.Config(f));
  const IsmpcTick tick = t.Tick();
  qp.Update(tick);
  if (pins) {
    qp.problem().SetVariableBounds(qp.blocks().footstep_x, pins->fx, pins->fx);
    qp.problem().SetVariableBounds(qp.blocks().footstep_y, pins->fy, pins->fy);
  }
  qp.SetInitialGuess(tick, Eigen::VectorXd::Zero(t.C), Eigen::VectorXd::Zero(t.C));
  model::Solution sol;
  const auto solver = solvers::MakeSolver("ipopt", {{"tol", 1e-8}});
  const model::SolveStatus status = solver->Solve(qp.problem(), &sol);
  EXPECT_TRUE(model::IsSuccess(status))
      << ToString(f) << " " << model::ToString(status) << " " << sol.solver_status;
  Minimiser m;
  qp.ZmpVelocities(sol, tick, &m.ux, &m.uy);
  m.fx = model::BlockValue(qp.problem(), sol, "footstep_x");
  m.fy = model::BlockValue(qp.problem(), sol, "footstep_y");
  m.objective = LoweredObjective(qp.problem(), sol.x);
  if (f == Formulation::kOffset) {
    const Eigen::VectorXd vx = model::BlockValue(qp.problem(), sol, "zmp_offset_x");
    for (int k = 0; k < t.C; ++k) {
      m.max_offset =
          std::max(m.max_offset, std::abs(vx[k]) / t.layout.sample(k + 1).half_extent.x());
    }
  }
  return m;
}

// The objective from u and f alone: Σ‖u‖² + β‖f − p̂‖² over the slots (an
// unused slot's reference is the last footstep, as in IsmpcProblem).
double ObjectiveOf(const SeedTick& t, const Minimiser& m) {
  double j = m.ux.squaredNorm() + m.uy.squaredNorm();
  for (int s = 0; s < m.fx.size(); ++s) {
    const int step = std::min(t.layout.first_adaptable() + s, t.plan.size() - 1);
    const Eigen::Vector2d ref = t.plan.steps[step].position;
    j += IsmpcProblemConfig().beta * (Eigen::Vector2d(m.fx[s], m.fy[s]) - ref).squaredNorm();
  }
  return j;
}

void ExpectSameMinimiser(const SeedTick& t, const std::string& what, const Pins* pins = nullptr) {
  const Minimiser ref = Solve(t, Formulation::kCondensed, pins);
  for (Formulation f : {Formulation::kSparse, Formulation::kOffset}) {
    const Minimiser m = Solve(t, f, pins);
    // u [m/s] is O(0.1–1); Ipopt at tol 1e-8 agrees to ~1.5e-6.
    EXPECT_LT((m.ux - ref.ux).lpNorm<Eigen::Infinity>(), 1e-5) << what << " " << ToString(f);
    EXPECT_LT((m.uy - ref.uy).lpNorm<Eigen::Infinity>(), 1e-5) << what << " " << ToString(f);
    EXPECT_LT((m.fx - ref.fx).lpNorm<Eigen::Infinity>(), 1e-8) << what << " " << ToString(f);
    EXPECT_LT((m.fy - ref.fy).lpNorm<Eigen::Infinity>(), 1e-8) << what << " " << ToString(f);
    // Ipopt at tol 1e-8 leaves ~3e-7 relative in the objective (the exact
    // identity at a given point is checked in ZmpVelocitiesAndObjectiveAtAPoint).
    EXPECT_NEAR(m.objective, ref.objective, 2e-6 * (1 + std::abs(ref.objective)))
        << what << " " << ToString(f);
    // The objective is the effort of the u it returns plus the footstep term.
    EXPECT_NEAR(m.objective, ObjectiveOf(t, m), 1e-8 * (1 + std::abs(ref.objective)))
        << what << " " << ToString(f);
    if (f == Formulation::kOffset) {
      EXPECT_LE(m.max_offset, 1.0 + 1e-8) << what;  // the bounds hold
    }
  }
}

TEST(IsmpcOffset, SameMinimiserOnRecordedTicks) {
  const std::vector<RecordedTick>& ticks = RecordedTicks();
  ASSERT_EQ(ticks.size(), 15u);
  int double_support = 0, double_support_ahead = 0, active_box = 0;
  for (const RecordedTick& r : ticks) {
    SeedTick t(TailKind::kAnticipative, 1.0, 3.2);
    Replay(r, 0.0, 0.0, &t);
    double_support += t.layout.sample(0).double_support;
    double_support_ahead += !t.layout.sample(0).double_support && t.layout.sample(1).double_support;
    ExpectSameMinimiser(t, "t_k " + std::to_string(r.t_k));
    active_box += Solve(t, Formulation::kOffset).max_offset > 1.0 - 1e-6;
  }
  // The cases the test is meant to cover are there.
  EXPECT_GE(double_support, 2);
  EXPECT_GE(active_box, 2);
  (void)double_support_ahead;
}

TEST(IsmpcOffset, SameMinimiserOnRotatedAndTurningPlans) {
  const std::vector<RecordedTick>& ticks = RecordedTicks();
  // (Tick 1, in the initial double support, is infeasible with turned feet.)
  for (const int i : {1, 6, 9, 11, 12}) {
    for (const double turn : {0.0, 0.04}) {
      if (i == 1 && turn > 0) continue;
      SeedTick t(TailKind::kAnticipative, 1.0, 3.2);
      Replay(ticks[i], 0.6, turn, &t);
      double yaw_min = 1e9, yaw_max = -1e9;
      for (int k = 1; k <= t.C; ++k) {
        yaw_min = std::min(yaw_min, t.layout.sample(k).yaw_rad);
        yaw_max = std::max(yaw_max, t.layout.sample(k).yaw_rad);
      }
      EXPECT_GT(yaw_min, 0.5);  // rotated boxes
      if (turn > 0) {
        EXPECT_GT(yaw_max - yaw_min, 0.05) << i;  // and turning ones
      }
      ExpectSameMinimiser(
          t, "rotated, turn " + std::to_string(turn) + ", t_k " + std::to_string(ticks[i].t_k));
    }
  }
}

TEST(IsmpcOffset, SameMinimiserWithPinnedFootsteps) {
  const std::vector<RecordedTick>& ticks = RecordedTicks();
  for (const int i : {3, 9, 10}) {
    SeedTick t(TailKind::kAnticipative, 1.0, 3.2);
    Replay(ticks[i], 0.3, 0.02, &t);
    const int F = t.layout.max_adaptable();
    ASSERT_GE(t.layout.num_adaptable(), 1);
    Pins pins{Eigen::VectorXd(F), Eigen::VectorXd(F)};
    for (int s = 0; s < F; ++s) {
      const int j = std::min(t.layout.first_adaptable() + s, t.plan.size() - 1);
      pins.fx[s] = t.plan.steps[j].position.x() + 0.005;
      pins.fy[s] = t.plan.steps[j].position.y() - 0.002;
    }
    ExpectSameMinimiser(t, "pinned, t_k " + std::to_string(ticks[i].t_k), &pins);
    const Minimiser m = Solve(t, Formulation::kOffset, &pins);
    EXPECT_NEAR(m.fx[0], pins.fx[0], 1e-9);
    EXPECT_NEAR(m.fy[0], pins.fy[0], 1e-9);
  }
}

// Slot 0 limited by the swing foot's reach (step_reach.h): a box that cuts
// off where the paper's QP puts it (the bound is active at the minimiser),
// and one that collapses an axis to a point outside the kinematic box.
TEST(IsmpcOffset, SameMinimiserWithTheReachActive) {
  const std::vector<RecordedTick>& ticks = RecordedTicks();
  int checked = 0;
  for (const int i : {3, 9, 12}) {
    for (const bool collapse : {false, true}) {
      SeedTick t(TailKind::kAnticipative, 1.0, 3.2);
      Replay(ticks[i], 0.3, 0.0, &t);
      if (t.layout.num_adaptable() < 1) continue;
      const int j = t.layout.first_adaptable();
      const Eigen::Matrix2d Rt =
          Eigen::Rotation2Dd(t.plan.steps[j - 1].yaw_rad).toRotationMatrix().transpose();
      const Minimiser paper = Solve(t, Formulation::kCondensed);
      const Eigen::Vector2d at = Rt * Eigen::Vector2d(paper.fx[0], paper.fy[0]);
      t.reach.active = true;
      t.reach.step = j;
      t.reach.lo_m = at - Eigen::Vector2d(1.0, 1.0);
      t.reach.hi_m = at + Eigen::Vector2d(-0.004, 1.0);  // 4 mm short in x
      if (collapse) {  // y: a point 1 cm outside the kinematic box d_a,y
        const double y_out = at.y() + 0.5 * t.robot.d_ay_m + 0.01;
        t.reach.lo_m.y() = y_out;
        t.reach.hi_m.y() = y_out + 0.02;
      }
      ExpectSameMinimiser(t, std::string(collapse ? "collapsed" : "cut") + " reach, t_k " +
                                 std::to_string(ticks[i].t_k));
      const Minimiser m = Solve(t, Formulation::kOffset);
      const Eigen::Vector2d f0 = Rt * Eigen::Vector2d(m.fx[0], m.fy[0]);
      EXPECT_NEAR(f0.x(), t.reach.hi_m.x(), 1e-7) << i;  // the reach bound is active
      if (collapse) {
        EXPECT_NEAR(f0.y(), t.reach.lo_m.y(), 1e-9) << i;
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 4);
}

// The structure the sparse solvers see: only the kinematic and stability
// rows have more than one entry (the box is the variable bounds), P has no
// v_x,k–v_y,k entry, and neither changes from tick to tick.
TEST(IsmpcOffset, StructureIsBoundsPlusFewRowsAndFixed) {
  SeedTick t(TailKind::kAnticipative, 1.0, 3.2);
  t.plan = Turning(Rotated(t.plan, 0.3), 0.05);
  IsmpcProblem qp(t.Config(Formulation::kOffset));
  const int C = t.C, F = t.layout.max_adaptable(), n = 2 * C + 2 * F;
  At(&t, 0.05, {0.01, 0.0});
  qp.Update(t.Tick());
  EXPECT_EQ(qp.problem().type(), model::ProblemType::kQP);
  EXPECT_EQ(qp.blocks().zmp_velocity_x, -1);
  const auto version = qp.problem().structure_version();
  const model::QpData& lowered = qp.problem().LowerToQp();
  ASSERT_EQ(lowered.n(), n);
  ASSERT_EQ(lowered.m(), 2 * F + 2 + n);
  const int P_nnz = static_cast<int>(lowered.P.nonZeros());
  const int A_nnz = static_cast<int>(lowered.A.nonZeros());
  // Box bounds = the sample half extents.
  const int vx = qp.problem().block(qp.blocks().zmp_offset_x).offset;
  const int vy = qp.problem().block(qp.blocks().zmp_offset_y).offset;
  const int rows = 2 * F + 2;
  for (int k = 0; k < C; ++k) {
    EXPECT_EQ(lowered.u[rows + vx + k], t.layout.sample(k + 1).half_extent.x());
    EXPECT_EQ(lowered.l[rows + vy + k], -t.layout.sample(k + 1).half_extent.y());
  }
  const Eigen::MatrixXd P = Eigen::MatrixXd(lowered.P);
  for (int k = 0; k < C; ++k) EXPECT_EQ(P(vx + k, vy + k), 0.0);
  // Off-diagonal v entries only between consecutive samples.
  for (int i = 0; i < C; ++i) {
    for (int j = i + 2; j < C; ++j) EXPECT_EQ(P(vx + i, vx + j), 0.0);
  }
  // Later ticks (double support, single support, a footstep fewer).
  for (const double t_k : {t.plan.steps[3].t_impact_s, 2.0, t.plan.steps.back().t_impact_s}) {
    At(&t, t_k, {0.02, 0.01});
    qp.Update(t.Tick());
    EXPECT_EQ(qp.problem().structure_version(), version);
    const model::QpData& again = qp.problem().LowerToQp();
    EXPECT_EQ(static_cast<int>(again.P.nonZeros()), P_nnz);
    EXPECT_EQ(static_cast<int>(again.A.nonZeros()), A_nnz);
  }
}

// ZmpVelocities reads back the velocities of any formulation's point: here
// the initial guess built from given u (u → z → v for the offsets). At that
// point (the same u and f in all three) the objectives are equal and the
// stability rows have the same residual (offset: times δ).
TEST(IsmpcOffset, ZmpVelocitiesAndObjectiveAtAPoint) {
  SeedTick t(TailKind::kAnticipative, 1.0, 3.2);
  t.plan = Turning(Rotated(t.plan, 0.3), 0.05);
  At(&t, t.plan.steps[3].t_impact_s - 0.02, {0.02, 0.01});
  Eigen::VectorXd ux(t.C), uy(t.C);
  for (int i = 0; i < t.C; ++i) {
    ux[i] = 0.3 * std::sin(0.1 * i);
    uy[i] = -0.2 * std::cos(0.07 * i);
  }
  double objective = 0;
  Eigen::Vector2d stability_residual = Eigen::Vector2d::Zero();
  for (Formulation f : kAll) {
    IsmpcProblem qp(t.Config(f));
    const IsmpcTick tick = t.Tick();
    qp.Update(tick);
    qp.SetInitialGuess(tick, ux, uy);
    model::Solution sol;
    sol.x.resize(qp.problem().num_variables());
    qp.problem().NlpInitialPoint(sol.x.data());
    const double j = LoweredObjective(qp.problem(), sol.x);
    const model::QpData& lowered = qp.problem().LowerToQp();
    const int row = qp.problem().linear_row_offset("stability");
    const Eigen::VectorXd ax = lowered.A * sol.x;
    const double scale = f == Formulation::kOffset ? 1.0 / t.delta : 1.0;
    const Eigen::Vector2d res(scale * (ax[row] - lowered.l[row]),
                              scale * (ax[row + 1] - lowered.l[row + 1]));
    if (f == Formulation::kCondensed) {
      objective = j;
      stability_residual = res;
      EXPECT_GT(objective, 1.0);
      EXPECT_GT(res.norm(), 1e-3);  // u is not feasible: the residual means something
    } else {
      // Absolute: the footstep term's constant β‖p̂‖² ~ 1e8 rounds at 1.5e-8.
      EXPECT_NEAR(j, objective, 1e-7) << ToString(f);
      EXPECT_LT((res - stability_residual).norm(), 1e-9) << ToString(f);
    }
    Eigen::VectorXd rx, ry;
    qp.ZmpVelocities(sol, tick, &rx, &ry);
    ASSERT_EQ(rx.size(), t.C);
    EXPECT_LT((rx - ux).lpNorm<Eigen::Infinity>(), 1e-10) << ToString(f);
    EXPECT_LT((ry - uy).lpNorm<Eigen::Infinity>(), 1e-10) << ToString(f);
    // Sized outputs keep their storage.
    const double* data = rx.data();
    qp.ZmpVelocities(sol, tick, &rx, &ry);
    EXPECT_EQ(rx.data(), data);
    model::Solution wrong;
    wrong.x = Eigen::VectorXd::Zero(3);
    EXPECT_THROW(qp.ZmpVelocities(wrong, tick, &rx, &ry), std::invalid_argument);
  }
}

TEST(IsmpcOffset, OffsetBeforeUpdateIsAnError) {
  SeedTick t(TailKind::kAnticipative, 1.0, 3.2);
  At(&t, 0.5, {0.0, 0.0});
  IsmpcProblem qp(t.Config(Formulation::kOffset));
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(t.C);
  EXPECT_THROW(qp.SetInitialGuess(t.Tick(), u, u), std::logic_error);
}

}  // namespace
}  // namespace steplab::ismpc
