#include "sim/output_files.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sim/run.h"

namespace steplab::sim {
namespace {

void PutNumber(std::ostream& out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  out << buf;
}

template <typename T>
nlohmann::ordered_json OrNull(const std::optional<T>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

// summary.json's "swing": the limits and what the landed footsteps needed.
nlohmann::ordered_json SwingJson(const SimulationResult& r) {
  int unreached = 0, over_limit = 0;
  double max_error = 0.0, max_needed = 0.0;
  for (const LandedFootstep& l : r.landings) {
    if (!l.reached) ++unreached;
    if (l.needed_speed_mps > r.swing_limits.max_speed_mps) ++over_limit;
    max_error = std::max(max_error, l.landing_error_m());
    max_needed = std::max(max_needed, l.needed_speed_mps);
  }
  nlohmann::ordered_json s;
  s["max_speed_mps"] = r.swing_limits.max_speed_mps;
  s["max_acceleration_mps2"] = r.swing_limits.max_acceleration_mps2;
  s["steps_landed"] = static_cast<int>(r.landings.size());
  s["unreached_steps"] = unreached;
  s["max_landing_error_m"] = max_error;
  s["max_needed_speed_mps"] =
      std::isfinite(max_needed) ? nlohmann::ordered_json(max_needed) : nlohmann::ordered_json();
  s["steps_over_speed_limit"] = over_limit;
  return s;
}

}  // namespace

void WriteLogCsv(std::ostream& out, const SimulationLog& log) {
  using L = SimulationLog;
  const L::Column before_labels[] = {L::kT,       L::kComX,    L::kComY,    L::kComdotX,
                                     L::kComdotY, L::kDcmX,    L::kDcmY,    L::kZmpCmdX,
                                     L::kZmpCmdY, L::kZmpX,    L::kZmpY};
  const L::Column after_support[] = {L::kZmpViolationM, L::kPushX, L::kPushY, L::kSolveTimeUs};
  const L::Column after_labels[] = {L::kSwingX, L::kSwingY, L::kSwingVx, L::kSwingVy};
  for (L::Column c : before_labels) out << L::ColumnName(c) << ',';
  out << "support";
  for (L::Column c : after_support) out << ',' << L::ColumnName(c);
  out << ",solver_status,solver_detail,fallback";
  for (L::Column c : after_labels) out << ',' << L::ColumnName(c);
  for (const std::string& c : log.controller_columns()) out << ',' << c;
  out << '\n';
  for (int r = 0; r < log.rows(); ++r) {
    for (L::Column c : before_labels) {
      PutNumber(out, log.value(r, c));
      out << ',';
    }
    out << log.support(r);
    for (L::Column c : after_support) {
      out << ',';
      PutNumber(out, log.value(r, c));
    }
    out << ',' << log.solver_status(r) << ',' << log.solver_detail(r) << ','
        << (log.fallback(r) ? 1 : 0);
    for (L::Column c : after_labels) {
      out << ',';
      PutNumber(out, log.value(r, c));
    }
    for (int c = L::kNumColumns; c < log.width(); ++c) {
      out << ',';
      PutNumber(out, log.value(r, c));
    }
    out << '\n';
  }
}

void WriteFootstepsCsv(std::ostream& out, const walk::FootstepPlan& nominal,
                       const walk::FootstepPlan& executed,
                       const std::vector<LandedFootstep>& landings) {
  out << "index,foot,x,y,theta,t_impact,plan,commanded_x,commanded_y,reached,swing_duration_s,"
         "needed_swing_speed_mps\n";
  auto rows = [&](const walk::FootstepPlan& plan, const char* name, bool with_landings) {
    for (int j = 0; j < plan.size(); ++j) {
      const walk::Footstep& s = plan.steps[j];
      out << j << ',' << walk::FootLetter(s.foot) << ',';
      PutNumber(out, s.position.x());
      out << ',';
      PutNumber(out, s.position.y());
      out << ',';
      PutNumber(out, s.yaw_rad);
      out << ',';
      PutNumber(out, s.t_impact_s);
      out << ',' << name;
      const LandedFootstep* l = nullptr;
      for (const LandedFootstep& c : landings) {
        if (with_landings && c.index == j) l = &c;
      }
      if (l == nullptr) {
        out << ",,,,,\n";
        continue;
      }
      out << ',';
      PutNumber(out, l->commanded.x());
      out << ',';
      PutNumber(out, l->commanded.y());
      out << ',' << (l->reached ? 1 : 0) << ',';
      PutNumber(out, l->swing_duration_s);
      out << ',';
      PutNumber(out, l->needed_speed_mps);
      out << '\n';
    }
  };
  rows(nominal, "nominal", false);
  rows(executed, "executed", true);
}

void WriteSkeletonCsv(std::ostream& out, const SimulationLog& log, const BodyTrack& track) {
  out << 't';
  for (const std::string& p : track.points) out << ',' << p << "_x," << p << "_y," << p << "_z";
  out << '\n';
  const int width = 3 * static_cast<int>(track.points.size());
  // One row per log row (the state at the tick's start).
  const int rows = std::min(track.rows, log.rows());
  for (int r = 0; r < rows; ++r) {
    PutNumber(out, log.value(r, SimulationLog::kT));
    for (int i = 0; i < width; ++i) {
      out << ',';
      PutNumber(out, track.xyz[static_cast<size_t>(r) * width + i]);
    }
    out << '\n';
  }
}

nlohmann::ordered_json SummaryJson(const RunReport& report) {
  const SimulationResult& r = report.result;
  nlohmann::ordered_json j;
  j["scenario"] = {{"file", report.scenario_file}, {"name", report.scenario_name}};
  j["controller"] = report.controller;
  j["tail"] = OrNull(report.tail);
  j["formulation"] = OrNull(report.formulation);
  j["solver"] = OrNull(report.solver);
  j["solver_backends"] = report.solver_backends;
  j["plant"] = scenario::ToString(report.plant);
  nlohmann::ordered_json push;
  push["force_n"] = report.push.force_n;
  push["direction"] = OrNull(report.push.direction);
  push["step"] = OrNull(report.push.step);
  push["offset_s"] = OrNull(report.push.offset_s);
  push["duration_s"] = report.push.duration_s;
  push["t_start_s"] = OrNull(report.push.t_start_s);
  j["push"] = push;
  j["recovered"] = r.verdict.recovered;
  j["fell"] = r.verdict.fell;
  nlohmann::ordered_json criteria;
  criteria["capture"] = r.verdict.capture;
  criteria["vrp_feasible"] = r.verdict.vrp_feasible;
  criteria["reachable"] = r.verdict.reachable;
  criteria["recovered_strict"] = r.verdict.recovered_strict;
  j["criteria"] = criteria;
  j["vrp_tolerance_m"] = r.vrp_tolerance_m;
  j["max_zmp_violation_m"] = r.max_zmp_violation_m;
  j["swing"] = SwingJson(r);
  j["steps_adapted"] = r.plan_change.steps_adapted;
  j["max_step_change_m"] = r.plan_change.max_step_change_m;
  j["max_timing_change_s"] = r.plan_change.max_timing_change_s;
  nlohmann::ordered_json times;
  if (r.solve_time.count > 0) {
    times["median"] = r.solve_time.median_us;
    times["p90"] = r.solve_time.p90_us;
    times["p99"] = r.solve_time.p99_us;
    times["max"] = r.solve_time.max_us;
  } else {
    times["median"] = times["p90"] = times["p99"] = times["max"] = nullptr;
  }
  j["solve_time_us"] = times;
  j["ticks"] = r.ticks;
  j["wall_time_s"] = r.wall_time_s;
  j["qp_failures"] = r.qp_failures;
  j["fallback_ticks"] = r.fallback_ticks;
  if (r.multibody.present) {
    const MultibodyStats& m = r.multibody;
    nlohmann::ordered_json mb;
    mb["model_file"] = m.model_file;
    mb["physics_timestep_s"] = m.physics_timestep_s;
    mb["fell_reason"] = m.fell_reason.empty() ? nlohmann::ordered_json(nullptr)
                                              : nlohmann::ordered_json(m.fell_reason);
    mb["wbc_solves"] = m.wbc_solves;
    mb["wbc_failures"] = m.wbc_failures;
    mb["first_wbc_failure"] = m.first_wbc_failure.empty()
                                  ? nlohmann::ordered_json(nullptr)
                                  : nlohmann::ordered_json(m.first_wbc_failure);
    mb["wbc_time_us"] = {{"median", m.wbc_time.median_us}, {"p90", m.wbc_time.p90_us},
                         {"p99", m.wbc_time.p99_us}, {"max", m.wbc_time.max_us}};
    mb["max_torque_ratio"] = m.max_torque_ratio;
    mb["max_torso_tilt_deg"] = m.max_torso_tilt_deg;
    mb["max_foot_slip_m"] = m.max_foot_slip_m;
    mb["com_acceleration_error_mps2"] = {{"median", m.com_acc_error_median_mps2},
                                         {"p90", m.com_acc_error_p90_mps2},
                                         {"max", m.com_acc_error_max_mps2}};
    mb["max_touchdown_position_error_m"] = m.max_touchdown_position_error_m;
    mb["max_touchdown_time_error_s"] = m.max_touchdown_time_error_s;
    j["multibody"] = mb;
  }
  const auto or_null = [](const std::string& v) {
    return v.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(v);
  };
  j["steplab"] = {{"version", or_null(report.steplab_version)},
                  {"git_commit", or_null(report.steplab_commit)}};
  return j;
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(tmp + ": cannot create (" + std::strerror(errno) + ")");
    out << content;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw std::runtime_error(tmp + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename into place (" + why + ")");
  }
}

void WriteRunOutputs(const std::string& dir, const RunReport& report) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw std::runtime_error(dir + ": cannot create the output directory (" + ec.message() + ")");
  }
  std::ostringstream log, steps;
  WriteLogCsv(log, report.result.log);
  WriteFootstepsCsv(steps, report.result.nominal, report.result.executed,
                    report.result.landings);
  WriteFileAtomically(dir + "/log.csv", log.str());
  WriteFileAtomically(dir + "/footsteps.csv", steps.str());
  if (report.result.skeleton.rows > 0) {
    std::ostringstream skeleton;
    WriteSkeletonCsv(skeleton, report.result.log, report.result.skeleton);
    WriteFileAtomically(dir + "/skeleton.csv", skeleton.str());
  }
  WriteFileAtomically(dir + "/summary.json", SummaryJson(report).dump(2) + "\n");
}

}  // namespace steplab::sim
