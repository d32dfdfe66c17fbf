// The feasibility region of IS-MPC [IS-MPC §VI, Prop. 4] (formulations.md
// §2): with the footsteps fixed at the plan's positions, the QP is feasible
// iff x_u^{k,m} ≤ x_u^k ≤ x_u^{k,M} on each axis.
//
// Closed form for the QP as posed (sampled ZMP boxes, piecewise-linear ZMP,
// the tail of stability_constraint.h): with z_i the ZMP at sample i and c_C = 0,
// the stability row reads x_u = z_0 + (Σ_{i=1}^{C} w_i z_i − c_0 z_0/δ + b)/K
// with w_i = (c_{i−1} − c_i)/δ ≥ 0 and K = η/(1 − e^{−ηδ}); each z_i ranges
// over its box independently (the velocities are free), so
//
//   x_u^M = z_0 + (Σ_i w_i z_i^M − c_0 z_0/δ + b)/K,  x_u^m likewise with z_i^m,
//
// z_i^{m,M} the box centre ∓ its half extent along the axis (d/2 for an
// axis-aligned foot; |cos θ| h_x + |sin θ| h_y on x for a rotated one with
// half extents h, the sample's box of horizon.h).
// For the anticipative tail and fixed footsteps the width is
//   d_z (1 − e^{−ηT_c}) · (1 − e^{−ηδ})/(ηδ),
// the paper's continuous-time d_z(1 − e^{−ηT_c}) times the sampling factor
// (→ 1 as δ → 0; 0.982 at δ = 0.01 s, η = 3.6): the ZMP at t_k is measured
// and the boxes hold at the samples. Truncated and periodic tails leave the
// last ZMP sample free, so their regions are wider (≈ d_z and ≈ d_z/(1 − e^{−ηT_c})).
#ifndef STEPLAB_ISMPC_FEASIBILITY_REGION_H_
#define STEPLAB_ISMPC_FEASIBILITY_REGION_H_

#include <Eigen/Dense>

#include "ismpc/horizon.h"
#include "ismpc/stability_constraint.h"
#include "walk/footstep_plan.h"

namespace steplab::ismpc {

struct FeasibilityRegion {
  Eigen::Vector2d min = Eigen::Vector2d::Zero();  // x_u^m per axis [m]
  Eigen::Vector2d max = Eigen::Vector2d::Zero();  // x_u^M per axis [m]
  Eigen::Vector2d width() const { return max - min; }
  // Inside with a margin on both sides (per axis).
  bool Contains(const Eigen::Vector2d& x_u, double margin_m = 0.0) const {
    return (x_u.array() >= min.array() + margin_m).all() &&
           (x_u.array() <= max.array() - margin_m).all();
  }
};

// Half extents along x and y of a d_x × d_y box rotated by yaw.
Eigen::Vector2d BoxHalfExtent(double yaw_rad, double d_x_m, double d_y_m);

// The region at t_k: layout and stability already updated for this tick
// (the tail's b and the row c_i are used), footsteps at the plan's positions,
// zmp = x_z^k. No allocation.
FeasibilityRegion ComputeFeasibilityRegion(const HorizonLayout& layout,
                                           const walk::FootstepPlan& plan,
                                           const StabilityConstraint& stability,
                                           const Eigen::Vector2d& zmp);

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_FEASIBILITY_REGION_H_
