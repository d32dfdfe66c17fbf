// The per-tick log of a closed-loop run, preallocated for the whole run so
// that appending a row never allocates. Row k describes tick k: the state at
// its start, the command, the ZMP applied at its start, the mean push force
// over it. Written as log.csv (docs/file-formats.md).
#ifndef STEPLAB_SIM_SIMULATION_LOG_H_
#define STEPLAB_SIM_SIMULATION_LOG_H_

#include <string>
#include <vector>

namespace steplab::sim {

class SimulationLog {
 public:
  // Numeric standard columns, in CSV order (support, solver_status,
  // solver_detail and fallback are stored apart and written after
  // kSolveTimeUs, before the swing-foot columns).
  enum Column {
    kT,
    kComX,
    kComY,
    kComdotX,
    kComdotY,
    kDcmX,
    kDcmY,
    kZmpCmdX,
    kZmpCmdY,
    kZmpX,
    kZmpY,
    kZmpViolationM,
    kPushX,
    kPushY,
    kSolveTimeUs,
    kSwingX,   // swing foot during single support, NaN otherwise [m]
    kSwingY,
    kSwingVx,  // [m/s]
    kSwingVy,
    kNumColumns
  };
  static const char* ColumnName(Column c);

  SimulationLog() = default;
  SimulationLog(int capacity_rows, std::vector<std::string> controller_columns);

  // Appends a row and returns its numeric values: kNumColumns standard ones,
  // then the controller's columns. `solver_status` and `solver_detail` must
  // have static storage. Throws std::length_error when full.
  double* AppendRow(char support, const char* solver_status, const char* solver_detail,
                    bool fallback);

  // Sets the labels of an existing row (the loop learns them after Step).
  void SetRowLabels(int row, char support, const char* solver_status, const char* solver_detail,
                    bool fallback);

  int rows() const { return rows_; }
  int capacity() const { return capacity_; }
  int width() const { return width_; }  // numeric values per row
  const std::vector<std::string>& controller_columns() const { return controller_columns_; }
  double value(int row, int column) const { return data_[row * width_ + column]; }
  const double* row(int r) const { return data_.data() + r * width_; }
  char support(int row) const { return support_[row]; }
  const char* solver_status(int row) const { return status_[row]; }
  const char* solver_detail(int row) const { return detail_[row]; }
  bool fallback(int row) const { return fallback_[row] != 0; }

 private:
  int capacity_ = 0, rows_ = 0, width_ = kNumColumns;
  std::vector<std::string> controller_columns_;
  std::vector<double> data_;
  std::vector<char> support_;
  std::vector<const char*> status_, detail_;
  std::vector<unsigned char> fallback_;
};

}  // namespace steplab::sim

#endif  // STEPLAB_SIM_SIMULATION_LOG_H_
