// The IS-MPC QP against a hand-written small case (C = 3, one footstep), the
// condensed and sparse formulations against each other, the structure kept
// fixed across ticks.
#include <gtest/gtest.h>

#include <cmath>

#include "dense_qp.h"
#include "ismpc/horizon.h"
#include "ismpc/ismpc_problem.h"
#include "ismpc/stability_constraint.h"
#include "ismpc/truncated_tail.h"
#include "model/problem.h"
#include "small_case.h"
#include "solvers/registry.h"

namespace steplab::ismpc {
namespace {

using testing::kSmallDelta;
using testing::kSmallTk;

struct SmallSetup {
  walk::FootstepPlan plan = testing::SmallPlan();
  walk::FootstepPlan nominal = testing::SmallPlan();
  walk::RobotParams robot = walk::RobotPreset("hrp4_seed");
  HorizonLayout layout{3, 3, 1, kSmallDelta, 0.08, 0.08};
  StabilityConstraint stability{std::make_unique<TruncatedTail>(), 3, robot.eta(), kSmallDelta};
  Eigen::Vector2d zmp{0.01, -0.09};
  Eigen::Vector2d dcm{0.12, 0.0};

  IsmpcTick Tick() {
    layout.Update(plan, kSmallTk);
    TailContext ctx{&layout, &plan, robot.eta(), zmp};
    stability.Update(ctx, dcm);
    IsmpcTick t;
    t.layout = &layout;
    t.plan = &plan;
    t.nominal = &nominal;
    t.stability = &stability;
    t.zmp = zmp;
    return t;
  }
  IsmpcProblemConfig Config(Formulation f) const {
    IsmpcProblemConfig c;
    c.control_samples = 3;
    c.max_footsteps = 1;
    c.delta_s = kSmallDelta;
    c.beta = 10.0;
    c.formulation = f;
    c.robot = robot;
    return c;
  }
};

TEST(IsmpcHorizon, SmallCaseLayout) {
  SmallSetup s;
  s.layout.Update(s.plan, kSmallTk);
  EXPECT_EQ(s.layout.last_fixed(), 1);
  EXPECT_EQ(s.layout.first_adaptable(), 2);
  EXPECT_EQ(s.layout.num_adaptable(), 1);
  EXPECT_FALSE(s.layout.sample(0).double_support);
  const double lambdas[] = {0.0, 0.5, 1.0};
  for (int i = 1; i <= 3; ++i) {
    EXPECT_TRUE(s.layout.sample(i).double_support) << i;
    EXPECT_EQ(s.layout.sample(i).foot_a, 1);
    EXPECT_EQ(s.layout.sample(i).foot_b, 2);
    EXPECT_NEAR(s.layout.sample(i).weight_b, lambdas[i - 1], 1e-12) << i;
  }
}

TEST(IsmpcQp, CondensedMatchesHandWrittenSmallCase) {
  SmallSetup s;
  IsmpcProblem qp(s.Config(Formulation::kCondensed));
  qp.Update(s.Tick());
  const model::QpData& lowered = qp.problem().LowerToQp();
  // x = [ux0 ux1 ux2 uy0 uy1 uy2 fx fy].
  ASSERT_EQ(lowered.n(), 8);
  const double d = kSmallDelta, hx = 0.04, hy = 0.04;
  const double z0x = s.zmp.x(), z0y = s.zmp.y();
  const double p1x = 0.0, p1y = -0.1;  // stance foot 1 (data)
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(10, 8);
  Eigen::VectorXd l(10), u(10);
  // Sample 1: λ = 0, the box of foot 1: δ u0 ∈ ±h − (z0 − p1).
  A(0, 0) = d;
  A(1, 3) = d;
  l[0] = -hx - (z0x - p1x), u[0] = hx - (z0x - p1x);
  l[1] = -hy - (z0y - p1y), u[1] = hy - (z0y - p1y);
  // Sample 2: λ = 0.5, centre 0.5 p1 + 0.5 f.
  A(2, 0) = A(2, 1) = d;
  A(2, 6) = -0.5;
  A(3, 3) = A(3, 4) = d;
  A(3, 7) = -0.5;
  l[2] = -hx - (z0x - 0.5 * p1x), u[2] = hx - (z0x - 0.5 * p1x);
  l[3] = -hy - (z0y - 0.5 * p1y), u[3] = hy - (z0y - 0.5 * p1y);
  // Sample 3: λ = 1, the box of the footstep variable.
  A(4, 0) = A(4, 1) = A(4, 2) = d;
  A(4, 6) = -1.0;
  A(5, 3) = A(5, 4) = A(5, 5) = d;
  A(5, 7) = -1.0;
  l[4] = -hx - z0x, u[4] = hx - z0x;
  l[5] = -hy - z0y, u[5] = hy - z0y;
  // Kinematic: foot 2 (left) from foot 1 (right, yaw 0): f − p1 − (0, ℓ) ∈ ±d_a/2.
  A(6, 6) = 1.0;
  A(7, 7) = 1.0;
  l[6] = p1x - 0.25, u[6] = p1x + 0.25;
  l[7] = p1y + 0.2 - 0.025, u[7] = p1y + 0.2 + 0.025;
  // Stability (truncated): Σ e^{−iηδ} u_i = η/(1 − e^{−ηδ}) (x_u − x_z).
  const double eta = s.robot.eta(), a = std::exp(-eta * d), K = eta / (1 - a);
  for (int i = 0; i < 3; ++i) {
    A(8, i) = std::pow(a, i);
    A(9, 3 + i) = std::pow(a, i);
  }
  l[8] = u[8] = K * (s.dcm.x() - z0x);
  l[9] = u[9] = K * (s.dcm.y() - z0y);

  const Eigen::MatrixXd A_lowered = Eigen::MatrixXd(lowered.A).topRows(10);
  EXPECT_LT((A_lowered - A).lpNorm<Eigen::Infinity>(), 1e-12) << A_lowered;
  EXPECT_LT((lowered.l.head(10) - l).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_LT((lowered.u.head(10) - u).lpNorm<Eigen::Infinity>(), 1e-12);
  // Variable bounds: none (the footstep slot is in use).
  for (int i = 0; i < 8; ++i) {
    EXPECT_TRUE(model::IsInfiniteBound(lowered.l[10 + i]));
    EXPECT_TRUE(model::IsInfiniteBound(lowered.u[10 + i]));
  }
  // Cost: Σ u² + β ‖f − (0.2, 0.1)‖².
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(8, 8);
  P.diagonal() << 2, 2, 2, 2, 2, 2, 20, 20;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(8);
  q[6] = -2 * 10 * 0.2;
  q[7] = -2 * 10 * 0.1;
  EXPECT_LT((Eigen::MatrixXd(lowered.P) - P).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_LT((lowered.q - q).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_NEAR(lowered.r, 10 * (0.04 + 0.01), 1e-12);

  // Its minimiser satisfies the constraints and the KKT conditions.
  const testing::DenseQpResult sol = testing::SolveDenseQp(lowered);
  ASSERT_TRUE(sol.converged);
  EXPECT_LT(sol.primal_residual, 1e-9);
}

TEST(IsmpcQp, SparseAndCondensedHaveTheSameMinimiser) {
  for (const double dcm_x : {0.12, 0.03}) {  // the second shortens the step
    SmallSetup s;
    s.dcm.x() = dcm_x;
    IsmpcProblem condensed(s.Config(Formulation::kCondensed));
    IsmpcProblem sparse(s.Config(Formulation::kSparse));
    const IsmpcTick tick = s.Tick();
    condensed.Update(tick);
    sparse.Update(tick);
    const auto a = testing::SolveDenseQp(condensed.problem().LowerToQp());
    const auto b = testing::SolveDenseQp(sparse.problem().LowerToQp());
    ASSERT_TRUE(a.converged && b.converged);
    // Same u and footsteps (the sparse x has the ZMP samples after them).
    EXPECT_LT((a.x - b.x.head(8)).lpNorm<Eigen::Infinity>(), 1e-7) << a.x.transpose() << "\n"
                                                                   << b.x.transpose();
    // The sparse ZMP samples are the integrated velocities.
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(b.x[8 + i], s.zmp.x() + kSmallDelta * a.x.head(i + 1).sum(), 1e-7);
    }
    if (dcm_x < 0.1) {
      EXPECT_LT(a.x[6], 0.2 - 1e-3);  // a DCM behind the plan shortens the step
    } else {
      EXPECT_NEAR(a.x[6], 0.2, 1e-7);  // on the plan: the footstep stays
    }
    // A real back-end finds the same minimiser.
    model::Solution sol;
    solvers::MakeSolver("ipopt", {{"tol", 1e-12}})->Solve(condensed.problem(), &sol);
    ASSERT_TRUE(model::IsSuccess(sol.status));
    EXPECT_LT((sol.x - a.x).lpNorm<Eigen::Infinity>(), 1e-6);
  }
}

TEST(IsmpcQp, StructureIsFixedAcrossTicks) {
  SmallSetup s;
  IsmpcProblem qp(s.Config(Formulation::kCondensed));
  qp.Update(s.Tick());
  const auto version = qp.problem().structure_version();
  const int nnz = static_cast<int>(qp.problem().LowerToQp().A.nonZeros());
  // A later tick: single support on foot 2, no footstep in the horizon.
  s.layout.Update(s.plan, 1.2);
  TailContext ctx{&s.layout, &s.plan, s.robot.eta(), s.zmp};
  s.stability.Update(ctx, s.dcm);
  IsmpcTick t;
  t.layout = &s.layout;
  t.plan = &s.plan;
  t.nominal = &s.nominal;
  t.stability = &s.stability;
  t.zmp = {0.2, 0.1};
  qp.Update(t);
  EXPECT_EQ(s.layout.num_adaptable(), 0);
  EXPECT_EQ(qp.problem().structure_version(), version);
  const model::QpData& lowered = qp.problem().LowerToQp();
  EXPECT_EQ(static_cast<int>(lowered.A.nonZeros()), nnz);
  // The unused slot is pinned at its candidate position (foot 3) by its bounds.
  EXPECT_EQ(lowered.l[lowered.m() - 2], 0.4);
  EXPECT_EQ(lowered.u[lowered.m() - 2], 0.4);
  EXPECT_EQ(lowered.l[lowered.m() - 1], -0.1);
}

// The formulation's terms are sealed (model::Problem::SealTerms): a user
// reaching for one by name to write it gets std::logic_error naming it and
// its owner; reading it through a const Problem works; a user's own term
// added afterwards stays writable.
TEST(IsmpcQp, TheFormulationsTermsAreSealed) {
  for (const Formulation f :
       {Formulation::kCondensed, Formulation::kSparse, Formulation::kOffset}) {
    IsmpcProblemConfig config;
    config.control_samples = 3;
    config.max_footsteps = 1;
    config.formulation = f;
    IsmpcProblem qp(config);
    model::Problem& p = qp.problem();
    for (int i = 0; i < p.num_linear_constraints(); ++i) {
      const std::string name = p.linear_constraint(i).name();
      try {
        p.linear_constraint(name);
        ADD_FAILURE() << name << " is writable (" << ToString(f) << ")";
      } catch (const std::logic_error& e) {
        EXPECT_NE(std::string(e.what()).find("IS-MPC formulation"), std::string::npos) << e.what();
      }
      EXPECT_EQ(static_cast<const model::Problem&>(p).linear_constraint(name).name(), name);
    }
    for (int i = 0; i < p.num_quadratic_costs(); ++i)
      EXPECT_THROW(p.quadratic_cost(p.quadratic_cost(i).name()), std::logic_error);
    model::SparseMatrix one(1, 1);
    one.insert(0, 0) = 1.0;
    model::LinearConstraint& mine =
        p.AddLinearConstraint("mine", {qp.blocks().footstep_x}, one, Eigen::VectorXd::Zero(1),
                              Eigen::VectorXd::Ones(1));
    EXPECT_EQ(&p.linear_constraint("mine"), &mine);
  }
}

}  // namespace
}  // namespace steplab::ismpc
