#include "sim/verdict.h"

#include <cmath>
#include <sstream>

namespace steplab::sim {

double MaxStepReach(const walk::RobotParams& robot) {
  return std::hypot(0.5 * robot.d_ax_m, robot.ell_m + 0.5 * robot.d_ay_m);
}

double CaptureDistance(const walk::RobotParams& robot, int n_steps) {
  const double q = std::exp(-robot.eta() * robot.t_min_s);
  const double reach = MaxStepReach(robot);
  if (n_steps <= 0) return reach * q / (1.0 - q);
  double d = 0.0, qi = 1.0;
  for (int i = 1; i <= n_steps; ++i) {
    qi *= q;
    d += reach * qi;
  }
  return d;
}

RecoveryJudge::RecoveryJudge(const walk::RobotParams& robot, const scenario::VerdictSpec& spec)
    : robot_(robot), spec_(spec), capture_distance_m_(CaptureDistance(robot, spec.capture_steps)) {}

bool RecoveryJudge::Falls(const Eigen::Vector2d& dcm, const walk::ConvexPolygon& support) const {
  return !(walk::SignedDistance(support, dcm) <= capture_distance_m_);  // NaN falls too
}

Verdict RecoveryJudge::Judge(const SimulationLog& log, const walk::FootstepPlan& executed,
                             double fell_at_s, const std::vector<LandedFootstep>& landings,
                             const EndState* end) const {
  Verdict v;
  const bool judged = JudgeCapture(log, executed, fell_at_s, end, &v);
  v.capture = v.recovered;
  v.capture_reason = v.recovered ? "" : v.detail;
  if (!judged) {  // fallen or undecided: no criterion holds, for the same reason
    v.vrp_feasible_reason = v.reachable_reason = v.recovered_strict_reason = v.detail;
    return v;
  }
  v.vrp_feasible = true;
  for (int r = 0; r < log.rows(); ++r) {
    const double violation = log.value(r, SimulationLog::kZmpViolationM);
    if (!(violation <= spec_.vrp_tolerance_m)) {
      std::ostringstream why;
      why << "VRP infeasible: at t = " << log.value(r, SimulationLog::kT)
          << " s the commanded ZMP is " << violation
          << " m outside the support polygon (tolerance " << spec_.vrp_tolerance_m << " m)";
      v.vrp_feasible = false;
      v.vrp_feasible_reason = why.str();
      break;
    }
  }
  v.reachable = true;
  for (const LandedFootstep& l : landings) {
    if (l.reached) continue;
    std::ostringstream why;
    why << "unreachable: footstep " << l.index << " landed " << l.landing_error_m()
        << " m from its target at t = " << l.t_touch_down_s << " s (a "
        << l.swing_duration_s << " s swing needs a peak speed of at least "
        << l.needed_speed_mps << " m/s)";
    v.reachable = false;
    v.reachable_reason = why.str();
    break;
  }
  v.recovered_strict = v.capture && v.vrp_feasible && v.reachable;
  if (!v.recovered_strict) {
    v.recovered_strict_reason =
        !v.capture ? v.capture_reason : !v.vrp_feasible ? v.vrp_feasible_reason
                                                        : v.reachable_reason;
  }
  return v;
}

bool RecoveryJudge::JudgeCapture(const SimulationLog& log, const walk::FootstepPlan& executed,
                                 double fell_at_s, const EndState* end, Verdict* out) const {
  Verdict& v = *out;
  std::ostringstream why;
  // A non-finite state is a fall whatever the caller saw (Simulate stops at
  // it; a log judged on its own may not have).
  if (std::isnan(fell_at_s)) {
    for (int r = 0; r < log.rows(); ++r) {
      bool finite = true;
      for (int c : {SimulationLog::kComX, SimulationLog::kComY, SimulationLog::kComdotX,
                    SimulationLog::kComdotY, SimulationLog::kDcmX, SimulationLog::kDcmY}) {
        finite = finite && std::isfinite(log.value(r, c));
      }
      if (!finite) {
        fell_at_s = log.value(r, SimulationLog::kT);
        break;
      }
    }
    if (std::isnan(fell_at_s) && end != nullptr && !end->finite()) fell_at_s = end->t_s;
  }
  if (!std::isnan(fell_at_s)) {
    v.fell = true;
    v.t_fell_s = fell_at_s;
    why << "fell at t = " << fell_at_s << " s: the DCM left the capture region (farther than "
        << capture_distance_m_ << " m from the support polygon, or not finite)";
    v.detail = why.str();
    return false;
  }
  if (log.rows() == 0 || executed.size() < 2) {
    v.detail = "no ticks were simulated";
    return false;
  }
  const double t_last = executed.steps.back().t_impact_s;
  const double t_settled = t_last + spec_.settle_time_s;
  const int last = log.rows() - 1;
  const double t_end = end != nullptr ? end->t_s : log.value(last, SimulationLog::kT);
  if (t_end < t_settled - 1e-9) {
    why << "undecided: the run ends at t = " << t_end
        << " s, before the last impact + settling time (" << t_last << " + " << spec_.settle_time_s
        << " s)";
    v.detail = why.str();
    return false;
  }
  const int n = executed.size();
  const walk::ConvexPolygon final_support =
      walk::HullOfFeet(executed.steps[n - 2], executed.steps[n - 1], robot_.d_zx_m, robot_.d_zy_m);
  for (int r = 0; r <= last; ++r) {
    if (log.value(r, SimulationLog::kT) < t_settled - 1e-9) continue;
    const Eigen::Vector2d dcm(log.value(r, SimulationLog::kDcmX),
                              log.value(r, SimulationLog::kDcmY));
    const double d = walk::SignedDistance(final_support, dcm);
    if (!(d <= 1e-9)) {
      why << "not recovered: at t = " << log.value(r, SimulationLog::kT) << " s the DCM is "
          << d << " m outside the final support polygon";
      v.detail = why.str();
      return true;
    }
  }
  if (end != nullptr) {
    const double d = walk::SignedDistance(final_support, end->dcm);
    if (!(d <= 1e-9)) {
      why << "not recovered: at the end of the run (t = " << end->t_s << " s) the DCM is " << d
          << " m outside the final support polygon";
      v.detail = why.str();
      return true;
    }
  }
  const double speed = end != nullptr ? end->com_velocity.norm()
                                      : std::hypot(log.value(last, SimulationLog::kComdotX),
                                                   log.value(last, SimulationLog::kComdotY));
  if (!(speed < spec_.max_com_speed_mps)) {
    why << "not recovered: the CoM still moves at " << speed << " m/s at the end (limit "
        << spec_.max_com_speed_mps << " m/s)";
    v.detail = why.str();
    return true;
  }
  v.recovered = true;
  why << "recovered: DCM inside the final support polygon from t = " << t_settled
      << " s, CoM speed " << speed << " m/s at the end";
  v.detail = why.str();
  return true;
}

}  // namespace steplab::sim
