#include "walk/support_polygon.h"

#include <gtest/gtest.h>

#include <cmath>

namespace steplab::walk {
namespace {

Footstep Foot(double x, double y, double yaw = 0.0) {
  Footstep s;
  s.position = {x, y};
  s.yaw_rad = yaw;
  return s;
}

double Area(const ConvexPolygon& p) {
  double a = 0;
  for (int i = 0; i < p.size; ++i) {
    const auto& u = p.vertices[i];
    const auto& v = p.vertices[(i + 1) % p.size];
    a += u.x() * v.y() - u.y() * v.x();
  }
  return 0.5 * a;  // > 0 for counter-clockwise
}

TEST(SupportPolygon, FootRectangleIsCounterClockwiseAndRotated) {
  const ConvexPolygon r = FootRectangle(Foot(1.0, 2.0, M_PI / 2), 0.2, 0.1);
  ASSERT_EQ(r.size, 4);
  EXPECT_NEAR(Area(r), 0.02, 1e-12);
  // Rotated by 90°: the long side is along y.
  double max_y = -1e9;
  for (int i = 0; i < 4; ++i) max_y = std::max(max_y, r.vertices[i].y());
  EXPECT_NEAR(max_y, 2.1, 1e-12);
}

TEST(SupportPolygon, HullOfTwoFeet) {
  const ConvexPolygon h = HullOfFeet(Foot(0, 0.1), Foot(0.2, -0.1), 0.08, 0.08);
  EXPECT_EQ(h.size, 6);  // a diagonal pair of squares: 6 hull vertices
  // Area: two squares plus the band between them.
  EXPECT_GT(Area(h), 2 * 0.0064);
  EXPECT_LT(SignedDistance(h, {0.1, 0.0}), 0.0);  // midpoint is inside
}

TEST(SupportPolygon, SignedDistanceInsideOutsideOnBoundary) {
  const ConvexPolygon r = FootRectangle(Foot(0, 0), 0.2, 0.1);
  EXPECT_NEAR(SignedDistance(r, {0, 0}), -0.05, 1e-15);
  EXPECT_NEAR(SignedDistance(r, {0.09, 0}), -0.01, 1e-15);
  EXPECT_NEAR(SignedDistance(r, {0.1, 0}), 0.0, 1e-15);
  EXPECT_NEAR(SignedDistance(r, {0.3, 0}), 0.2, 1e-15);
  EXPECT_NEAR(SignedDistance(r, {0.4, 0.45}), std::hypot(0.3, 0.4), 1e-15);  // corner
}

TEST(SupportPolygon, ProjectionIsClosestPointAndIdentityInside) {
  const ConvexPolygon r = FootRectangle(Foot(0, 0, 0.3), 0.2, 0.1);
  const Eigen::Vector2d inside(0.01, 0.01);
  EXPECT_EQ(ProjectOnto(r, inside), inside);
  // Outside: the projection is on the boundary, and no boundary sample is closer.
  const Eigen::Vector2d p(0.5, -0.3);
  const Eigen::Vector2d q = ProjectOnto(r, p);
  EXPECT_NEAR(SignedDistance(r, q), 0.0, 1e-12);
  EXPECT_NEAR((p - q).norm(), SignedDistance(r, p), 1e-12);
  for (int i = 0; i < r.size; ++i) {
    const auto& a = r.vertices[i];
    const auto& b = r.vertices[(i + 1) % r.size];
    for (int k = 0; k <= 100; ++k) {
      const Eigen::Vector2d s = a + (b - a) * (k / 100.0);
      EXPECT_GE((p - s).norm(), (p - q).norm() - 1e-12);
    }
  }
}

TEST(SupportPolygon, DegenerateFeet) {
  const ConvexPolygon pt = FootRectangle(Foot(1, 1), 0.0, 0.0);
  EXPECT_EQ(pt.size, 1);
  EXPECT_NEAR(SignedDistance(pt, {1, 2}), 1.0, 1e-15);
  const ConvexPolygon seg = FootRectangle(Foot(0, 0), 0.2, 0.0);
  EXPECT_EQ(seg.size, 2);
  EXPECT_NEAR(SignedDistance(seg, {0, 0.3}), 0.3, 1e-15);
  EXPECT_EQ(ProjectOnto(seg, {0.5, 0.3}), Eigen::Vector2d(0.1, 0));
}

TEST(SupportPolygon, FollowsThePlan) {
  FootstepPlan plan;
  plan.steps = {Foot(0, -0.1), Foot(0, 0.1), Foot(0.2, -0.1)};
  plan.steps[1].t_impact_s = 0.0;
  plan.steps[2].t_impact_s = 1.0;
  // Single support of foot 1 in [0.2, 0.8]: the polygon is foot 1's square.
  const ConvexPolygon ss = SupportPolygonAt(plan, 0.5, 0.08, 0.08);
  EXPECT_EQ(ss.size, 4);
  EXPECT_NEAR(SignedDistance(ss, {0, 0.1}), -0.04, 1e-15);
  // Final double support: hull of feet 1 and 2.
  const ConvexPolygon ds = SupportPolygonAt(plan, 3.0, 0.08, 0.08);
  EXPECT_LT(SignedDistance(ds, {0.1, 0.0}), 0.0);
}

}  // namespace
}  // namespace steplab::walk
