// The frame each tick's IS-MPC problem is built in (docs/ismpc.md, "The
// frame of each tick's QP"): origin at the centre of the current support
// foot, x along its yaw, y to its left. The controller (ismpc_controller.h)
// expresses the plan, the nominal plan and the measured state in it, builds
// and solves everything of the tick there (layout, tail, region, timing,
// reach, QP) and maps the result back to the world. Far from the world
// origin the QP data then keep their precision: a world coordinate of 5 km
// has an ulp of ~1e-12 m, and the difference of two such coordinates, formed
// inside the QP (ZMP minus box centre, footstep minus previous foot), loses
// what the solver's tolerances need; in the support frame every datum is a
// few metres at most, whatever the start position and heading.
//
// The support foot at t_k is the last foot that is data (HorizonLayout::
// last_fixed()): the stance foot in single support, the foot that has just
// landed in double support (the second initial foot at the start).
#ifndef STEPLAB_ISMPC_SUPPORT_FRAME_H_
#define STEPLAB_ISMPC_SUPPORT_FRAME_H_

#include <Eigen/Dense>

#include "control/controller.h"
#include "walk/footstep_plan.h"

namespace steplab::ismpc {

// world = R(yaw) · local + origin.
struct SupportFrame {
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();  // world [m]
  double yaw_rad = 0.0;                                // world
  double cos = 1.0, sin = 0.0;                         // of yaw_rad

  static SupportFrame Of(const walk::Footstep& foot);
  // The support foot at t_s (last_fixed() of the layout at t_s).
  static int SupportFoot(const walk::FootstepPlan& plan, double t_s);

  Eigen::Vector2d PointToLocal(const Eigen::Vector2d& p) const {  // Rᵀ(p − o)
    const Eigen::Vector2d d = p - origin_m;
    return {cos * d.x() + sin * d.y(), -sin * d.x() + cos * d.y()};
  }
  Eigen::Vector2d VectorToLocal(const Eigen::Vector2d& v) const {  // Rᵀv
    return {cos * v.x() + sin * v.y(), -sin * v.x() + cos * v.y()};
  }
  Eigen::Vector2d VectorToWorld(const Eigen::Vector2d& v) const {  // R v
    return {cos * v.x() - sin * v.y(), sin * v.x() + cos * v.y()};
  }
  Eigen::Vector2d PointToWorld(const Eigen::Vector2d& p) const {  // R p + o
    return VectorToWorld(p) + origin_m;
  }
  bool operator==(const SupportFrame& o) const {
    return origin_m == o.origin_m && yaw_rad == o.yaw_rad;
  }
};

// From the coordinates of frame `from` to those of frame `to`:
// p_to = R p_from + offset, v_to = R v_from, R = R(yaw_from − yaw_to)
// (exactly the identity for equal yaws).
struct FrameChange {
  double cos = 1.0, sin = 0.0;
  Eigen::Vector2d offset_m = Eigen::Vector2d::Zero();
  static FrameChange Between(const SupportFrame& from, const SupportFrame& to);
  bool rotates() const { return sin != 0.0 || cos != 1.0; }
  Eigen::Vector2d Vector(const Eigen::Vector2d& v) const {
    return {cos * v.x() - sin * v.y(), sin * v.x() + cos * v.y()};
  }
  Eigen::Vector2d Point(const Eigen::Vector2d& p) const { return Vector(p) + offset_m; }
};

// The plan's positions and yaws in `frame` (yaw − frame yaw); the feet,
// times and double-support fraction as they are. `local` must have the
// plan's size (then nothing is allocated); else it is made a copy first.
void PlanToLocal(const SupportFrame& frame, const walk::FootstepPlan& world,
                 walk::FootstepPlan* local);

// The measured state in `frame` (positions, velocities, the swing foot).
sim::PlantState StateToLocal(const SupportFrame& frame, const sim::PlantState& world);

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_SUPPORT_FRAME_H_
