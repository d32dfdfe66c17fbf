#include "dcm/replanning_rule.h"

#include <cmath>
#include <stdexcept>

namespace steplab::dcm {

void ValidateReplanThresholds(const ReplanThresholds& t, const std::string& where) {
  auto check = [&](double v, const char* name) {
    if (!std::isfinite(v) || v < 0.0) {
      throw std::invalid_argument(where + ": " + name + " must be finite and >= 0, got " +
                                  std::to_string(v));
    }
  };
  check(t.footstep_m, "footstep_m");
  check(t.dcm_eos_m, "dcm_eos_m");
  check(t.impact_s, "impact_s");
}

ReplanDecision DecideReplan(const ReplanThresholds& thresholds,
                            const Eigen::Vector2d& planned_step, const Eigen::Vector2d& new_step,
                            const Eigen::Vector2d& planned_dcm_eos,
                            const Eigen::Vector2d& new_dcm_eos, double planned_impact_s,
                            double new_impact_s) {
  ReplanDecision d;
  d.footstep_change_m = (new_step - planned_step).norm();
  d.dcm_eos_change_m = (new_dcm_eos - planned_dcm_eos).norm();
  d.impact_change_s = std::abs(new_impact_s - planned_impact_s);
  d.replan = d.footstep_change_m > thresholds.footstep_m ||
             d.dcm_eos_change_m > thresholds.dcm_eos_m ||
             d.impact_change_s > thresholds.impact_s;
  return d;
}

}  // namespace steplab::dcm
