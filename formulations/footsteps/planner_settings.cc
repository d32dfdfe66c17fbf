#include "footsteps/planner_settings.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "scenario/input_error.h"

namespace steplab::footsteps {

const char* ToString(TimingMethod method) {
  switch (method) {
    case TimingMethod::kGreedy:
      return "greedy";
    case TimingMethod::kCeres:
      return "ceres";
    case TimingMethod::kIpopt:
      return "ipopt";
  }
  return "?";
}

TimingMethod ParseTimingMethod(const std::string& name) {
  if (name == "greedy") return TimingMethod::kGreedy;
  if (name == "ceres") return TimingMethod::kCeres;
  if (name == "ipopt") return TimingMethod::kIpopt;
  throw std::invalid_argument("timing method: expected greedy, ceres or ipopt, got \"" + name +
                              "\"");
}

PlannerSettings DefaultPlannerSettings(const walk::RobotParams& robot) {
  PlannerSettings s;
  s.t_min_s = robot.t_min_s;
  s.t_max_s = robot.t_max_s;
  s.ell_m = robot.ell_m;
  s.double_support_fraction = robot.double_support_fraction;
  return s;
}

namespace {

// Checks lo < value < hi (or ≤ when closed) and finiteness.
void CheckRange(const std::string& where, const char* key, double value, double lo, double hi,
                bool open_lo, const char* unit) {
  const bool ok = std::isfinite(value) && (open_lo ? value > lo : value >= lo) && value <= hi;
  if (ok) return;
  std::ostringstream msg;
  msg << where << "." << key << ": expected a value in " << (open_lo ? "(" : "[") << lo << ", "
      << hi << "] " << unit << ", got " << value;
  throw scenario::InputError(msg.str());
}

}  // namespace

void ValidatePlannerSettings(const PlannerSettings& s, const std::string& where) {
  CheckRange(where, "k_t", s.k_t, 0, 1e6, true, "s^2");
  CheckRange(where, "k_x", s.k_x, 0, 1e6, true, "1/m^2");
  CheckRange(where, "sample_time", s.sample_time_s, 0, 1.0, true, "s");
  // Step durations as the robot's (scenario.cc, docs/robustness.md):
  // at least 0.05 s, which also bounds the greedy search's work per walk
  // sample by t_max / t_min <= 200 candidates.
  CheckRange(where, "t_min", s.t_min_s, 0.05, 10.0, false, "s");
  CheckRange(where, "t_max", s.t_max_s, 0.05, 10.0, false, "s");
  CheckRange(where, "d_max", s.d_max_m, 0, 10.0, true, "m");
  CheckRange(where, "theta_max", s.theta_max_rad, 0, M_PI, true, "rad");
  CheckRange(where, "cruise_speed", s.cruise_speed_mps, 0, 10.0, true, "m/s");
  CheckRange(where, "feedback_gain", s.feedback_gain, 0, 100.0, false, "1/s");
  CheckRange(where, "displacement", s.displacement_m, 0, 10.0, true, "m");
  CheckRange(where, "ell", s.ell_m, 0, 10.0, true, "m");
  CheckRange(where, "initial_double_support", s.initial_double_support_s, 0, 10.0, false, "s");
  CheckRange(where, "double_support_fraction", s.double_support_fraction, 0, 0.5, false, "");
  std::ostringstream msg;
  if (!(s.t_min_s < s.t_max_s)) {
    msg << where << ".t_min: expected t_min < t_max, got t_min = " << s.t_min_s
        << " s, t_max = " << s.t_max_s << " s";
    throw scenario::InputError(msg.str());
  }
  if (s.sample_time_s > s.t_min_s) {
    msg << where << ".sample_time: expected sample_time <= t_min = " << s.t_min_s << " s, got "
        << s.sample_time_s << " s";
    throw scenario::InputError(msg.str());
  }
  if (s.t_max_s - s.t_min_s < s.sample_time_s) {
    msg << where << ".t_max: expected t_max - t_min >= sample_time = " << s.sample_time_s
        << " s (at least two samples per step window), got t_min = " << s.t_min_s
        << " s, t_max = " << s.t_max_s << " s";
    throw scenario::InputError(msg.str());
  }
}

}  // namespace steplab::footsteps
