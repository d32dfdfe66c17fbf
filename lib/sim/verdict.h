// The recovery verdict of a closed-loop run (docs/plant-and-scenarios.md).
//
// fell: at some tick the DCM lies farther than the capture distance d_N
//   outside the current support polygon. For the LIP with steps of at least
//   T_min and a reach of at most ℓ_max between consecutive feet, the DCM's
//   distance from the support polygon grows at least as e^{ηT} over a step
//   and a step shortens it by at most ℓ_max, so it can be caught in N steps
//   only if it is within d_N = ℓ_max Σ_{i=1..N} e^{−iηT_min} (Koolen et al.'s
//   N-step capture regions, IJRR 2012); N = ∞ gives
//   d_∞ = ℓ_max e^{−ηT_min} / (1 − e^{−ηT_min}). ℓ_max is the farthest foot
//   centre the kinematic box allows: ‖(d_a,x/2, ℓ + d_a,y/2)‖.
// recovered: not fallen, the run lasts at least until the last impact of
//   the executed plan plus settle_time_s, the DCM stays inside the final
//   support polygon (both last feet) at every tick from then on, and the
//   CoM speed at the last tick is below max_com_speed_mps.
#ifndef STEPLAB_SIM_VERDICT_H_
#define STEPLAB_SIM_VERDICT_H_

#include <Eigen/Dense>
#include <string>

#include "scenario/scenario.h"
#include "sim/simulation_log.h"
#include "walk/footstep_plan.h"
#include "walk/robot.h"
#include "walk/support_polygon.h"

namespace steplab::sim {

// ℓ_max of the robot: ‖(d_a,x/2, ℓ + d_a,y/2)‖ [m].
double MaxStepReach(const walk::RobotParams& robot);
// d_N [m]; n_steps = 0 means N = ∞.
double CaptureDistance(const walk::RobotParams& robot, int n_steps);

struct Verdict {
  bool recovered = false;
  bool fell = false;
  double t_fell_s = 0.0;     // when fell
  std::string detail;        // why, in words
};

class RecoveryJudge {
 public:
  RecoveryJudge(const walk::RobotParams& robot, const scenario::VerdictSpec& spec);

  double capture_distance_m() const { return capture_distance_m_; }
  // Per tick: true when the DCM is beyond the capture distance of `support`.
  bool Falls(const Eigen::Vector2d& dcm, const walk::ConvexPolygon& support) const;
  // After the run: the verdict from the log and the executed plan. `fell_at`
  // is the time of the first falling tick, or NaN if none.
  Verdict Judge(const SimulationLog& log, const walk::FootstepPlan& executed,
                double fell_at_s) const;

 private:
  walk::RobotParams robot_;
  scenario::VerdictSpec spec_;
  double capture_distance_m_;
};

}  // namespace steplab::sim

#endif  // STEPLAB_SIM_VERDICT_H_
