// Each tail's stability constraint against its equivalent terminal-constraint
// form (formulations.md §2), on trajectories of the exact LIP: ZMP
// velocities meeting the constraint are simulated over the control horizon
// (and the tail beyond it).
#include <gtest/gtest.h>

#include <cmath>

#include "ismpc/anticipative_tail.h"
#include "lip/discretization.h"
#include "seed_tick.h"

namespace steplab::ismpc {
namespace {

using testing::SeedTick;

// State of one axis of the LIP: (x_c, ẋ_c, x_z).
struct Lip {
  Eigen::Vector3d s;
  double eta;
  double dcm() const { return s[0] + s[1] / eta; }
  double zmp() const { return s[2]; }
};

// The minimum-norm velocities satisfying Σ c_i u_i = rhs.
Eigen::VectorXd MeetStability(const StabilityConstraint& st, int axis) {
  const Eigen::VectorXd& c = st.coefficients();
  return c * (st.rhs()[axis] / c.squaredNorm());
}

Lip Simulate(Lip x, const Eigen::VectorXd& u, const lip::ZmpVelocityLip& d) {
  for (int i = 0; i < u.size(); ++i) x.s = d.A * x.s + d.B * u[i];
  return x;
}

class TailTerminalForm : public ::testing::TestWithParam<TailKind> {};

TEST_P(TailTerminalForm, MatchesTheSimulatedLip) {
  const TailKind kind = GetParam();
  SeedTick t(kind, 1.0, 2.0);
  const double eta = t.robot.eta();
  const auto d = lip::DiscretizeZmpVelocity(eta, t.delta);
  // Single support on a foot of the walk, ZMP off-centre, DCM ahead.
  const double t_k = 1.6;
  const Eigen::Vector2d foot = t.plan.steps[walk::PhaseAt(t.plan, t_k).stance].position;
  t.At(t_k, foot + Eigen::Vector2d(0.01, -0.005), foot + Eigen::Vector2d(0.06, 0.03));
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::VectorXd u = MeetStability(t.stability, axis);
    Lip x0{Eigen::Vector3d(t.dcm[axis] - 0.02, 0.0, t.zmp[axis]), eta};
    x0.s[1] = eta * (t.dcm[axis] - x0.s[0]);  // ẋ_c from x_u
    const Lip xC = Simulate(x0, u, d);
    // The generic form x_u^{k+C} − x_z^{k+C} = ρ e^{Cηδ} T_k ...
    EXPECT_NEAR(xC.dcm() - xC.zmp(), t.stability.TerminalOffset(u, axis), 1e-9);
    // ... and each tail's own.
    switch (kind) {
      case TailKind::kTruncated:  // x_u^{k+C} = x_z^{k+C}
        EXPECT_NEAR(xC.dcm(), xC.zmp(), 1e-9);
        break;
      case TailKind::kPeriodic:  // x_u^{k+C} − x_z^{k+C} = x_u^k − x_z^k
        EXPECT_NEAR(xC.dcm() - xC.zmp(), t.dcm[axis] - t.zmp[axis], 1e-9);
        break;
      case TailKind::kAnticipative: {
        // Following the conjectured ZMP (the path samples C+1..P) ends with
        // x_u^{k+P} = x_z^{k+P}: the truncated residual's terminal form.
        Eigen::VectorXd tail(t.P - t.C);
        double z = xC.zmp();
        for (int i = t.C; i < t.P; ++i) {
          const double next = SupportCentre(t.plan, t.layout.sample(i + 1))[axis];
          tail[i - t.C] = (next - z) / t.delta;
          z = next;
        }
        const Lip xP = Simulate(xC, tail, d);
        EXPECT_NEAR(xP.dcm(), xP.zmp(), 1e-8);
        EXPECT_NEAR(xP.zmp(), SupportCentre(t.plan, t.layout.sample(t.P))[axis], 1e-12);
        break;
      }
    }
  }
}

// Meeting the constraint bounds the CoM along the tail; missing it by a
// little makes it diverge.
TEST_P(TailTerminalForm, ConstraintBoundsTheCom) {
  const TailKind kind = GetParam();
  SeedTick t(kind, 1.0, 2.0);
  const double eta = t.robot.eta();
  const auto d = lip::DiscretizeZmpVelocity(eta, t.delta);
  const double t_k = 1.6;
  const Eigen::Vector2d foot = t.plan.steps[walk::PhaseAt(t.plan, t_k).stance].position;
  t.At(t_k, foot, foot + Eigen::Vector2d(0.05, 0.0));
  const int axis = 0;
  for (const double miss : {0.0, 1e-3}) {
    Eigen::VectorXd u = MeetStability(t.stability, axis);
    u[0] += miss;
    Lip x{Eigen::Vector3d(t.dcm[axis], 0.0, t.zmp[axis]), eta};
    x = Simulate(x, u, d);
    // 6 s of tail: truncated holds the ZMP, periodic repeats u, anticipative
    // follows the path to T_p and then holds.
    const int n = static_cast<int>(6.0 / t.delta);
    double z = x.zmp();
    for (int k = 0; k < n; ++k) {
      double v = 0.0;
      if (kind == TailKind::kPeriodic) {
        v = u[k % t.C];
      } else if (kind == TailKind::kAnticipative && t.C + k < t.P) {
        const double next = SupportCentre(t.plan, t.layout.sample(t.C + k + 1))[axis];
        v = (next - z) / t.delta;
      }
      z += v * t.delta;
      x.s = d.A * x.s + d.B * v;
    }
    const double offset = std::abs(x.s[0] - x.zmp());
    if (miss == 0.0) {
      EXPECT_LT(offset, 0.5) << ToString(kind);  // bounded
    } else {
      EXPECT_GT(offset, 10.0) << ToString(kind);  // diverged
    }
  }
}

INSTANTIATE_TEST_SUITE_P(IsmpcTails, TailTerminalForm,
                         ::testing::Values(TailKind::kTruncated, TailKind::kPeriodic,
                                           TailKind::kAnticipative),
                         [](const auto& info) { return std::string(ToString(info.param)); });

TEST(IsmpcTails, PeriodicClosedForm) {
  // Σ_{i<C} e^{−iηδ} u_i = (1 − e^{−Cηδ}) η/(1 − e^{−ηδ}) (x_u − x_z) for any u.
  SeedTick t(TailKind::kPeriodic, 0.8, 0.8);
  t.At(1.6, {0.5, -0.1}, {0.55, -0.08});
  const double a = std::exp(-t.robot.eta() * t.delta);
  const double K = t.robot.eta() / (1 - a), eC = std::pow(a, t.C);
  const Eigen::VectorXd u = MeetStability(t.stability, 0);
  double lhs = 0;
  for (int i = 0; i < t.C; ++i) lhs += std::pow(a, i) * u[i];
  EXPECT_NEAR(lhs, (1 - eC) * K * (t.dcm.x() - t.zmp.x()), 1e-9);
}

TEST(IsmpcTails, AnticipativeVanishesWhenStanding) {
  // Before the walk's first single support the tail path moves; once the walk
  // is over (final double support reached) it is constant: b = 0 when the ZMP
  // is at the path.
  SeedTick t(TailKind::kAnticipative, 1.0, 2.0);
  const double t_end = t.plan.steps.back().t_impact_s + 2.0;
  const walk::FootstepPlan& p = t.plan;
  const Eigen::Vector2d mid = 0.5 * (p.steps[p.size() - 1].position + p.steps[p.size() - 2].position);
  t.At(t_end, mid, mid);
  EXPECT_LT(t.stability.tail_sum().b.norm(), 1e-9);
  EXPECT_LT(t.stability.rhs().norm(), 1e-9);
}

}  // namespace
}  // namespace steplab::ismpc
