#include "footsteps/unicycle_trajectory.h"

#include <sstream>

#include "scenario/input_error.h"

namespace steplab::footsteps {

namespace {

// The closed-loop unicycle: reference point from p0 along `direction` for
// `length` at `speed`, then still.
struct ClosedLoop {
  Eigen::Vector2d p0, direction;
  double length_m, speed_mps, gain, d_m, t0_s;

  Eigen::Vector3d Rate(double t_s, const Eigen::Vector3d& q) const {
    const double s = speed_mps * (t_s - t0_s);
    const bool moving = s < length_m;
    const Eigen::Vector2d p_ref = p0 + direction * (moving ? s : length_m);
    const Eigen::Vector2d pdot_ref =
        moving ? Eigen::Vector2d(direction * speed_mps) : Eigen::Vector2d::Zero();
    const double c = std::cos(q[2]), sn = std::sin(q[2]);
    const Eigen::Vector2d p(q[0] + d_m * c, q[1] + d_m * sn);
    const Eigen::Vector2d w = pdot_ref + gain * (p_ref - p);
    const double v = c * w[0] + sn * w[1];
    const double omega = (-sn * w[0] + c * w[1]) / d_m;
    return {v * c, v * sn, omega};
  }
};

}  // namespace

UnicycleTrajectory UnicycleTrajectory::Simulate(const Eigen::Vector2d& start, double start_yaw_rad,
                                                double t0_s, const Eigen::Vector2d& goal,
                                                const PlannerSettings& settings, double padding_s) {
  const Eigen::Vector2d to_goal = goal - start;
  if (to_goal.norm() < 1e-3) {
    std::ostringstream msg;
    msg << "walk.goal: expected a goal at least 1 mm from the start (" << start.x() << ", "
        << start.y() << "), got (" << goal.x() << ", " << goal.y() << ")";
    throw scenario::InputError(msg.str());
  }
  const double d = settings.displacement_m;
  const Eigen::Vector2d u = to_goal.normalized();
  ClosedLoop loop;
  loop.p0 = start + d * Eigen::Vector2d(std::cos(start_yaw_rad), std::sin(start_yaw_rad));
  const Eigen::Vector2d p_goal = goal + d * u;
  loop.length_m = (p_goal - loop.p0).norm();
  loop.direction = (p_goal - loop.p0) / loop.length_m;
  loop.speed_mps = settings.cruise_speed_mps;
  loop.gain = settings.feedback_gain;
  loop.d_m = d;
  loop.t0_s = t0_s;

  UnicycleTrajectory traj;
  traj.t0_s_ = t0_s;
  traj.dt_s_ = settings.sample_time_s;
  const double dt = traj.dt_s_;
  const double t_stop_s = t0_s + loop.length_m / loop.speed_mps;
  // Counted in double first: a crawl or a tiny dT overflows an int.
  const double arrival_samples = std::ceil((t_stop_s - t0_s) / dt - 1e-9);
  const double padding_samples = std::ceil(padding_s / dt) + 2;
  if (!(arrival_samples + padding_samples + 1 <= kMaxTrajectorySamples)) {
    std::ostringstream msg;
    msg.precision(6);
    msg << "planner: expected a unicycle trajectory of at most " << kMaxTrajectorySamples
        << " samples ((walk length / cruise_speed + padding) / sample_time), got "
        << arrival_samples + padding_samples + 1 << " (a " << loop.length_m << " m walk at "
        << "cruise_speed " << loop.speed_mps << " m/s sampled every sample_time " << dt
        << " s); raise planner.cruise_speed or planner.sample_time";
    throw scenario::InputError(msg.str());
  }
  const int arrival = static_cast<int>(arrival_samples);
  const int padding = static_cast<int>(padding_samples);
  const int total = arrival + padding + 1;
  traj.pose_.reserve(total);
  traj.rate_.reserve(total);

  Eigen::Vector3d q(start.x(), start.y(), start_yaw_rad);
  constexpr int kSubsteps = 10;
  for (int k = 0; k <= arrival; ++k) {
    const double t = t0_s + k * dt;
    traj.pose_.push_back(q);
    // The rate at the arrival sample is the still one (right limit).
    traj.rate_.push_back(k == arrival ? Eigen::Vector3d::Zero() : loop.Rate(t, q));
    if (k == arrival) break;
    // RK4, with the substep boundaries splitting the reference's stop.
    const double h = dt / kSubsteps;
    for (int i = 0; i < kSubsteps; ++i) {
      const double ti = t + i * h;
      const Eigen::Vector3d k1 = loop.Rate(ti, q);
      const Eigen::Vector3d k2 = loop.Rate(ti + 0.5 * h, q + 0.5 * h * k1);
      const Eigen::Vector3d k3 = loop.Rate(ti + 0.5 * h, q + 0.5 * h * k2);
      const Eigen::Vector3d k4 = loop.Rate(ti + h, q + h * k3);
      q += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
  }
  traj.arrival_index_ = arrival;
  for (int k = 0; k < padding; ++k) {
    traj.pose_.push_back(q);
    traj.rate_.push_back(Eigen::Vector3d::Zero());
  }
  return traj;
}

}  // namespace steplab::footsteps
