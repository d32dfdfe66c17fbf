// The unicycle of [UNICYCLE] (Dafarra et al. IROS 2018, seed §2.1.1): state
// (x, y, θ), inputs (v, ω). The point p = (x, y) + d(cos θ, sin θ), displaced d
// ahead of it, tracks a reference point moving at constant speed along the
// segment from p(t0) to goal + d·u (u: unit vector start → goal), then
// standing still:
//   w = ṗ_ref + k (p_ref − p),   [v, d·ω]ᵀ = R(θ)ᵀ w.
// Integrated with RK4 (10 substeps per sample) and sampled every dT; after the
// arrival sample the trajectory is padded with copies of the final pose.
//
// Between samples the trajectory is the cubic Hermite interpolant of the
// sampled poses and rates (C¹ in t), so that a foot is a smooth function of its
// impact time (used by the timing optimizers). At the samples it is exact.
#ifndef STEPLAB_FOOTSTEPS_UNICYCLE_TRAJECTORY_H_
#define STEPLAB_FOOTSTEPS_UNICYCLE_TRAJECTORY_H_

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "footsteps/planner_settings.h"

namespace steplab::footsteps {

// The most samples a trajectory may have: (walk length / cruise_speed +
// padding) / sample_time. A run lasts at most 3600 s (timing.duration_s) and
// the walk it follows at most that long; at the default dT of 0.01 s that is
// 360 000 samples, so 1e6 (the control loop's own cap of 1e6 ticks, 48 MB of
// poses and rates) covers every walk a run can execute. Beyond it the
// settings (a crawl of 1e-6 m/s, a dT of 1e-7 s) would take minutes and
// gigabytes before the first footstep is chosen: they are refused instead.
inline constexpr double kMaxTrajectorySamples = 1e6;

class UnicycleTrajectory {
 public:
  // Throws scenario::InputError when the goal is (within 1 mm) the start, or
  // when the trajectory would need more than kMaxTrajectorySamples samples.
  // `padding_s`: how long the final pose is held after arrival.
  static UnicycleTrajectory Simulate(const Eigen::Vector2d& start, double start_yaw_rad,
                                     double t0_s, const Eigen::Vector2d& goal,
                                     const PlannerSettings& settings, double padding_s);

  int num_samples() const { return static_cast<int>(pose_.size()); }
  double t0_s() const { return t0_s_; }
  double dt_s() const { return dt_s_; }
  double time(int k) const { return t0_s_ + k * dt_s_; }
  // (x, y, θ) and its time derivative at sample k.
  const Eigen::Vector3d& pose(int k) const { return pose_[k]; }
  const Eigen::Vector3d& rate(int k) const { return rate_[k]; }
  // First sample at which the reference has stopped at the goal: from then on
  // the unicycle stands still.
  int arrival_index() const { return arrival_index_; }
  double arrival_time_s() const { return time(arrival_index_); }

  // Interval [k, k+1] holding time t (clamped to the trajectory).
  int IntervalIndex(double t_s) const {
    const int k = static_cast<int>(std::floor((t_s - t0_s_) / dt_s_));
    return k < 0 ? 0 : (k > num_samples() - 2 ? num_samples() - 2 : k);
  }

  // Hermite interpolation on interval k (from IntervalIndex(value of t)); T is
  // double or a ceres::Jet. Outside the trajectory the end pose is held.
  template <typename T>
  void Interpolate(int k, const T& t_s, T pose_out[3]) const {
    T s = (t_s - T(time(k))) / T(dt_s_);
    if (s < T(0.0)) s = T(0.0) * s;  // before t0: hold the first pose
    if (s > T(1.0)) s = T(1.0) + T(0.0) * s;
    const T s2 = s * s, s3 = s2 * s;
    const T h00 = T(2.0) * s3 - T(3.0) * s2 + T(1.0);
    const T h10 = s3 - T(2.0) * s2 + s;
    const T h01 = T(-2.0) * s3 + T(3.0) * s2;
    const T h11 = s3 - s2;
    for (int i = 0; i < 3; ++i) {
      pose_out[i] = h00 * pose_[k][i] + h10 * (dt_s_ * rate_[k][i]) + h01 * pose_[k + 1][i] +
                    h11 * (dt_s_ * rate_[k + 1][i]);
    }
  }
  Eigen::Vector3d PoseAt(double t_s) const {
    double out[3];
    Interpolate(IntervalIndex(t_s), t_s, out);
    return {out[0], out[1], out[2]};
  }

 private:
  double t0_s_ = 0, dt_s_ = 0.01;
  std::vector<Eigen::Vector3d> pose_, rate_;
  int arrival_index_ = 0;
};

// Foot placed at unicycle pose (x, y, θ) (seed Eq. 1): centre ± R(θ)(0, ℓ/2),
// + for the left foot; yaw θ.
template <typename T>
void FootFromPose(const T pose[3], bool left, double ell_m, T foot_out[3]) {
  using std::cos;
  using std::sin;
  const T half = T(left ? 0.5 * ell_m : -0.5 * ell_m);
  foot_out[0] = pose[0] - sin(pose[2]) * half;
  foot_out[1] = pose[1] + cos(pose[2]) * half;
  foot_out[2] = pose[2];
}

}  // namespace steplab::footsteps

#endif  // STEPLAB_FOOTSTEPS_UNICYCLE_TRAJECTORY_H_
