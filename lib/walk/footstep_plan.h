// Footsteps and the support phases they imply.
//
// Convention (used by the planner, the plant and both controllers):
//  * steps[0] and steps[1] are the two feet on the ground at the start; the
//    walk starts in double support. steps[0].t_impact_s is the start of the
//    walk; steps[j].t_impact_s (j ≥ 1) is when foot j lands, increasing in j.
//  * Between impacts j and j+1 (j ≥ 1), foot j is the stance foot. The
//    single support of foot j is [t_j + f·Δ_j, t_{j+1} − f·Δ_j] with
//    Δ_j = t_{j+1} − t_j and f = double_support_fraction; around each impact
//    j ≥ 2 the double support [t_j − f·Δ_{j−1}, t_j + f·Δ_j] has both feet
//    j−1 and j as support. Before the first single support (t < t_1 + f·Δ_1)
//    both initial feet support; after the last impact t_{N−1}, both last feet
//    do, for ever.
//  * Feet alternate; foot j's yaw is the orientation of its rectangle.
#ifndef STEPLAB_WALK_FOOTSTEP_PLAN_H_
#define STEPLAB_WALK_FOOTSTEP_PLAN_H_

#include <Eigen/Dense>
#include <vector>

namespace steplab::walk {

enum class Foot { kLeft, kRight };
inline char FootLetter(Foot f) { return f == Foot::kLeft ? 'L' : 'R'; }
inline Foot Other(Foot f) { return f == Foot::kLeft ? Foot::kRight : Foot::kLeft; }

struct Footstep {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // centre of the foot [m]
  double yaw_rad = 0.0;
  Foot foot = Foot::kLeft;
  double t_impact_s = 0.0;
};

struct FootstepPlan {
  std::vector<Footstep> steps;
  double double_support_fraction = 0.2;
  int size() const { return static_cast<int>(steps.size()); }
};

// What supports the robot at time t.
struct SupportPhase {
  bool double_support = true;
  int stance = 0;     // single support: the stance foot's index
  int from = 0;       // double support: the two feet, from → to (to = from+1)
  int to = 1;
  double lambda = 0;  // double support: fraction elapsed in [0, 1] (0 at the
                      // final, unending double support)
  double t_begin_s = 0, t_end_s = 0;  // the phase's interval (t_end may be +inf)
};

// Phase at time t under the convention above. Requires plan.size() ≥ 2.
SupportPhase PhaseAt(const FootstepPlan& plan, double t_s);

// Index of the last footstep that has landed at time t (≥ 1 once the walk
// has started; 1 until the second impact).
int LastLandedStep(const FootstepPlan& plan, double t_s);

}  // namespace steplab::walk

#endif  // STEPLAB_WALK_FOOTSTEP_PLAN_H_
