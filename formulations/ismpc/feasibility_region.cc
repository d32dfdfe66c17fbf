#include "ismpc/feasibility_region.h"

#include <cmath>

namespace steplab::ismpc {

Eigen::Vector2d BoxHalfExtent(double yaw_rad, double d_x_m, double d_y_m) {
  const double c = std::abs(std::cos(yaw_rad)), s = std::abs(std::sin(yaw_rad));
  return {0.5 * (c * d_x_m + s * d_y_m), 0.5 * (s * d_x_m + c * d_y_m)};
}

FeasibilityRegion ComputeFeasibilityRegion(const HorizonLayout& layout,
                                           const walk::FootstepPlan& plan,
                                           const StabilityConstraint& stability,
                                           const Eigen::Vector2d& zmp) {
  const int C = layout.control_samples();
  const double delta = layout.delta_s();
  const Eigen::VectorXd& c = stability.coefficients();
  Eigen::Vector2d upper = -c[0] * zmp / delta + stability.tail_sum().b;
  Eigen::Vector2d lower = upper;
  Eigen::Vector2d h = Eigen::Vector2d::Zero();
  for (int i = 1; i <= C; ++i) {
    const double w = (c[i - 1] - (i < C ? c[i] : 0.0)) / delta;
    const SampleSupport& s = layout.sample(i);
    const Eigen::Vector2d centre = SupportCentre(plan, s);
    const SampleSupport& before = layout.sample(i - 1);
    if (i == 1 || s.yaw_rad != before.yaw_rad || s.half_extent != before.half_extent) {
      h = BoxHalfExtent(s.yaw_rad, 2.0 * s.half_extent.x(), 2.0 * s.half_extent.y());
    }  // else the previous sample's box: no trigonometry
    // w_i ≥ 0 for the tails of this library; the sign test keeps it general.
    const Eigen::Vector2d hi = centre + (w >= 0 ? h : Eigen::Vector2d(-h));
    const Eigen::Vector2d lo = centre - (w >= 0 ? h : Eigen::Vector2d(-h));
    upper += w * hi;
    lower += w * lo;
  }
  FeasibilityRegion region;
  region.max = zmp + upper / stability.gain();
  region.min = zmp + lower / stability.gain();
  return region;
}

}  // namespace steplab::ismpc
