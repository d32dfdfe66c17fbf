// The horizon layout of IS-MPC at t_k [IS-MPC §IV] (formulations.md §2): for
// every sample i = 0..P of the preview horizon, the ZMP box that must hold
// the ZMP at t_k + iδ, and which footsteps of the plan are decision
// variables (the F' adaptable ones inside the control horizon T_c).
//
// Support at a sample (walk/footstep_plan.h convention):
//  * single support of foot j: the box of foot j;
//  * double support from j to j+1: the "moving constraint", the box centred
//    at (1−λ) p_j + λ p_{j+1} with yaw (1−λ)θ_j + λθ_{j+1}. λ runs from 0 to
//    1 between the first and the last sample inside the double support, so
//    that the ZMP, linear between samples, never leaves the support polygon
//    between two samples (a box moving across a phase boundary between two
//    samples would let it do so);
//  * the initial double support moves the box from the midpoint of the two
//    initial feet to foot 1; the final (unending) one moves it from foot N−2
//    to the midpoint of the last two feet over one ordinary double support;
//  * a double support whose two feet are both data at t_k (the one under
//    way, the initial one) uses, at its interior samples, the largest box
//    centred at the midpoint inside the hull of the two feet when they have
//    the same yaw and that box is at least half a foot long: (d_x − |Δx|) ×
//    (d_y + |Δy|), Δ the offset of the feet in their frame (side-by-side
//    feet: the whole hull). This lets the ZMP use the whole double support
//    polygon, e.g. to shift the CoM over the first stance foot at the start
//    of a walk. The first and last samples of a double support keep the
//    single feet's boxes, so that the piecewise-linear ZMP stays in the
//    support between samples.
// The box centre is written w_a p_a + w_b p_b with weights on two feet; its
// half extents (box frame) are per sample.
//
// Fixed and adaptable footsteps: a foot that is already part of the support
// at t_k (the stance foot; both feet in double support) is data. The
// following feet that enter the support at some sample 1..C are the
// adaptable ones, in slots 0..F'−1 (slot s = plan index first_adaptable + s),
// at most max_adaptable of them (later ones stay data).
#ifndef STEPLAB_ISMPC_HORIZON_H_
#define STEPLAB_ISMPC_HORIZON_H_

#include <Eigen/Dense>
#include <vector>

#include "walk/footstep_plan.h"

namespace steplab::ismpc {

struct SampleSupport {
  int foot_a = 0, foot_b = 0;         // plan indices (equal in single support)
  double weight_a = 1, weight_b = 0;  // box centre = w_a p_a + w_b p_b
  double yaw_rad = 0;                 // box yaw
  bool double_support = false;
  bool interior = false;              // strictly inside the double support
  Eigen::Vector2d half_extent = Eigen::Vector2d::Zero();  // box frame [m]
};

// The support box at time t_s (on the sample grid of step delta_s) of a
// d_x × d_y foot, without the both-feet-data widening (HorizonLayout's).
SampleSupport SupportAt(const walk::FootstepPlan& plan, double t_s, double delta_s,
                        double d_x_m, double d_y_m);

// Centre of a sample's box with the feet at the plan's positions.
Eigen::Vector2d SupportCentre(const walk::FootstepPlan& plan, const SampleSupport& s);

class HorizonLayout {
 public:
  // C control samples, P ≥ C preview samples, at most max_adaptable
  // footstep variables. Throws std::invalid_argument on bad sizes.
  HorizonLayout(int control_samples, int preview_samples, int max_adaptable,
                double delta_s, double d_zx_m, double d_zy_m);

  // Recomputes the layout at t_k from the plan's timings. No allocation.
  void Update(const walk::FootstepPlan& plan, double t_k_s);

  // The ZMP box of one foot [m] (d_zx, d_zy) from the next Update on: a
  // value, no structure (IsmpcController::RestrictZmpRegion shrinks it).
  // Throws std::invalid_argument unless both are finite and > 0.
  void SetZmpBox(double d_zx_m, double d_zy_m);
  double d_zx_m() const { return d_zx_; }
  double d_zy_m() const { return d_zy_; }

  int control_samples() const { return C_; }
  int preview_samples() const { return P_; }
  int max_adaptable() const { return max_adaptable_; }
  double delta_s() const { return delta_; }
  double t_k_s() const { return t_k_; }

  // Sample i = 0..P (time t_k + iδ).
  const SampleSupport& sample(int i) const { return samples_[i]; }
  // Last foot that is data because it supports the robot at t_k.
  int last_fixed() const { return last_fixed_; }
  // Plan index of slot 0 and the number of adaptable feet this tick.
  int first_adaptable() const { return last_fixed_ + 1; }
  int num_adaptable() const { return num_adaptable_; }
  // Slot of plan index j, or −1 when foot j is data this tick.
  int slot(int j) const;

 private:
  // The both-feet-data box of a double support from a to b (half extents,
  // box frame), or false when it does not apply.
  bool WidenedBox(const walk::Footstep& a, const walk::Footstep& b,
                  Eigen::Vector2d* half_extent) const;

  int C_, P_, max_adaptable_;
  double delta_, d_zx_, d_zy_;
  double t_k_ = 0;
  std::vector<SampleSupport> samples_;
  int last_fixed_ = 1;
  int num_adaptable_ = 0;
};

// The most footsteps that can be adaptable at once for steps no shorter than
// t_min_s (floor(T_c / T_min) + 2), capped by the plan's own count.
int MaxAdaptableFootsteps(double horizon_s, double t_min_s, const walk::FootstepPlan& plan);

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_HORIZON_H_
