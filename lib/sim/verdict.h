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
//   support polygon (both last feet) at every tick from then on and at the
//   end of the last tick, and the CoM speed at the end of the run is below
//   max_com_speed_mps. The state at the end of the last tick counts like
//   any tick's (a push in the final tick is judged), and a non-finite CoM,
//   velocity or DCM at any tick is a fall, never a recovery.
//
// Side by side (docs/plant-and-scenarios.md, "The verdicts"), a run is
// "judged" when it did not fall and lasts until the last impact plus
// settle_time_s:
//   capture           = recovered (the LIP's DCM caught by the feet);
//   vrp_feasible      judged, and at every simulated tick the commanded ZMP
//                     (= VRP) segment lies within vrp_tolerance_m of the
//                     support polygon (zmp_violation_m; the seed's §4.3.1);
//   reachable         judged, and every footstep that landed during the run
//                     was reached by the swing foot (sim/swing_foot.h);
//   recovered_strict  all three.
#ifndef STEPLAB_SIM_VERDICT_H_
#define STEPLAB_SIM_VERDICT_H_

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "scenario/scenario.h"
#include "sim/simulation_log.h"
#include "sim/swing_foot.h"
#include "walk/footstep_plan.h"
#include "walk/robot.h"
#include "walk/support_polygon.h"

namespace steplab::sim {

// ℓ_max of the robot: ‖(d_a,x/2, ℓ + d_a,y/2)‖ [m].
double MaxStepReach(const walk::RobotParams& robot);
// d_N [m]; n_steps = 0 means N = ∞.
double CaptureDistance(const walk::RobotParams& robot, int n_steps);

// The plant state at the end of the last simulated tick: the log's rows hold
// the state at the start of each tick, so without it the last tick's effect
// would go unjudged.
struct EndState {
  double t_s = 0.0;
  Eigen::Vector2d com = Eigen::Vector2d::Zero();
  Eigen::Vector2d com_velocity = Eigen::Vector2d::Zero();
  Eigen::Vector2d dcm = Eigen::Vector2d::Zero();
  bool finite() const { return com.allFinite() && com_velocity.allFinite() && dcm.allFinite(); }
};

struct Verdict {
  bool recovered = false;
  bool fell = false;
  double t_fell_s = 0.0;     // when fell
  std::string detail;        // why, in words (of recovered / fell)
  // The criteria side by side; each *_reason says why when false ("" when true).
  bool capture = false;  // = recovered
  bool vrp_feasible = false;
  bool reachable = false;
  bool recovered_strict = false;
  std::string capture_reason, vrp_feasible_reason, reachable_reason, recovered_strict_reason;
};

class RecoveryJudge {
 public:
  RecoveryJudge(const walk::RobotParams& robot, const scenario::VerdictSpec& spec);

  double capture_distance_m() const { return capture_distance_m_; }
  // Per tick: true when the DCM is beyond the capture distance of `support`
  // (a non-finite DCM falls too).
  bool Falls(const Eigen::Vector2d& dcm, const walk::ConvexPolygon& support) const;
  // After the run: the verdict from the log, the executed plan and the
  // footsteps that landed. `fell_at` is the time of the first falling tick,
  // or NaN if none. `end`, when given, is the state after the last tick
  // (Simulate gives it): the run then lasts until end->t_s, and the DCM and
  // CoM speed at the end are judged too.
  Verdict Judge(const SimulationLog& log, const walk::FootstepPlan& executed, double fell_at_s,
                const std::vector<LandedFootstep>& landings = {},
                const EndState* end = nullptr) const;

 private:
  walk::RobotParams robot_;
  scenario::VerdictSpec spec_;
  double capture_distance_m_;

  // recovered / fell and detail; returns whether the run is judged.
  bool JudgeCapture(const SimulationLog& log, const walk::FootstepPlan& executed, double fell_at_s,
                    const EndState* end, Verdict* v) const;
};

}  // namespace steplab::sim

#endif  // STEPLAB_SIM_VERDICT_H_
