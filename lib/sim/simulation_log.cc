#include "sim/simulation_log.h"

#include <stdexcept>
#include <utility>

namespace steplab::sim {

const char* SimulationLog::ColumnName(Column c) {
  switch (c) {
    case kT: return "t";
    case kComX: return "com_x";
    case kComY: return "com_y";
    case kComdotX: return "comdot_x";
    case kComdotY: return "comdot_y";
    case kDcmX: return "dcm_x";
    case kDcmY: return "dcm_y";
    case kZmpCmdX: return "zmp_cmd_x";
    case kZmpCmdY: return "zmp_cmd_y";
    case kZmpX: return "zmp_x";
    case kZmpY: return "zmp_y";
    case kZmpViolationM: return "zmp_violation_m";
    case kPushX: return "push_x";
    case kPushY: return "push_y";
    case kSolveTimeUs: return "solve_time_us";
    case kSwingX: return "swing_x";
    case kSwingY: return "swing_y";
    case kSwingVx: return "swing_vx";
    case kSwingVy: return "swing_vy";
    case kNumColumns: break;
  }
  return "?";
}

SimulationLog::SimulationLog(int capacity_rows, std::vector<std::string> controller_columns)
    : capacity_(capacity_rows), controller_columns_(std::move(controller_columns)) {
  if (capacity_rows < 0) throw std::invalid_argument("SimulationLog: negative capacity");
  width_ = kNumColumns + static_cast<int>(controller_columns_.size());
  data_.assign(static_cast<size_t>(capacity_) * width_, 0.0);
  support_.assign(capacity_, 'D');
  status_.assign(capacity_, "");
  detail_.assign(capacity_, "");
  fallback_.assign(capacity_, 0);
}

double* SimulationLog::AppendRow(char support, const char* solver_status,
                                 const char* solver_detail, bool fallback) {
  if (rows_ >= capacity_) throw std::length_error("SimulationLog: the log is full");
  const int r = rows_++;
  support_[r] = support;
  status_[r] = solver_status ? solver_status : "";
  detail_[r] = solver_detail ? solver_detail : "";
  fallback_[r] = fallback ? 1 : 0;
  return data_.data() + static_cast<size_t>(r) * width_;
}

void SimulationLog::SetRowLabels(int row, char support, const char* solver_status,
                                 const char* solver_detail, bool fallback) {
  if (row < 0 || row >= rows_) throw std::out_of_range("SimulationLog: no such row");
  support_[row] = support;
  status_[row] = solver_status ? solver_status : "";
  detail_[row] = solver_detail ? solver_detail : "";
  fallback_[row] = fallback ? 1 : 0;
}

}  // namespace steplab::sim
