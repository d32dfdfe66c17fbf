#include "dcm/vrp_monitor.h"

namespace steplab::dcm {

double VrpMonitor::Record(double t_s, const Eigen::Vector2d& vrp,
                          const walk::ConvexPolygon& support) {
  const double d = walk::SignedDistance(support, vrp);
  VrpMonitorSummary& s = summary_;
  ++s.ticks;
  if (d > 0.0) {
    ++s.ticks_outside;
    s.outside_time_s = s.ticks_outside * period_s_;
    if (s.first_outside_s < 0) s.first_outside_s = t_s;
    s.last_outside_s = t_s;
  }
  if (d > s.max_outside_m) {
    s.max_outside_m = d;
    s.t_max_outside_s = t_s;
  }
  return d;
}

}  // namespace steplab::dcm
