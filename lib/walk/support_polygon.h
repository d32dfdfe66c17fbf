// Support polygons: rectangular feet and the region that supports the robot
// at time t (the stance foot in single support, the convex hull of both feet
// in double support, PhaseAt's convention). Fixed capacity, no heap: safe to
// call every control tick.
#ifndef STEPLAB_WALK_SUPPORT_POLYGON_H_
#define STEPLAB_WALK_SUPPORT_POLYGON_H_

#include <Eigen/Dense>
#include <array>

#include "walk/footstep_plan.h"

namespace steplab::walk {

// A convex polygon, vertices counter-clockwise, no three collinear. size 1
// (a point) and 2 (a segment) are allowed for degenerate feet.
struct ConvexPolygon {
  static constexpr int kCapacity = 8;
  std::array<Eigen::Vector2d, kCapacity> vertices;
  int size = 0;
};

// The d_x × d_y rectangle of a foot, centred at its position, rotated by its yaw [m].
ConvexPolygon FootRectangle(const Footstep& step, double d_x_m, double d_y_m);

// Convex hull of n ≤ ConvexPolygon::kCapacity points (Andrew's monotone
// chain). Throws std::invalid_argument for n out of range.
ConvexPolygon ConvexHull(const Eigen::Vector2d* points, int n);

// The convex hull of two feet.
ConvexPolygon HullOfFeet(const Footstep& a, const Footstep& b, double d_x_m, double d_y_m);

// The support polygon of `plan` at time t with d_x × d_y feet.
ConvexPolygon SupportPolygonAt(const FootstepPlan& plan, double t_s, double d_x_m,
                               double d_y_m);
// The same for a phase already computed with PhaseAt.
ConvexPolygon SupportPolygonOf(const FootstepPlan& plan, const SupportPhase& phase,
                               double d_x_m, double d_y_m);

// Signed distance of p to the polygon [m]: > 0 outside (the Euclidean
// distance), < 0 inside (minus the distance to the boundary), 0 on it.
double SignedDistance(const ConvexPolygon& polygon, const Eigen::Vector2d& p);

// The point of the polygon closest to p (p itself when inside).
Eigen::Vector2d ProjectOnto(const ConvexPolygon& polygon, const Eigen::Vector2d& p);

}  // namespace steplab::walk

#endif  // STEPLAB_WALK_SUPPORT_POLYGON_H_
