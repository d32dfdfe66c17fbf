// The seed's replanning rule (seed §2.3; formulations.md §3): the DCM
// reference is regenerated from the adapted step on when the step adapter's
// solution moved the next footstep or its end-of-step DCM by more than
// footstep_m / dcm_eos_m, or the next impact by more than impact_s, with
// respect to the plan the reference currently follows. Smaller changes are
// left to the simplified model control's feedback.
#ifndef STEPLAB_DCM_REPLANNING_RULE_H_
#define STEPLAB_DCM_REPLANNING_RULE_H_

#include <Eigen/Dense>
#include <string>

namespace steplab::dcm {

struct ReplanThresholds {
  double footstep_m = 0.01;
  double dcm_eos_m = 0.01;
  double impact_s = 0.01;
};

// Throws std::invalid_argument unless every threshold is finite and ≥ 0.
void ValidateReplanThresholds(const ReplanThresholds& t, const std::string& where = "replanning");

// What changed, and whether that calls for a replan (strictly greater than a
// threshold: a change equal to it does not).
struct ReplanDecision {
  bool replan = false;
  double footstep_change_m = 0;  // ‖r_T − r_planned‖
  double dcm_eos_change_m = 0;   // ‖ξ^eos − ξ^eos_planned‖
  double impact_change_s = 0;    // |t_impact − t_impact,planned|
};

ReplanDecision DecideReplan(const ReplanThresholds& thresholds,
                            const Eigen::Vector2d& planned_step, const Eigen::Vector2d& new_step,
                            const Eigen::Vector2d& planned_dcm_eos,
                            const Eigen::Vector2d& new_dcm_eos, double planned_impact_s,
                            double new_impact_s);

}  // namespace steplab::dcm

#endif  // STEPLAB_DCM_REPLANNING_RULE_H_
