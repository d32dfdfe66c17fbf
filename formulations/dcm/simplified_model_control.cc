#include "dcm/simplified_model_control.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace steplab::dcm {

const char* ToString(Feedforward f) {
  return f == Feedforward::kZeroOrderHold ? "zero_order_hold" : "continuous";
}

Feedforward ParseFeedforward(const std::string& name) {
  if (name == "zero_order_hold") return Feedforward::kZeroOrderHold;
  if (name == "continuous") return Feedforward::kContinuous;
  throw std::invalid_argument("unknown feedforward '" + name +
                              "' (expected zero_order_hold or continuous)");
}

std::string CheckDcmGain(const Eigen::Matrix2d& gain) {
  if (!gain.allFinite()) return "the DCM gain K has a non-finite entry";
  const Eigen::Vector2cd lambda = gain.eigenvalues();
  if (lambda.real().minCoeff() > 1.0) return "";
  std::ostringstream os;
  os << "the DCM gain K must have every eigenvalue with real part > 1 (K > I), got eigenvalues "
     << lambda(0) << " and " << lambda(1);
  return os.str();
}

SimplifiedModelControl::SimplifiedModelControl(double omega, const Eigen::Matrix2d& gain,
                                               Feedforward feedforward,
                                               double control_period_s)
    : omega_(omega), gain_(gain), feedforward_(feedforward), period_s_(control_period_s) {
  if (!std::isfinite(omega) || omega <= 0.0) {
    throw std::invalid_argument("SimplifiedModelControl: omega must be finite and > 0");
  }
  if (!std::isfinite(control_period_s) || control_period_s <= 0.0) {
    throw std::invalid_argument("SimplifiedModelControl: control period must be finite and > 0");
  }
  const std::string why = CheckDcmGain(gain);
  if (!why.empty()) throw std::invalid_argument("SimplifiedModelControl: " + why);
  hold_a_ = std::exp(omega * control_period_s);
}

}  // namespace steplab::dcm
