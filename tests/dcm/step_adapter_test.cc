#include "dcm/step_adapter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "model/qp_data.h"
#include "solvers/registry.h"
#include "walk/swing_reach.h"

namespace steplab::dcm {
namespace {

constexpr double kOmega = 3.6165;  // sqrt(9.81 / 0.75)

std::unique_ptr<model::Solver> Ipopt() {
  return solvers::MakeSolver("ipopt", {{"tol", 1e-12}, {"print_level", 0}});
}

// The DCM ODE ξ̇ = ω(ξ − r(t)) with the exponential ZMP of seed Eqs. 12–13,
// r(t) = A e^{−ωt} + B from r(0) = r1 to r(T) = r2, integrated with RK4.
Eigen::Vector2d SimulateDcm(const Eigen::Vector2d& xi0, const Eigen::Vector2d& r1,
                            const Eigen::Vector2d& r2, double T) {
  const double sigma = std::exp(kOmega * T);
  const Eigen::Vector2d A = (r2 - r1) * sigma / (1.0 - sigma);
  const Eigen::Vector2d B = (r1 - r2 * sigma) / (1.0 - sigma);
  auto rate = [&](double t, const Eigen::Vector2d& xi) -> Eigen::Vector2d {
    return kOmega * (xi - (A * std::exp(-kOmega * t) + B));
  };
  const int n = 20000;
  const double h = T / n;
  Eigen::Vector2d xi = xi0;
  for (int i = 0; i < n; ++i) {
    const double t = i * h;
    const Eigen::Vector2d k1 = rate(t, xi), k2 = rate(t + h / 2, xi + h / 2 * k1),
                          k3 = rate(t + h / 2, xi + h / 2 * k2), k4 = rate(t + h, xi + h * k3);
    xi += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return xi;
}

// The DCM is `dcm_noise_m` (per axis, at most) off the nominal exponential.
StepAdapterInput RandomInput(std::mt19937& rng, double dcm_noise_m = 0.01) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  StepAdapterInput in;
  in.stance.position = {u(rng), u(rng)};
  in.stance.yaw_rad = 0.5 * u(rng);
  in.stance.t_impact_s = 2.0 + u(rng);
  in.double_support_fraction = 0.2;
  in.t_s = in.stance.t_impact_s + 0.15 + 0.05 * u(rng);
  in.end_of_ss_zmp = in.stance.position;
  in.current_vrp = in.stance.position + 0.03 * Eigen::Vector2d(u(rng), u(rng));
  const Eigen::Vector2d ahead(std::cos(in.stance.yaw_rad), std::sin(in.stance.yaw_rad));
  const Eigen::Vector2d left(-ahead.y(), ahead.x());
  in.next_step_nominal = in.stance.position + 0.17 * ahead - 0.2 * left;
  in.dcm_eos_nominal = in.next_step_nominal + 0.06 * ahead + 0.08 * left;
  in.next_impact_nominal_s = in.stance.t_impact_s + 0.58;
  in.swing_position = in.stance.position - 0.17 * ahead - 0.2 * left;  // footstep k−1
  // Near the nominal DCM (the exponential reaching ξ^eos_nom at the impact).
  in.dcm = in.end_of_ss_zmp +
           std::exp(-kOmega * (in.next_impact_nominal_s - in.t_s)) *
               (in.dcm_eos_nominal - in.end_of_ss_zmp) +
           dcm_noise_m * Eigen::Vector2d(u(rng), u(rng));
  return in;
}

// z = (r_T, γ_T, σ) in the stance frame from world r_T and ξ_T.
Eigen::VectorXd LocalPoint(const StepAdapterInput& in, const Eigen::Vector2d& r_T,
                           const Eigen::Vector2d& xi_T, double sigma) {
  const double c = std::cos(in.stance.yaw_rad), s = std::sin(in.stance.yaw_rad);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  Eigen::VectorXd z(5);
  z << R.transpose() * (r_T - in.stance.position), R.transpose() * (xi_T - r_T), sigma;
  return z;
}

TEST(StepAdapter, RejectsBadSettings) {
  StepAdapterSettings s;
  s.weight_step.y() = 0;
  EXPECT_THROW(StepAdapter(kOmega, s, Ipopt()), std::invalid_argument);
  s = {};
  s.t_min_s = 0.7;
  EXPECT_THROW(StepAdapter(kOmega, s, Ipopt()), std::invalid_argument);
  s = {};
  s.kinematic_half_box_m.x() = -0.1;
  EXPECT_THROW(StepAdapter(kOmega, s, Ipopt()), std::invalid_argument);
  EXPECT_THROW(StepAdapter(kOmega, {}, nullptr), std::invalid_argument);
  EXPECT_THROW(StepAdapter(-1.0, {}, Ipopt()), std::invalid_argument);
  EXPECT_THROW(ParseAdapterForm("median"), std::invalid_argument);
  EXPECT_EQ(ParseAdapterForm(ToString(AdapterForm::kConstantZmp)), AdapterForm::kConstantZmp);
  StepAdapter adapter(kOmega, {}, Ipopt());
  StepAdapterInput in;
  in.dcm.x() = std::nan("");
  EXPECT_THROW(adapter.Update(in), std::invalid_argument);
}

// The equality constraint (seed Eq. 21) holds at the DCM the ODE reaches with
// the exponential ZMP of Eq. 12 (the closed-form identity of Eqs. 17–20), for
// any r_T, on random data, in both forms.
TEST(StepAdapter, EqualityConstraintIsTheClosedFormIdentity) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0), dur(0.05, 0.6);
  for (AdapterForm form : {AdapterForm::kMeanZmp, AdapterForm::kConstantZmp}) {
    StepAdapterSettings settings;
    settings.form = form;
    StepAdapter adapter(kOmega, settings, Ipopt());
    for (int trial = 0; trial < 30; ++trial) {
      StepAdapterInput in = RandomInput(rng);
      adapter.Update(in);
      const double T = dur(rng);
      const Eigen::Vector2d r1 = form == AdapterForm::kMeanZmp ? in.current_vrp : in.end_of_ss_zmp;
      const Eigen::Vector2d xi_T = SimulateDcm(in.dcm, r1, in.end_of_ss_zmp, T);
      const Eigen::Vector2d r_T = in.next_step_nominal + 0.1 * Eigen::Vector2d(u(rng), u(rng));
      const Eigen::VectorXd z = LocalPoint(in, r_T, xi_T, std::exp(kOmega * T));
      const model::QpData& qp = adapter.problem().LowerToQp();
      const int row = adapter.problem().linear_row_offset("dcm_eos_identity");
      const Eigen::VectorXd Az = qp.A * z;
      for (int i = 0; i < 2; ++i) {
        EXPECT_NEAR(qp.l(row + i), qp.u(row + i), 0.0);
        EXPECT_NEAR(Az(row + i), qp.l(row + i), 1e-9) << "trial " << trial << " axis " << i;
      }
      // A wrong ξ_T (1 mm off) violates it.
      const Eigen::VectorXd z_off = LocalPoint(in, r_T, xi_T + Eigen::Vector2d(1e-3, 0), z(4));
      EXPECT_GT(((qp.A * z_off).segment<2>(row) - qp.l.segment<2>(row)).norm(), 5e-4);
    }
  }
}

// Dense KKT solve of min ½zᵀPz + qᵀz s.t. E z = b (the equality rows and the
// rows listed as active, at the given side), independent of every back-end.
Eigen::VectorXd DenseKkt(const model::QpData& qp, const std::vector<std::pair<int, double>>& rows) {
  const int n = qp.n(), m = static_cast<int>(rows.size());
  const Eigen::MatrixXd P = Eigen::MatrixXd(qp.P).selfadjointView<Eigen::Upper>();
  const Eigen::MatrixXd A = Eigen::MatrixXd(qp.A);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  Eigen::VectorXd rhs(n + m);
  K.topLeftCorner(n, n) = P;
  rhs.head(n) = -qp.q;
  for (int i = 0; i < m; ++i) {
    K.block(n + i, 0, 1, n) = A.row(rows[i].first);
    K.block(0, n + i, n, 1) = A.row(rows[i].first).transpose();
    rhs(n + i) = rows[i].second;
  }
  return K.fullPivLu().solve(rhs).head(n);
}

void ExpectKkt(StepAdapter& adapter, double tol) {
  const model::QpData& qp = adapter.problem().LowerToQp();
  const model::Solution& sol = adapter.solution();
  ASSERT_EQ(sol.y_rows.size() + sol.y_bounds.size(), qp.m());
  Eigen::VectorXd y(qp.m());
  y << sol.y_rows, sol.y_bounds;
  // Stationarity Pz + q + Aᵀy = 0 and primal feasibility.
  const model::QpResiduals r = model::ComputeQpResiduals(qp, sol.x, y);
  EXPECT_LT(r.primal, tol);
  EXPECT_LT(r.dual, tol);
  // Dual feasibility and complementarity per row: y ≥ 0 pushes against the
  // upper side, y ≤ 0 against the lower one, y·slack = 0.
  const Eigen::VectorXd Ax = qp.A * sol.x;
  for (int i = 0; i < qp.m(); ++i) {
    if (qp.l(i) == qp.u(i)) continue;  // equality row: any sign
    const double slack_u = model::IsInfiniteBound(qp.u(i)) ? 1e300 : qp.u(i) - Ax(i);
    const double slack_l = model::IsInfiniteBound(qp.l(i)) ? 1e300 : Ax(i) - qp.l(i);
    if (y(i) > 0) {
      EXPECT_LT(y(i) * slack_u, tol) << "row " << i;
    } else {
      EXPECT_LT(-y(i) * slack_l, tol) << "row " << i;
    }
  }
}

TEST(StepAdapter, SolutionSatisfiesKktAndMatchesADenseSolve) {
  std::mt19937 rng(5);
  StepAdapter adapter(kOmega, {}, Ipopt());
  int checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    // Small and large disturbances: bounds inactive and active.
    const StepAdapterInput in = RandomInput(rng, trial % 2 == 0 ? 0.002 : 0.02);
    const StepAdapterResult& res = adapter.Solve(in);
    ASSERT_EQ(res.status, model::SolveStatus::kSolved) << res.solver_status;
    ExpectKkt(adapter, 1e-6);
    const model::QpData& qp = adapter.problem().LowerToQp();
    const int row = adapter.problem().linear_row_offset("dcm_eos_identity");
    const Eigen::VectorXd x = adapter.solution().x;
    // With no inequality active, the QP is the equality-constrained one.
    const Eigen::VectorXd Ax = qp.A * x;
    bool any_active = false;
    for (int i = 0; i < qp.m(); ++i) {
      if (i == row || i == row + 1) continue;
      if (std::abs(Ax(i) - qp.l(i)) < 1e-6 || std::abs(Ax(i) - qp.u(i)) < 1e-6) any_active = true;
    }
    if (any_active) continue;
    ++checked;
    const Eigen::VectorXd dense = DenseKkt(qp, {{row, qp.l(row)}, {row + 1, qp.l(row + 1)}});
    EXPECT_LT((dense - x).lpNorm<Eigen::Infinity>(), 1e-6) << "trial " << trial;
    // Outputs are the solution in world coordinates.
    EXPECT_NEAR(res.next_impact_s, in.t_s + std::log(x(4)) / kOmega, 1e-12);
    EXPECT_LT((res.dcm_eos - res.next_step - res.dcm_offset).norm(), 1e-12);
  }
  EXPECT_GE(checked, 15);
}

// kinematic_region: nominal (the seed's box around r_T,nom): a large
// disturbance drives r_T to it; KKT still holds and the dense solve with the
// active side added agrees.
TEST(StepAdapter, ActiveKinematicBoxMatchesDenseSolve) {
  std::mt19937 rng(9);
  StepAdapterSettings settings;
  settings.kinematic_region = KinematicRegion::kNominal;  // today's box around r_T,nom
  settings.swing_reach = false;
  settings.weight_timing = 1e4;  // keep the timing: the step must absorb the push
  StepAdapter adapter(kOmega, settings, Ipopt());
  StepAdapterInput in = RandomInput(rng);
  in.stance.yaw_rad = 0.0;
  in.next_step_nominal = in.stance.position + Eigen::Vector2d(0.17, -0.2);
  in.dcm_eos_nominal = in.next_step_nominal + Eigen::Vector2d(0.06, 0.08);
  in.dcm = in.stance.position + Eigen::Vector2d(0.05, -0.1);  // pushed to the right
  const StepAdapterResult& res = adapter.Solve(in);
  ASSERT_TRUE(model::IsSuccess(res.status));
  ExpectKkt(adapter, 1e-6);
  const double dy = res.next_step.y() - in.next_step_nominal.y();
  EXPECT_NEAR(dy, -0.05, 1e-6);  // at the lower side of the lateral box
  const model::QpData& qp = adapter.problem().LowerToQp();
  const int row = adapter.problem().linear_row_offset("dcm_eos_identity");
  const int box = adapter.problem().linear_row_offset("kinematic_box");
  const Eigen::VectorXd dense =
      DenseKkt(qp, {{row, qp.l(row)}, {row + 1, qp.l(row + 1)}, {box + 1, qp.l(box + 1)}});
  EXPECT_LT((dense - adapter.solution().x).lpNorm<Eigen::Infinity>(), 1e-6);
}

// On the reference (measured DCM on the nominal exponential, VRP at the foot
// centre) the nominal step, offset and timing are optimal: no adaptation.
TEST(StepAdapter, KeepsTheNominalStepOnTheReference) {
  for (AdapterForm form : {AdapterForm::kMeanZmp, AdapterForm::kConstantZmp}) {
    StepAdapterSettings settings;
    settings.form = form;
    StepAdapter adapter(kOmega, settings, Ipopt());
    StepAdapterInput in;
    in.stance.position = {0.5, 0.1};
    in.stance.t_impact_s = 1.0;
    in.t_s = 1.25;
    in.end_of_ss_zmp = in.current_vrp = in.stance.position;
    in.next_step_nominal = {0.67, -0.1};
    in.dcm_eos_nominal = {0.6, 0.02};
    in.next_impact_nominal_s = 1.58;
    in.swing_position = {0.33, -0.1};
    in.dcm = in.stance.position + std::exp(-kOmega * (in.next_impact_nominal_s - in.t_s)) *
                                      (in.dcm_eos_nominal - in.stance.position);
    const StepAdapterResult& res = adapter.Solve(in);
    ASSERT_TRUE(model::IsSuccess(res.status));
    EXPECT_LT((res.next_step - in.next_step_nominal).norm(), 1e-7);
    EXPECT_LT((res.dcm_eos - in.dcm_eos_nominal).norm(), 1e-7);
    EXPECT_NEAR(res.next_impact_s, in.next_impact_nominal_s, 1e-7);
    EXPECT_NEAR(adapter.solution().objective, 0.0, 1e-8);
  }
}

// A sagittal push (DCM ahead): the adapter steps further and/or earlier, and
// the timing window follows the elapsed time (the seed's window: without the
// swing reach, which would raise its lower end).
TEST(StepAdapter, ReactsToASagittalPushWithinTheTimingWindow) {
  StepAdapterSettings settings;
  settings.swing_reach = false;
  StepAdapter adapter(kOmega, settings, Ipopt());
  StepAdapterInput in;
  in.stance.position = {0.5, 0.1};
  in.stance.t_impact_s = 1.0;
  in.t_s = 1.25;
  in.end_of_ss_zmp = in.current_vrp = in.stance.position;
  in.next_step_nominal = {0.67, -0.1};
  in.dcm_eos_nominal = {0.6, 0.02};
  in.next_impact_nominal_s = 1.58;
  in.swing_position = {0.33, -0.1};
  const Eigen::Vector2d xi_nom =
      in.stance.position + std::exp(-kOmega * 0.33) * (in.dcm_eos_nominal - in.stance.position);
  in.dcm = xi_nom + Eigen::Vector2d(0.06, 0.0);
  const StepAdapterResult& res = adapter.Solve(in);
  ASSERT_TRUE(model::IsSuccess(res.status));
  EXPECT_GT(res.next_step.x(), in.next_step_nominal.x() + 0.01);
  EXPECT_GT(res.dcm_eos.x(), in.dcm_eos_nominal.x() + 0.01);
  EXPECT_NEAR(res.sigma_min, std::exp(kOmega * std::max(0.2 - 0.25, 0.2 * 0.25 / 0.8)), 1e-12);
  EXPECT_NEAR(res.sigma_max, std::exp(kOmega * (0.65 - 0.25)), 1e-12);
  EXPECT_GE(res.sigma, res.sigma_min - 1e-8);
  EXPECT_LE(res.sigma, res.sigma_max + 1e-8);
  EXPECT_FALSE(res.window_empty);
}

std::unique_ptr<model::Solver> Dense() { return solvers::MakeSolver("dense", {}); }

Eigen::Matrix2d Rotation(double yaw) {
  Eigen::Matrix2d R;
  R << std::cos(yaw), -std::sin(yaw), std::sin(yaw), std::cos(yaw);
  return R;
}

// A left stance foot at (0.5, 0.1) with yaw 0.3 that landed at t = 1, now
// t = 1 + e, the nominal next (right) footstep at (0.17, −0.2) in its frame,
// landing at 1.58; the measured DCM on the nominal exponential plus `push`
// (stance frame); footstep k−1 at (−0.17, −0.2).
StepAdapterInput StanceInput(double e, const Eigen::Vector2d& push = Eigen::Vector2d::Zero()) {
  StepAdapterInput in;
  in.stance.position = {0.5, 0.1};
  in.stance.yaw_rad = 0.3;
  in.stance.foot = walk::Foot::kLeft;
  in.stance.t_impact_s = 1.0;
  in.t_s = 1.0 + e;
  const Eigen::Matrix2d R = Rotation(in.stance.yaw_rad);
  in.end_of_ss_zmp = in.current_vrp = in.stance.position;
  in.next_step_nominal = in.stance.position + R * Eigen::Vector2d(0.17, -0.2);
  in.dcm_eos_nominal = in.stance.position + R * Eigen::Vector2d(0.1, -0.08);
  in.next_impact_nominal_s = 1.58;
  in.dcm = in.stance.position +
           std::exp(-kOmega * (in.next_impact_nominal_s - in.t_s)) *
               (in.dcm_eos_nominal - in.stance.position) +
           R * push;
  in.swing_position = in.stance.position + R * Eigen::Vector2d(-0.17, -0.2);
  return in;
}

Eigen::Vector2d Local(const StepAdapterInput& in, const Eigen::Vector2d& world) {
  return Rotation(in.stance.yaw_rad).transpose() * (world - in.stance.position);
}

// kinematic_region: stance (default) is IS-MPC's "kinematic" box: d_a/2 around
// (0, ±ℓ) in the stance frame, +ℓ when the next foot is a left one, whatever
// r_T,nom is; a large push drives r_T onto its boundary.
TEST(StepAdapter, StanceRegionIsTheIsmpcKinematicBox) {
  StepAdapterSettings settings;
  settings.swing_reach = false;
  ASSERT_EQ(settings.kinematic_region, KinematicRegion::kStance);
  const double ell = settings.ell_m;
  const Eigen::Vector2d half = 0.5 * settings.stance_box_m;  // (0.25, 0.025)
  StepAdapter adapter(kOmega, settings, Dense());
  for (walk::Foot stance_foot : {walk::Foot::kLeft, walk::Foot::kRight}) {
    StepAdapterInput in = StanceInput(0.2);
    in.stance.foot = stance_foot;
    in.next_step_nominal += Eigen::Vector2d(0.3, -0.4);  // does not move the region
    adapter.Update(in);
    const model::QpData& qp = adapter.problem().LowerToQp();
    const int box = adapter.problem().linear_row_offset("kinematic_box");
    const double centre_y = stance_foot == walk::Foot::kRight ? ell : -ell;
    EXPECT_NEAR(qp.l(box), -half.x(), 1e-15);
    EXPECT_NEAR(qp.u(box), half.x(), 1e-15);
    EXPECT_NEAR(qp.l(box + 1), centre_y - half.y(), 1e-15);
    EXPECT_NEAR(qp.u(box + 1), centre_y + half.y(), 1e-15);
  }
  // Pushed forward and outwards (to the right of a left stance foot), the
  // timing held: r_T lands on the box's front and outer sides.
  settings.weight_timing = 1e4;
  StepAdapter held(kOmega, settings, Dense());
  const StepAdapterInput in = StanceInput(0.2, Eigen::Vector2d(0.15, -0.15));
  const StepAdapterResult& res = held.Solve(in);
  ASSERT_TRUE(model::IsSuccess(res.status)) << res.solver_status;
  const Eigen::Vector2d r = Local(in, res.next_step);
  EXPECT_NEAR(r.x(), half.x(), 1e-9);
  EXPECT_NEAR(r.y(), -ell - half.y(), 1e-9);
  // The seed's region (nominal ± h = ±(0.5, 0.05)) lets it go further out.
  settings.kinematic_region = KinematicRegion::kNominal;
  StepAdapter seed(kOmega, settings, Dense());
  const Eigen::Vector2d r_seed = Local(in, seed.Solve(in).next_step);
  EXPECT_NEAR(r_seed.y(), -0.2 - 0.05, 1e-9);
  EXPECT_GT(r_seed.x(), half.x() + 0.01);
}

// Near and past T_max the window stays non-empty: the landing is the earliest
// allowed one, T_lo (never the stale nominal, here in the past), its double
// support does not start in the past, and the window-empty case is flagged.
TEST(StepAdapter, TimingWindowIsNeverEmptyNearTMax) {
  StepAdapterSettings settings;
  settings.swing_reach = false;
  StepAdapter adapter(kOmega, settings, Dense());
  const double f = 0.2;
  int empty = 0;
  for (double e : {0.45, 0.5, 0.52, 0.55, 0.6, 0.65, 0.7, 0.8}) {
    const StepAdapterInput in = StanceInput(e, Eigen::Vector2d(-0.02, 0.0));
    const StepAdapterResult& res = adapter.Solve(in);
    ASSERT_TRUE(model::IsSuccess(res.status)) << "e = " << e;
    const double T = res.remaining_time_s;
    const double t_lo = std::max(settings.t_min_s - e, f * e / (1 - f));
    const double t_hi = settings.t_max_s - e;
    EXPECT_GT(T, 0.0) << e;
    EXPECT_GE(T - f * (e + T), -1e-9) << e;  // next double support starts now or later
    EXPECT_GE(T, t_lo - 1e-9) << e;
    if (t_lo <= t_hi) {
      EXPECT_FALSE(res.window_empty) << e;
      EXPECT_LE(T, t_hi + 1e-9) << e;
    } else {
      ++empty;
      EXPECT_TRUE(res.window_empty) << e;
      EXPECT_NEAR(T, t_lo, 1e-9) << e;
      EXPECT_NEAR(res.sigma_min, std::exp(kOmega * t_lo), 1e-12) << e;
      EXPECT_NEAR(res.sigma_max, res.sigma_min, 0.0) << e;
    }
  }
  EXPECT_EQ(empty, 5);
}

// A measured swing foot far behind the target and moving away: the touch-down
// leaves it the time it needs to be there at rest (TimeToRest), r_T is in its
// reach box at the latest allowed touch-down; the seed's adapter lands sooner
// than the foot can get there.
TEST(StepAdapter, TouchDownLeavesTheSwingFootTheTimeItNeeds) {
  const StepAdapterSettings settings;  // swing_reach: true
  const walk::SwingLimits& limits = settings.swing_limits;
  const double e = 0.2, f = 0.2;
  StepAdapterInput in = StanceInput(e, Eigen::Vector2d(0.03, 0.0));
  const Eigen::Matrix2d R = Rotation(in.stance.yaw_rad);
  in.swing_measured = true;
  in.swing_position = in.stance.position + R * Eigen::Vector2d(-0.3, -0.2);
  in.swing_velocity = R * Eigen::Vector2d(-1.0, 0.5);
  const Eigen::Vector2d p = Local(in, in.swing_position), v(-1.0, 0.5);

  StepAdapter adapter(kOmega, settings, Dense());
  const StepAdapterResult& res = adapter.Solve(in);
  ASSERT_TRUE(model::IsSuccess(res.status)) << res.solver_status;
  const Eigen::Vector2d r = Local(in, res.next_step);
  const double T = res.remaining_time_s;
  const double swing_time = (1 - f) * T - f * e;  // until the end of single support
  EXPECT_NEAR(res.swing_time_s, swing_time, 1e-12);
  EXPECT_GE(swing_time, walk::TimeToRest(r - p, v, limits) - 1e-6);
  EXPECT_TRUE(res.reach_raised_timing);
  EXPECT_LE(res.solves, settings.max_reach_solves);
  EXPECT_LT(res.reach_shortfall_s, 1e-6);
  const walk::ReachBox reach =
      walk::ReachAtRest(v, (1 - f) * (settings.t_max_s - e) - f * e, limits);
  for (int i = 0; i < 2; ++i) {
    EXPECT_GE(r(i) - p(i), reach.lo_m(i) - 1e-9) << i;
    EXPECT_LE(r(i) - p(i), reach.hi_m(i) + 1e-9) << i;
  }

  StepAdapterSettings seed_settings = settings;
  seed_settings.swing_reach = false;
  StepAdapter seed(kOmega, seed_settings, Dense());
  const StepAdapterResult& s = seed.Solve(in);
  ASSERT_TRUE(model::IsSuccess(s.status));
  const double seed_swing_time = (1 - f) * s.remaining_time_s - f * e;
  EXPECT_LT(seed_swing_time, walk::TimeToRest(Local(in, s.next_step) - p, v, limits) - 0.05);
}

// Without a measured swing foot: the foot lifts off at rest from footstep
// k−1 at the start of single support, so the single support, (1−2f)(e + T),
// covers the rest-to-rest time to r_T.
TEST(StepAdapter, UnmeasuredSwingLiftsOffAtRestFromTheStepBefore) {
  StepAdapter adapter(kOmega, {}, Dense());
  const double e = 0.15, f = 0.2;
  StepAdapterInput in = StanceInput(e, Eigen::Vector2d(0.04, 0.0));
  in.swing_position =
      in.stance.position + Rotation(in.stance.yaw_rad) * Eigen::Vector2d(-0.45, -0.2);
  const StepAdapterResult& res = adapter.Solve(in);
  ASSERT_TRUE(model::IsSuccess(res.status));
  const Eigen::Vector2d d = Local(in, res.next_step) - Local(in, in.swing_position);
  const double single_support = (1 - 2 * f) * (e + res.remaining_time_s);
  EXPECT_NEAR(res.swing_time_s, single_support, 1e-12);
  EXPECT_TRUE(res.reach_raised_timing);
  EXPECT_GE(single_support,
            walk::TimeToRest(d, Eigen::Vector2d::Zero(), adapter.settings().swing_limits) - 1e-6);
  for (int i = 0; i < 2; ++i) {
    EXPECT_LE(walk::RestToRestPeakSpeed(d(i), single_support,
                                        adapter.settings().swing_limits.max_acceleration_mps2),
              adapter.settings().swing_limits.max_speed_mps + 1e-6);
  }
}

// Where the swing foot cannot reach the kinematic region by the latest
// touch-down (here on the wrong side, moving away), physics wins: r_T is the
// end of its reach box nearest the region, flagged.
TEST(StepAdapter, ReachBoxWinsWhenDisjointFromTheKinematicRegion) {
  const StepAdapterSettings settings;
  const double e = 0.35, f = 0.2;
  StepAdapterInput in = StanceInput(e);
  const Eigen::Matrix2d R = Rotation(in.stance.yaw_rad);
  in.swing_measured = true;
  in.swing_position = in.stance.position + R * Eigen::Vector2d(0.1, 0.2);
  in.swing_velocity = R * Eigen::Vector2d(0.0, 2.0);
  StepAdapter adapter(kOmega, settings, Dense());
  const StepAdapterResult& res = adapter.Solve(in);
  ASSERT_TRUE(model::IsSuccess(res.status)) << res.solver_status;
  EXPECT_TRUE(res.reach_overrides_kinematic);
  const walk::ReachBox reach = walk::ReachAtRest(
      Eigen::Vector2d(0.0, 2.0), (1 - f) * (settings.t_max_s - e) - f * e, settings.swing_limits);
  const Eigen::Vector2d r = Local(in, res.next_step);
  EXPECT_NEAR(r.y(), 0.2 + reach.lo_m.y(), 1e-9);
  EXPECT_GT(r.y(), -settings.ell_m + 0.5 * settings.stance_box_m.y());  // outside the region
  EXPECT_GE(res.swing_time_s, res.swing_needed_s - 1e-6);
}

}  // namespace
}  // namespace steplab::dcm
