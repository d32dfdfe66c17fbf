// VRP feasibility monitor (seed §4.3.1; formulations.md §3): the DCM
// controller has no constraint keeping the commanded VRP inside the support
// polygon, so every tick this records how far outside it lies (the signed
// distance of walk/support_polygon.h: > 0 outside, ≤ 0 inside) and keeps a
// summary over the run. Allocation-free.
#ifndef STEPLAB_DCM_VRP_MONITOR_H_
#define STEPLAB_DCM_VRP_MONITOR_H_

#include <Eigen/Dense>

#include "walk/support_polygon.h"

namespace steplab::dcm {

struct VrpMonitorSummary {
  int ticks = 0;
  int ticks_outside = 0;         // signed distance > 0
  double max_outside_m = 0;      // largest signed distance (0 if always inside)
  double t_max_outside_s = 0;    // when
  double first_outside_s = -1;   // first tick outside (−1: never)
  double last_outside_s = -1;    // last tick outside (−1: never)
  double outside_time_s = 0;     // ticks_outside × period
};

class VrpMonitor {
 public:
  explicit VrpMonitor(double control_period_s = 0.01) : period_s_(control_period_s) {}
  // Signed distance of the commanded VRP to `support` at t [m]; recorded.
  double Record(double t_s, const Eigen::Vector2d& vrp, const walk::ConvexPolygon& support);
  const VrpMonitorSummary& summary() const { return summary_; }
  void Reset() { summary_ = {}; }

 private:
  double period_s_;
  VrpMonitorSummary summary_;
};

}  // namespace steplab::dcm

#endif  // STEPLAB_DCM_VRP_MONITOR_H_
