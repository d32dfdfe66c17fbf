// The swing sole's reference (docs/wholebody.md): horizontally a quintic from
// the reference's current position, velocity and acceleration to rest on the
// (possibly adapted) target at the (possibly adapted) touch-down time,
// re-planned every control tick, so that a footstep the controller moves is
// reached smoothly; vertically a bump of apex height h over the swing's
// phase s ∈ [0, 1], z = 64 h s³ (1 − s)³ (zero velocity and acceleration at
// lift-off and touch-down); the yaw blends from lift-off to the target's with
// the minimum-jerk profile of s. Header-only, no allocation.
#ifndef STEPLAB_WHOLEBODY_SWING_TRAJECTORY_H_
#define STEPLAB_WHOLEBODY_SWING_TRAJECTORY_H_

#include <Eigen/Dense>
#include <algorithm>

namespace steplab::wholebody {

// x(τ) = Σ c_k τ^k from (x0, v0, a0) at τ = 0 to (x1, 0, 0) at τ = T.
struct Quintic2d {
  Eigen::Matrix<double, 2, 6> c = Eigen::Matrix<double, 2, 6>::Zero();
  double duration_s = 0;

  static Quintic2d Plan(const Eigen::Vector2d& x0, const Eigen::Vector2d& v0,
                        const Eigen::Vector2d& a0, const Eigen::Vector2d& x1, double T) {
    Quintic2d q;
    q.duration_s = T;
    const Eigen::Vector2d d = x1 - x0;
    const double T2 = T * T, T3 = T2 * T;
    q.c.col(0) = x0;
    q.c.col(1) = v0;
    q.c.col(2) = 0.5 * a0;
    q.c.col(3) = (20 * d - 12 * v0 * T - 3 * a0 * T2) / (2 * T3);
    q.c.col(4) = (-30 * d + 16 * v0 * T + 3 * a0 * T2) / (2 * T3 * T);
    q.c.col(5) = (12 * d - 6 * v0 * T - a0 * T2) / (2 * T3 * T2);
    return q;
  }
  // Position, velocity, acceleration at τ (held at the end after T).
  void Eval(double tau, Eigen::Vector2d* x, Eigen::Vector2d* v, Eigen::Vector2d* a) const {
    const double t = std::clamp(tau, 0.0, duration_s);
    *x = c.col(0) + t * (c.col(1) + t * (c.col(2) + t * (c.col(3) + t * (c.col(4) + t * c.col(5)))));
    if (tau >= duration_s) {
      v->setZero();
      a->setZero();
      return;
    }
    *v = c.col(1) + t * (2 * c.col(2) + t * (3 * c.col(3) + t * (4 * c.col(4) + t * 5 * c.col(5))));
    *a = 2 * c.col(2) + t * (6 * c.col(3) + t * (12 * c.col(4) + t * 20 * c.col(5)));
  }
};

// Height bump z = 64 h s³(1 − s)³ and its s-derivatives.
inline void SwingHeight(double s, double apex_m, double* z, double* dz_ds, double* d2z_ds2) {
  s = std::clamp(s, 0.0, 1.0);
  const double s2 = s * s, s3 = s2 * s;
  *z = 64 * apex_m * (s3 - 3 * s3 * s + 3 * s3 * s2 - s3 * s3);
  *dz_ds = 64 * apex_m * (3 * s2 - 12 * s3 + 15 * s3 * s - 6 * s3 * s2);
  *d2z_ds2 = 64 * apex_m * (6 * s - 36 * s2 + 60 * s3 - 30 * s3 * s);
}

// Minimum-jerk blend 10 s³ − 15 s⁴ + 6 s⁵ and its s-derivatives.
inline void MinimumJerk(double s, double* b, double* db_ds, double* d2b_ds2) {
  s = std::clamp(s, 0.0, 1.0);
  const double s2 = s * s, s3 = s2 * s;
  *b = 10 * s3 - 15 * s3 * s + 6 * s3 * s2;
  *db_ds = 30 * s2 - 60 * s3 + 30 * s3 * s;
  *d2b_ds2 = 60 * s - 180 * s2 + 120 * s3;
}

}  // namespace steplab::wholebody

#endif  // STEPLAB_WHOLEBODY_SWING_TRAJECTORY_H_
