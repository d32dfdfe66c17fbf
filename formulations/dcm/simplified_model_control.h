// Simplified model control (seed §2.2, Eq. 10; [ADAPT]; formulations.md §3):
//
//   r_vrp = ξ_ref − ξ̇_ref/ω + K (ξ − ξ_ref)
//
// On the LIP (ξ̇ = ω(ξ − r_vrp)) the DCM error ξ̃ = ξ − ξ_ref then obeys
// ξ̃̇ = ω (I − K) ξ̃ (seed Eq. 11), asymptotically stable iff every eigenvalue
// of K has real part > 1 ("K > I"). The seed's code uses K = 1.1·I.
#ifndef STEPLAB_DCM_SIMPLIFIED_MODEL_CONTROL_H_
#define STEPLAB_DCM_SIMPLIFIED_MODEL_CONTROL_H_

#include <Eigen/Dense>
#include <string>

namespace steplab::dcm {

// Empty if K is valid (finite, every eigenvalue with real part > 1), else
// why not (the eigenvalues found).
std::string CheckDcmGain(const Eigen::Matrix2d& gain);

class SimplifiedModelControl {
 public:
  // Throws std::invalid_argument for ω not finite and > 0, or an invalid K.
  SimplifiedModelControl(double omega, const Eigen::Matrix2d& gain);

  // The desired VRP [m] from the measured DCM ξ and the reference (ξ_ref, ξ̇_ref).
  Eigen::Vector2d Vrp(const Eigen::Vector2d& xi, const Eigen::Vector2d& xi_ref,
                      const Eigen::Vector2d& xi_dot_ref) const {
    return xi_ref - xi_dot_ref / omega_ + gain_ * (xi - xi_ref);
  }

  double omega() const { return omega_; }
  const Eigen::Matrix2d& gain() const { return gain_; }

 private:
  double omega_;
  Eigen::Matrix2d gain_;
};

}  // namespace steplab::dcm

#endif  // STEPLAB_DCM_SIMPLIFIED_MODEL_CONTROL_H_
