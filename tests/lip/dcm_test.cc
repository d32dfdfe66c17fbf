#include "lip/dcm.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "lip/discretization.h"

namespace steplab::lip {
namespace {

constexpr double kEta = 3.6166;
constexpr double kMass = 39.0;

TEST(Dcm, DefinitionAndInverse) {
  const Eigen::Vector2d c(0.1, -0.05), v(0.3, 0.2);
  const Eigen::Vector2d xi = Dcm(c, v, kEta);
  EXPECT_LT((xi - (c + v / kEta)).norm(), 1e-15);
  EXPECT_LT((ComVelocityFromDcm(c, xi, kEta) - v).norm(), 1e-14);
}

// Along an exact LIP trajectory with constant ZMP and force, the DCM obeys
// ξ(δ) = z + (ξ₀ − z)e^{ηδ} + f(e^{ηδ} − 1)/(mη²) and ξ̇ = η(ξ − z) + f/(mη).
TEST(Dcm, EvolvesAsTheUnstableMode) {
  const double x0 = 0.02, v0 = 0.4, z = 0.05, f = 60.0;
  for (double delta : {0.01, 0.1, 0.5}) {
    const ZmpLip d = DiscretizeZmp(kEta, delta);
    const Eigen::Vector2d s = d.A * Eigen::Vector2d(x0, v0) + d.B * z + d.E * (f / kMass);
    const double xi_sim = Dcm(s(0), s(1), kEta);
    EXPECT_NEAR(xi_sim, DcmAfter(Dcm(x0, v0, kEta), z, f, kMass, kEta, delta), 1e-12);
  }
  // ξ̇ by a central difference of the exact solution.
  const double h = 1e-5;
  const ZmpLip dp = DiscretizeZmp(kEta, h);
  const Eigen::Vector2d sp = dp.A * Eigen::Vector2d(x0, v0) + dp.B * z + dp.E * (f / kMass);
  const double xi0 = Dcm(x0, v0, kEta);
  const double rate_fd = (Dcm(sp(0), sp(1), kEta) - xi0) / h;
  EXPECT_NEAR(rate_fd, DcmRate(xi0, z, f, kMass, kEta), 1e-3);
}

// The stable mode: with the ZMP on the DCM, the DCM stays put and the CoM
// converges to it (ċ = −η(c − ξ)).
TEST(Dcm, ZmpOnDcmHoldsIt) {
  const double x0 = 0.0, xi = 0.1, v0 = kEta * (xi - x0);
  const ZmpLip d = DiscretizeZmp(kEta, 1.0);
  const Eigen::Vector2d s = d.A * Eigen::Vector2d(x0, v0) + d.B * xi;
  EXPECT_NEAR(Dcm(s(0), s(1), kEta), xi, 1e-12);
  EXPECT_NEAR(s(0), xi + (x0 - xi) * std::exp(-kEta), 1e-12);
}

// A push f for T shifts the DCM by f(e^{ηT} − 1)/(mη²) whatever the ZMP does.
TEST(Dcm, JumpCausedByAPush) {
  const double f = 94.0, duration = 0.1, dt = 0.01;
  const ZmpVelocityLip d = DiscretizeZmpVelocity(kEta, dt);
  Eigen::Vector3d pushed(0.0, 0.3, 0.02), free = pushed;
  const double u = 0.2;  // an arbitrary ZMP motion, the same in both runs
  for (int k = 0; k < 10; ++k) {
    pushed = d.A * pushed + d.B * u + d.E * (f / kMass);
    free = d.A * free + d.B * u;
  }
  const double jump = Dcm(pushed(0), pushed(1), kEta) - Dcm(free(0), free(1), kEta);
  EXPECT_NEAR(jump, DcmJumpOfPush(f, kMass, kEta, duration), 1e-12);
  // ≈ impulse / (mη) for short pushes (within the e^{ηT} correction).
  const double impulse_estimate = f * duration / (kMass * kEta);
  EXPECT_GT(jump, impulse_estimate);
  EXPECT_LT(jump, impulse_estimate * std::exp(kEta * duration));
}

}  // namespace
}  // namespace steplab::lip
