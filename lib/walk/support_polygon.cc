#include "walk/support_polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace steplab::walk {
namespace {

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Closest point to p on segment [a, b].
Eigen::Vector2d ClosestOnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                 const Eigen::Vector2d& p) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 == 0.0) return a;
  const double s = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return a + s * ab;
}

// True when p is inside or on the boundary of a CCW polygon with ≥ 3 vertices.
bool InsideOrOn(const ConvexPolygon& poly, const Eigen::Vector2d& p) {
  for (int i = 0; i < poly.size; ++i) {
    const Eigen::Vector2d& a = poly.vertices[i];
    const Eigen::Vector2d& b = poly.vertices[(i + 1) % poly.size];
    if (Cross(a, b, p) < 0.0) return false;
  }
  return true;
}

Eigen::Vector2d ClosestOnBoundary(const ConvexPolygon& poly, const Eigen::Vector2d& p) {
  if (poly.size == 1) return poly.vertices[0];
  Eigen::Vector2d best = poly.vertices[0];
  double best_d2 = std::numeric_limits<double>::infinity();
  const int edges = poly.size == 2 ? 1 : poly.size;
  for (int i = 0; i < edges; ++i) {
    const Eigen::Vector2d q =
        ClosestOnSegment(poly.vertices[i], poly.vertices[(i + 1) % poly.size], p);
    const double d2 = (q - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best = q;
    }
  }
  return best;
}

void CheckNonEmpty(const ConvexPolygon& poly) {
  if (poly.size < 1 || poly.size > ConvexPolygon::kCapacity) {
    throw std::invalid_argument("support polygon: empty or over-full polygon");
  }
}

}  // namespace

ConvexPolygon FootRectangle(const Footstep& step, double d_x_m, double d_y_m) {
  const double c = std::cos(step.yaw_rad), s = std::sin(step.yaw_rad);
  const double hx = 0.5 * d_x_m, hy = 0.5 * d_y_m;
  const Eigen::Vector2d ex(c * hx, s * hx), ey(-s * hy, c * hy);
  std::array<Eigen::Vector2d, 4> corners = {step.position - ex - ey, step.position + ex - ey,
                                            step.position + ex + ey, step.position - ex + ey};
  return ConvexHull(corners.data(), 4);
}

ConvexPolygon ConvexHull(const Eigen::Vector2d* points, int n) {
  if (n < 1 || n > ConvexPolygon::kCapacity) {
    throw std::invalid_argument("ConvexHull: between 1 and 8 points expected");
  }
  std::array<Eigen::Vector2d, ConvexPolygon::kCapacity> sorted;
  // Insertion sort by (x, y): n ≤ 8.
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d p = points[i];
    int j = i;
    for (; j > 0 && (p.x() < sorted[j - 1].x() ||
                     (p.x() == sorted[j - 1].x() && p.y() < sorted[j - 1].y()));
         --j) {
      sorted[j] = sorted[j - 1];
    }
    sorted[j] = p;
  }
  // Drop duplicates.
  int m = 0;
  for (int i = 0; i < n; ++i) {
    if (m == 0 || sorted[i] != sorted[m - 1]) sorted[m++] = sorted[i];
  }
  ConvexPolygon hull;
  if (m == 1) {
    hull.vertices[0] = sorted[0];
    hull.size = 1;
    return hull;
  }
  // Monotone chain into a buffer of 2m points (at most 16).
  std::array<Eigen::Vector2d, 2 * ConvexPolygon::kCapacity> h;
  int k = 0;
  for (int i = 0; i < m; ++i) {  // lower hull
    while (k >= 2 && Cross(h[k - 2], h[k - 1], sorted[i]) <= 0.0) --k;
    h[k++] = sorted[i];
  }
  for (int i = m - 2, lower = k + 1; i >= 0; --i) {  // upper hull
    while (k >= lower && Cross(h[k - 2], h[k - 1], sorted[i]) <= 0.0) --k;
    h[k++] = sorted[i];
  }
  hull.size = std::max(1, k - 1);  // the last point repeats the first
  if (m == 2) hull.size = 2;
  for (int i = 0; i < hull.size; ++i) hull.vertices[i] = h[i];
  return hull;
}

ConvexPolygon HullOfFeet(const Footstep& a, const Footstep& b, double d_x_m, double d_y_m) {
  const ConvexPolygon fa = FootRectangle(a, d_x_m, d_y_m);
  const ConvexPolygon fb = FootRectangle(b, d_x_m, d_y_m);
  std::array<Eigen::Vector2d, ConvexPolygon::kCapacity> points;
  int n = 0;
  for (int i = 0; i < fa.size; ++i) points[n++] = fa.vertices[i];
  for (int i = 0; i < fb.size; ++i) points[n++] = fb.vertices[i];
  return ConvexHull(points.data(), n);
}

ConvexPolygon SupportPolygonOf(const FootstepPlan& plan, const SupportPhase& phase,
                               double d_x_m, double d_y_m) {
  if (phase.double_support) {
    return HullOfFeet(plan.steps[phase.from], plan.steps[phase.to], d_x_m, d_y_m);
  }
  return FootRectangle(plan.steps[phase.stance], d_x_m, d_y_m);
}

ConvexPolygon SupportPolygonAt(const FootstepPlan& plan, double t_s, double d_x_m,
                               double d_y_m) {
  return SupportPolygonOf(plan, PhaseAt(plan, t_s), d_x_m, d_y_m);
}

double SignedDistance(const ConvexPolygon& polygon, const Eigen::Vector2d& p) {
  CheckNonEmpty(polygon);
  const double d = (ClosestOnBoundary(polygon, p) - p).norm();
  if (polygon.size >= 3 && InsideOrOn(polygon, p)) return -d;
  return d;
}

Eigen::Vector2d ProjectOnto(const ConvexPolygon& polygon, const Eigen::Vector2d& p) {
  CheckNonEmpty(polygon);
  if (polygon.size >= 3 && InsideOrOn(polygon, p)) return p;
  return ClosestOnBoundary(polygon, p);
}

}  // namespace steplab::walk
