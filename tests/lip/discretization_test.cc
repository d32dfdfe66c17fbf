#include "lip/discretization.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace steplab::lip {
namespace {

constexpr double kEta = 3.6166;  // sqrt(9.81 / 0.75)

// Closed-form solution of ẍ = η²(x − z0 − u t) + a (constant ZMP velocity u,
// constant a): x = z0 + u t − a/η² + (x0 − z0 + a/η²) cosh ηt + (v0 − u) sinh ηt / η.
struct Closed {
  double x, v, z;
};
Closed ClosedForm(double x0, double v0, double z0, double u, double a, double t) {
  const double c0 = x0 - z0 + a / (kEta * kEta), c1 = v0 - u;
  return {z0 + u * t - a / (kEta * kEta) + c0 * std::cosh(kEta * t) +
              c1 * std::sinh(kEta * t) / kEta,
          u + c0 * kEta * std::sinh(kEta * t) + c1 * std::cosh(kEta * t), z0 + u * t};
}

TEST(ZmpVelocityLip, MatchesClosedFormSolution) {
  for (double delta : {0.0, 0.001, 0.01, 0.1, 0.37}) {
    const ZmpVelocityLip d = DiscretizeZmpVelocity(kEta, delta);
    const Eigen::Vector3d s(0.03, -0.2, 0.05);
    for (double u : {0.0, 0.4, -1.3}) {
      for (double a : {0.0, 2.41, -1.0}) {
        const Eigen::Vector3d next = d.A * s + d.B * u + d.E * a;
        const Closed c = ClosedForm(s(0), s(1), s(2), u, a, delta);
        EXPECT_NEAR(next(0), c.x, 1e-12) << delta << " " << u << " " << a;
        EXPECT_NEAR(next(1), c.v, 1e-12);
        EXPECT_NEAR(next(2), c.z, 1e-12);
      }
    }
  }
}

TEST(ZmpVelocityLip, ComposesOverTime) {
  const ZmpVelocityLip d1 = DiscretizeZmpVelocity(kEta, 0.01);
  const ZmpVelocityLip d2 = DiscretizeZmpVelocity(kEta, 0.02);
  EXPECT_LT((d1.A * d1.A - d2.A).norm(), 1e-12);
  EXPECT_LT((d1.A * d1.B + d1.B - d2.B).norm(), 1e-12);
  EXPECT_LT((d1.A * d1.E + d1.E - d2.E).norm(), 1e-12);
}

// An independent check: fine RK4 integration of the ODE.
TEST(ZmpVelocityLip, AgreesWithRungeKutta) {
  const double delta = 0.05, u = 0.3, a = 1.5;
  Eigen::Vector3d s(0.0, 0.1, -0.02);
  const ZmpVelocityLip d = DiscretizeZmpVelocity(kEta, delta);
  const Eigen::Vector3d exact = d.A * s + d.B * u + d.E * a;
  auto f = [&](const Eigen::Vector3d& y) {
    return Eigen::Vector3d(y(1), kEta * kEta * (y(0) - y(2)) + a, u);
  };
  const int n = 1000;
  const double h = delta / n;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d k1 = f(s), k2 = f(s + 0.5 * h * k1), k3 = f(s + 0.5 * h * k2),
                          k4 = f(s + h * k3);
    s += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_LT((s - exact).norm(), 1e-12);
}

TEST(ZmpLip, IsTheZeroVelocityCaseWithZmpAsInput) {
  for (double delta : {0.0, 0.01, 0.25}) {
    const ZmpLip d2 = DiscretizeZmp(kEta, delta);
    const double x0 = 0.1, v0 = 0.25, z = 0.12, a = -0.7;
    const Eigen::Vector2d next = d2.A * Eigen::Vector2d(x0, v0) + d2.B * z + d2.E * a;
    const Closed c = ClosedForm(x0, v0, z, 0.0, a, delta);
    EXPECT_NEAR(next(0), c.x, 1e-12);
    EXPECT_NEAR(next(1), c.v, 1e-12);
  }
}

TEST(LipDiscretization, RejectsBadArguments) {
  EXPECT_THROW(DiscretizeZmpVelocity(0.0, 0.01), std::invalid_argument);
  EXPECT_THROW(DiscretizeZmpVelocity(kEta, -0.01), std::invalid_argument);
  EXPECT_THROW(DiscretizeZmp(NAN, 0.01), std::invalid_argument);
  EXPECT_THROW(DiscretizeZmp(kEta, INFINITY), std::invalid_argument);
}

}  // namespace
}  // namespace steplab::lip
