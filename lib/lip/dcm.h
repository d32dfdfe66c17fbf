// Divergent component of motion (capture point) of the LIP
// (formulations.md §1):  ξ = c + ċ/η,  ξ̇ = η(ξ − z) + f/(mη),  ċ = −η(c − ξ).
// Works per axis (double) and on 2-D points (Eigen::Vector2d).
#ifndef STEPLAB_LIP_DCM_H_
#define STEPLAB_LIP_DCM_H_

#include <cmath>

namespace steplab::lip {

template <typename T>
T Dcm(const T& com, const T& com_velocity, double eta) {
  return com + com_velocity / eta;
}

template <typename T>
T ComVelocityFromDcm(const T& com, const T& dcm, double eta) {
  return -eta * (com - dcm);
}

// ξ̇ for ZMP z and push force f on the CoM of mass m.
template <typename T>
T DcmRate(const T& dcm, const T& zmp, const T& force_n, double mass_kg, double eta) {
  return eta * (dcm - zmp) + force_n / (mass_kg * eta);
}

// The DCM after δ with the ZMP and the force held constant:
// ξ(δ) = z + (ξ₀ − z) e^{ηδ} + f (e^{ηδ} − 1)/(mη²).
template <typename T>
T DcmAfter(const T& dcm, const T& zmp, const T& force_n, double mass_kg, double eta,
           double delta_s) {
  const double e = std::exp(eta * delta_s);
  return zmp + (dcm - zmp) * e + force_n * ((e - 1.0) / (mass_kg * eta * eta));
}

// The DCM displacement caused by a constant push f of duration T, at the
// push's end, with respect to the same motion without it (any ZMP history):
// Δξ = ∫₀ᵀ e^{η(T−τ)} f/(mη) dτ = f (e^{ηT} − 1)/(mη²). For a short push it is
// ≈ the impulse divided by mη. Afterwards the offset grows as e^{η(t − t_end)}.
template <typename T>
T DcmJumpOfPush(const T& force_n, double mass_kg, double eta, double duration_s) {
  return force_n * ((std::exp(eta * duration_s) - 1.0) / (mass_kg * eta * eta));
}

}  // namespace steplab::lip

#endif  // STEPLAB_LIP_DCM_H_
