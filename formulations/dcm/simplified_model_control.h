// Simplified model control (seed §2.2, Eq. 10; [ADAPT]; formulations.md §3):
//
//   r_vrp = ξ_ref − ξ̇_ref/ω + K (ξ − ξ_ref)
//
// On the LIP (ξ̇ = ω(ξ − r_vrp)) the DCM error ξ̃ = ξ − ξ_ref then obeys
// ξ̃̇ = ω (I − K) ξ̃ (seed Eq. 11), asymptotically stable iff every eigenvalue
// of K has real part > 1 ("K > I"). The seed's code uses K = 1.1·I.
//
// Feedforward. The plant holds the VRP constant over each control period δ
// (sim/plant.h), so the continuous feedforward ξ_ref − ξ̇_ref/ω of Eq. 10
// (Feedforward::kContinuous) does not reproduce ξ_ref exactly where the VRP
// reference moves (the double supports). Feedforward::kZeroOrderHold uses the
// constant VRP that takes the LIP exactly from ξ_ref(t) to ξ_ref(t + δ),
//   r_ff = (ξ_ref(t+δ) − a ξ_ref(t)) / (1 − a),   a = e^{ωδ},
// which tends to Eq. 10's feedforward as δ → 0 and equals it wherever the
// reference is a single-support exponential. The feedback term is the same;
// the sampled error then obeys ξ̃⁺ = (a I − (a − 1) K) ξ̃.
#ifndef STEPLAB_DCM_SIMPLIFIED_MODEL_CONTROL_H_
#define STEPLAB_DCM_SIMPLIFIED_MODEL_CONTROL_H_

#include <Eigen/Dense>
#include <string>

namespace steplab::dcm {

enum class Feedforward { kZeroOrderHold, kContinuous };
const char* ToString(Feedforward f);  // "zero_order_hold" | "continuous"
// Throws std::invalid_argument for any other name.
Feedforward ParseFeedforward(const std::string& name);

// Empty if K is valid (finite, every eigenvalue with real part > 1), else
// why not (the eigenvalues found).
std::string CheckDcmGain(const Eigen::Matrix2d& gain);

class SimplifiedModelControl {
 public:
  // Throws std::invalid_argument for ω or δ not finite and > 0, or an invalid K.
  SimplifiedModelControl(double omega, const Eigen::Matrix2d& gain,
                         Feedforward feedforward = Feedforward::kContinuous,
                         double control_period_s = 0.01);

  // The desired VRP [m] from the measured DCM ξ and the reference: ξ_ref and
  // ξ̇_ref now, and ξ_ref one control period later (used by kZeroOrderHold).
  Eigen::Vector2d Vrp(const Eigen::Vector2d& xi, const Eigen::Vector2d& xi_ref,
                      const Eigen::Vector2d& xi_dot_ref,
                      const Eigen::Vector2d& xi_ref_next) const {
    return FeedforwardVrp(xi_ref, xi_dot_ref, xi_ref_next) + gain_ * (xi - xi_ref);
  }
  // Eq. 10 exactly (continuous feedforward).
  Eigen::Vector2d Vrp(const Eigen::Vector2d& xi, const Eigen::Vector2d& xi_ref,
                      const Eigen::Vector2d& xi_dot_ref) const {
    return xi_ref - xi_dot_ref / omega_ + gain_ * (xi - xi_ref);
  }
  Eigen::Vector2d FeedforwardVrp(const Eigen::Vector2d& xi_ref, const Eigen::Vector2d& xi_dot_ref,
                                 const Eigen::Vector2d& xi_ref_next) const {
    if (feedforward_ == Feedforward::kContinuous) return xi_ref - xi_dot_ref / omega_;
    return (xi_ref_next - hold_a_ * xi_ref) / (1.0 - hold_a_);
  }

  double omega() const { return omega_; }
  const Eigen::Matrix2d& gain() const { return gain_; }
  Feedforward feedforward() const { return feedforward_; }
  double control_period_s() const { return period_s_; }

 private:
  double omega_;
  Eigen::Matrix2d gain_;
  Feedforward feedforward_;
  double period_s_;
  double hold_a_;  // e^{ωδ}
};

}  // namespace steplab::dcm

#endif  // STEPLAB_DCM_SIMPLIFIED_MODEL_CONTROL_H_
