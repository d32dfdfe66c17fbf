// What to plan: where the walk starts and ends and how many steps it takes.
#ifndef STEPLAB_FOOTSTEPS_WALK_REQUEST_H_
#define STEPLAB_FOOTSTEPS_WALK_REQUEST_H_

#include <Eigen/Dense>

namespace steplab::footsteps {

struct WalkRequest {
  Eigen::Vector2d start = Eigen::Vector2d::Zero();   // midpoint of the two initial feet [m]
  double start_yaw_rad = 0.0;                        // heading of the initial feet
  Eigen::Vector2d goal = Eigen::Vector2d(1.0, 0.0);  // where the unicycle ends [m]
  // Footsteps after the two initial feet. 0: walk until the feet stand side by
  // side at the goal. N > 0: exactly N steps, fewer only if the feet close at
  // the goal earlier.
  int num_steps = 0;
  double t_start_s = 0.0;  // time of the two initial feet (steps[0], steps[1])
};

}  // namespace steplab::footsteps

#endif  // STEPLAB_FOOTSTEPS_WALK_REQUEST_H_
