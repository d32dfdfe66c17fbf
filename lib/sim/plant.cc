#include "sim/plant.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "lip/dcm.h"

namespace steplab::sim {

LipPlant::LipPlant(const walk::RobotParams& robot, PlantMode mode, double control_period_s,
                   lip::PushSchedule pushes)
    : mode_(mode),
      mass_kg_(robot.mass_kg),
      eta_(robot.eta()),
      dt_s_(control_period_s),
      pushes_(std::move(pushes)) {
  if (!(std::isfinite(dt_s_) && dt_s_ > 0)) {
    throw std::invalid_argument("LipPlant: the control period must be finite and > 0");
  }
  if (!(std::isfinite(mass_kg_) && mass_kg_ > 0)) {
    throw std::invalid_argument("LipPlant: the mass must be finite and > 0");
  }
  tick_ = lip::DiscretizeZmpVelocity(eta_, dt_s_);  // checks eta
  Reset(0.0, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
}

void LipPlant::Reset(double t_s, const Eigen::Vector2d& com, const Eigen::Vector2d& com_velocity,
                     const Eigen::Vector2d& zmp) {
  t0_s_ = t_s;
  tick_index_ = 0;
  x_ << com.x(), com_velocity.x(), zmp.x();
  y_ << com.y(), com_velocity.y(), zmp.y();
  state_.t_s = t_s;
  state_.com = com;
  state_.com_velocity = com_velocity;
  state_.zmp = zmp;
  state_.dcm = lip::Dcm(com, com_velocity, eta_);
}

void LipPlant::Integrate(const lip::ZmpVelocityLip& d,
                         const Eigen::Vector2d& u, const Eigen::Vector2d& accel) {
  x_ = d.A * x_ + d.B * u.x() + d.E * accel.x();
  y_ = d.A * y_ + d.B * u.y() + d.E * accel.y();
}

TickResult LipPlant::Step(const ControlCommand& command, const walk::ConvexPolygon& support) {
  const double t0 = t0_s_ + static_cast<double>(tick_index_) * dt_s_;
  const double t1 = t0_s_ + static_cast<double>(tick_index_ + 1) * dt_s_;
  TickResult r;
  const Eigen::Vector2d cmd_begin = command.zmp;
  const Eigen::Vector2d cmd_end = command.zmp + command.zmp_velocity * dt_s_;
  r.zmp_violation_m = std::max({0.0, walk::SignedDistance(support, cmd_begin),
                                walk::SignedDistance(support, cmd_end)});
  Eigen::Vector2d u = command.zmp_velocity;
  if (mode_ == PlantMode::kIdeal) {
    r.zmp_begin = cmd_begin;
    r.zmp_end = cmd_end;
  } else {
    r.zmp_begin = walk::ProjectOnto(support, cmd_begin);
    r.zmp_end = walk::ProjectOnto(support, cmd_end);
    u = (r.zmp_end - r.zmp_begin) / dt_s_;
  }
  x_(2) = r.zmp_begin.x();
  y_(2) = r.zmp_begin.y();

  // Pieces between push boundaries; the common case is one whole tick.
  double t = t0;
  while (t < t1) {
    const double t_next = pushes_.NextBoundary(t, t1);
    const Eigen::Vector2d force = pushes_.ForceAt(0.5 * (t + t_next));
    const Eigen::Vector2d accel = force / mass_kg_;
    if (t == t0 && t_next == t1) {
      Integrate(tick_, u, accel);
    } else {
      Integrate(lip::DiscretizeZmpVelocity(eta_, t_next - t), u, accel);
    }
    r.mean_push_force_n += force * ((t_next - t) / dt_s_);
    t = t_next;
  }
  if (mode_ == PlantMode::kPhysical) {  // exact end point, free of rounding
    x_(2) = r.zmp_end.x();
    y_(2) = r.zmp_end.y();
  }

  ++tick_index_;
  state_.t_s = t1;
  state_.com = {x_(0), y_(0)};
  state_.com_velocity = {x_(1), y_(1)};
  state_.zmp = {x_(2), y_(2)};
  state_.dcm = lip::Dcm(state_.com, state_.com_velocity, eta_);
  return r;
}

}  // namespace steplab::sim
