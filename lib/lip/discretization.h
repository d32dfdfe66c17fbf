// Exact discretisations of the linear inverted pendulum (formulations.md §1),
// per horizontal axis:  ẍ_c = η² (x_c − x_z) + a,  a = f/m,  η = sqrt(g/h).
#ifndef STEPLAB_LIP_DISCRETIZATION_H_
#define STEPLAB_LIP_DISCRETIZATION_H_

#include <Eigen/Dense>

namespace steplab::lip {

// State s = (x_c, ẋ_c, x_z); input u = ẋ_z (ZMP velocity, constant over δ);
// a = f/m held constant over δ:   s⁺ = A s + B u + E a   (IS-MPC's model).
struct ZmpVelocityLip {
  Eigen::Matrix3d A;
  Eigen::Vector3d B;
  Eigen::Vector3d E;
};
// Throws std::invalid_argument unless eta > 0 and delta ≥ 0 are finite.
ZmpVelocityLip DiscretizeZmpVelocity(double eta, double delta_s);

// State s = (x_c, ẋ_c); input x_z (ZMP = VRP, constant over δ);
// s⁺ = A s + B x_z + E a   (the DCM controller's model).
struct ZmpLip {
  Eigen::Matrix2d A;
  Eigen::Vector2d B;
  Eigen::Vector2d E;
};
ZmpLip DiscretizeZmp(double eta, double delta_s);

}  // namespace steplab::lip

#endif  // STEPLAB_LIP_DISCRETIZATION_H_
