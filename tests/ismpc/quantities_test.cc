// Formulation-independent quantities (quantities.h) and user constraints
// over them (user_constraint.h): in every formulation, each expression
// evaluated at the QP's solution equals the quantity recomputed
// independently (the ZMP integrated from the solution's ZMP velocities, the
// CoM state from the exact LIP of lip/discretization.h, the DCM from it),
// and a bound over them holds at the solution while it binds.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "ismpc/ismpc_problem.h"
#include "ismpc/quantity.h"
#include "lip/discretization.h"
#include "model/problem.h"
#include "seed_tick.h"
#include "solvers/registry.h"

namespace steplab::ismpc {
namespace {

using testing::SeedTick;

constexpr Formulation kAll[] = {Formulation::kCondensed, Formulation::kSparse,
                                Formulation::kOffset};

// The quantities at samples 0..C of a solution, recomputed from its ZMP
// velocities (per axis).
struct Trajectory {
  Eigen::MatrixXd zmp, com, com_velocity;  // 2 × (C + 1)
  Eigen::VectorXd ux, uy;
};

Trajectory Integrate(const IsmpcProblem& qp, const model::Solution& sol, const IsmpcTick& tick,
                     double eta) {
  const int C = qp.config().control_samples;
  Trajectory t;
  qp.ZmpVelocities(sol, tick, &t.ux, &t.uy);
  const lip::ZmpVelocityLip lip = lip::DiscretizeZmpVelocity(eta, qp.config().delta_s);
  t.zmp.resize(2, C + 1);
  t.com.resize(2, C + 1);
  t.com_velocity.resize(2, C + 1);
  for (int a = 0; a < 2; ++a) {
    Eigen::Vector3d s(tick.com[a], tick.com_velocity[a], tick.zmp[a]);
    const Eigen::VectorXd& u = a == 0 ? t.ux : t.uy;
    for (int i = 0; i <= C; ++i) {
      t.com(a, i) = s[0];
      t.com_velocity(a, i) = s[1];
      t.zmp(a, i) = s[2];
      if (i < C) s = lip.A * s + lip.B * u[i];
    }
  }
  return t;
}

struct Case {
  SeedTick t{TailKind::kAnticipative, 1.0, 3.2};
  // The ZMP at the centre of the current box, the DCM ahead of it; a CoM
  // state with that DCM (ċ = η(ξ − c)).
  IsmpcTick Tick(double t_k) {
    t.At(t_k, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
    const Eigen::Vector2d zmp = SupportCentre(t.plan, t.layout.sample(0));
    const Eigen::Vector2d dcm = zmp + Eigen::Vector2d(0.03, 0.01);
    t.At(t_k, zmp, dcm);
    IsmpcTick tick = t.Tick();
    tick.com = zmp + Eigen::Vector2d(0.01, -0.005);
    tick.com_velocity = t.robot.eta() * (dcm - tick.com);
    return tick;
  }
};

TEST(IsmpcQuantities, EqualTheIndependentlyIntegratedTrajectoryInEveryFormulation) {
  for (const Formulation f : kAll) {
    Case c;
    const int C = c.t.C;
    IsmpcProblem qp(c.t.Config(f));
    const double eta = c.t.robot.eta();
    const std::vector<int> samples = {0, 1, 2, 37, C / 2, C - 1, C};
    std::vector<std::pair<Quantity, const AffineExpression*>> exprs;
    for (const Axis a : {Axis::kX, Axis::kY}) {
      for (const int i : samples) {
        for (const Quantity q : {ZmpAt(i, a), ComAt(i, a), ComVelocityAt(i, a), DcmAt(i, a)})
          exprs.emplace_back(q, &qp.Expression(q));
        if (i < C) exprs.emplace_back(ZmpVelocityAt(i, a), &qp.Expression(ZmpVelocityAt(i, a)));
      }
      for (int s = 0; s < c.t.layout.max_adaptable(); ++s)
        exprs.emplace_back(Footstep(s, a), &qp.Expression(Footstep(s, a)));
    }
    EXPECT_EQ(&qp.Expression(ComAt(37, Axis::kX)), &qp.Expression(ComAt(37, Axis::kX)));
    auto solver = solvers::MakeSolver("sparse", {});
    // Ticks of the walk (those of tests where the ZMP at the box centre is
    // feasible); which slot's box a sample is in,
    // and the offsets' coefficients, change between them.
    for (const double t_k : {0.1, 0.35, 0.5, 1.1, 1.6}) {
      const IsmpcTick tick = c.Tick(t_k);
      qp.Update(tick);
      model::Solution sol;
      ASSERT_EQ(solver->Solve(qp.problem(), &sol), model::SolveStatus::kSolved)
          << ToString(f) << " t " << t_k;
      const Trajectory tr = Integrate(qp, sol, tick, eta);
      const model::Problem& p = qp.problem();
      for (const auto& [q, e] : exprs) {
        const int a = static_cast<int>(q.axis), i = q.index;
        double expected = 0;
        switch (q.kind) {
          case Quantity::Kind::kZmp: expected = tr.zmp(a, i); break;
          case Quantity::Kind::kZmpVelocity: expected = (a == 0 ? tr.ux : tr.uy)[i]; break;
          case Quantity::Kind::kCom: expected = tr.com(a, i); break;
          case Quantity::Kind::kComVelocity: expected = tr.com_velocity(a, i); break;
          case Quantity::Kind::kDcm: expected = tr.com(a, i) + tr.com_velocity(a, i) / eta; break;
          case Quantity::Kind::kFootstep:
            expected = sol.x[p.block(a == 0 ? qp.blocks().footstep_x : qp.blocks().footstep_y)
                                 .offset + i];
            break;
        }
        EXPECT_NEAR(e->Evaluate(sol.x), expected, 1e-9)
            << ToString(f) << " t " << t_k << " " << ToString(q.kind) << " i " << i << " axis "
            << a;
      }
    }
  }
}

// The offset formulation's expressions have per-tick coefficients, over a
// pattern covering every footstep slot of the axis.
TEST(IsmpcQuantities, OffsetPatternsCoverEverySlot) {
  Case c;
  IsmpcProblem qp(c.t.Config(Formulation::kOffset));
  const AffineExpression& z = qp.Expression(ZmpAt(10, Axis::kX));
  EXPECT_EQ(z.size(), 2 + c.t.layout.max_adaptable());  // v_x, v_y of the sample, all f_x
  IsmpcProblem condensed(c.t.Config(Formulation::kCondensed));
  EXPECT_EQ(condensed.Expression(ZmpAt(10, Axis::kX)).size(), 10);  // u_0..u_9
  EXPECT_EQ(condensed.Expression(ComAt(0, Axis::kX)).size(), 0);    // measured
  EXPECT_THROW(qp.Expression(ZmpVelocityAt(c.t.C, Axis::kX)), std::invalid_argument);
  EXPECT_THROW(qp.Expression(ComAt(c.t.C + 1, Axis::kY)), std::invalid_argument);
  EXPECT_THROW(qp.Expression(Footstep(-1, Axis::kY)), std::invalid_argument);
}

// A CoM-velocity bound given as a parameter: binding at the solution in
// every formulation, the solution within it (to the solver's tolerance),
// the same minimiser across formulations, and a new parameter value read
// by the next Update without any hook.
TEST(IsmpcUserConstraint, ACoMVelocityBoundHoldsAndBindsInEveryFormulation) {
  std::vector<double> objectives;
  for (const Formulation f : kAll) {
    Case c;
    const int C = c.t.C;
    IsmpcProblem qp(c.t.Config(f));
    auto solver = solvers::MakeSolver("sparse", {});
    const IsmpcTick tick = c.Tick(1.1);
    qp.Update(tick);
    model::Solution free;
    ASSERT_EQ(solver->Solve(qp.problem(), &free), model::SolveStatus::kSolved);
    const Trajectory tr = Integrate(qp, free, tick, c.t.robot.eta());
    double peak = 0;
    std::vector<Row> rows;
    for (int i = 5; i <= C; i += 5) {
      rows.emplace_back(ComVelocityAt(i, Axis::kX));
      peak = std::max(peak, std::abs(tr.com_velocity(0, i)));
    }
    const int R = static_cast<int>(rows.size());
    ASSERT_GT(peak, 0.05);
    Parameter& v = qp.AddParameter("v_max", peak);
    UserConstraint& limit =
        qp.AddLinearConstraint("com_velocity_limit", rows, Bound::Scaled(v, -Eigen::VectorXd::Ones(R)),
                               Bound::Scaled(v, Eigen::VectorXd::Ones(R)));
    for (const double fraction : {0.97, 0.9}) {
      v.Set(fraction * peak);
      qp.Update(tick);
      model::Solution sol;
      ASSERT_EQ(solver->Solve(qp.problem(), &sol), model::SolveStatus::kSolved) << ToString(f);
      const Trajectory bounded = Integrate(qp, sol, tick, c.t.robot.eta());
      double worst = 0;
      for (int r = 0; r < R; ++r) {
        const double value = bounded.com_velocity(0, 5 * (r + 1));
        EXPECT_NEAR(limit.RowValue(r, sol.x), value, 1e-9);
        EXPECT_LE(std::abs(value), fraction * peak + 1e-7) << ToString(f) << " row " << r;
        worst = std::max(worst, std::abs(value));
      }
      EXPECT_NEAR(worst, fraction * peak, 1e-6) << ToString(f);  // it binds
      if (fraction == 0.9) objectives.push_back(sol.objective);
    }
  }
  ASSERT_EQ(objectives.size(), 3u);
  EXPECT_NEAR(objectives[1], objectives[0], 1e-6 * std::abs(objectives[0]));
  EXPECT_NEAR(objectives[2], objectives[0], 1e-6 * std::abs(objectives[0]));
}

TEST(IsmpcUserConstraint, BadConstraintsAreRefusedWithAReason) {
  Case c;
  IsmpcProblem qp(c.t.Config(Formulation::kOffset));
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(1);
  try {
    qp.AddLinearConstraint("zmp_margin", {ZmpAt(3, Axis::kX)}, Bound::Fixed(-one),
                           Bound::Fixed(one));
    ADD_FAILURE() << "a ZMP row was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("RestrictZmpRegion"), std::string::npos) << e.what();
  }
  UserConstraintOptions outside;
  outside.outside_stability_theory = true;
  EXPECT_NO_THROW(qp.AddLinearConstraint("zmp_declared", {ZmpAt(3, Axis::kX)},
                                         Bound::Fixed(-one), Bound::Fixed(one), outside));
  EXPECT_THROW(qp.AddLinearConstraint("now", {ComAt(0, Axis::kX)}, Bound::Fixed(-one),
                                      Bound::Fixed(one)),
               std::invalid_argument);  // no variable enters
  EXPECT_THROW(qp.AddLinearConstraint("sizes", {ComAt(3, Axis::kX)},
                                      Bound::Fixed(Eigen::VectorXd::Ones(2)), Bound::Fixed(one)),
               std::invalid_argument);
  EXPECT_THROW(qp.AddParameter("p", std::nan("")), std::invalid_argument);
  qp.AddParameter("p", 1.0);
  EXPECT_THROW(qp.AddParameter("p", 2.0), std::invalid_argument);
  // The lowered term is the constraint's: sealed.
  EXPECT_THROW(qp.problem().linear_constraint("zmp_declared"), std::logic_error);
}

}  // namespace
}  // namespace steplab::ismpc
