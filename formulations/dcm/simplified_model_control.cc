#include "dcm/simplified_model_control.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace steplab::dcm {

std::string CheckDcmGain(const Eigen::Matrix2d& gain) {
  if (!gain.allFinite()) return "the DCM gain K has a non-finite entry";
  const Eigen::Vector2cd lambda = gain.eigenvalues();
  if (lambda.real().minCoeff() > 1.0) return "";
  std::ostringstream os;
  os << "the DCM gain K must have every eigenvalue with real part > 1 (K > I), got eigenvalues "
     << lambda(0) << " and " << lambda(1);
  return os.str();
}

SimplifiedModelControl::SimplifiedModelControl(double omega, const Eigen::Matrix2d& gain)
    : omega_(omega), gain_(gain) {
  if (!std::isfinite(omega) || omega <= 0.0) {
    throw std::invalid_argument("SimplifiedModelControl: omega must be finite and > 0");
  }
  const std::string why = CheckDcmGain(gain);
  if (!why.empty()) throw std::invalid_argument("SimplifiedModelControl: " + why);
}

}  // namespace steplab::dcm
