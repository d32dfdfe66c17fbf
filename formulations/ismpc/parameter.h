// A named scalar whose value the user sets between ticks (CasADi's
// parameter inside steplab's structure-once rule): user constraints
// (user_constraint.h) take bounds of the form constant + p·scale, and every
// IsmpcProblem::Update (or SyncUserTerms) reads p's current value. Setting
// it is a store, no allocation, no structure change.
#ifndef STEPLAB_ISMPC_PARAMETER_H_
#define STEPLAB_ISMPC_PARAMETER_H_

#include <cmath>
#include <stdexcept>
#include <string>

namespace steplab::ismpc {

class Parameter {
 public:
  // Made by IsmpcProblem::AddParameter (which owns it: stable address).
  Parameter(std::string name, double value) : name_(std::move(name)) { Set(value); }

  const std::string& name() const { return name_; }
  double value() const { return value_; }
  // Throws std::invalid_argument for a non-finite value (a bound ±inf is
  // given by the bound's constant, not by a parameter).
  void Set(double value) {
    if (!std::isfinite(value))
      throw std::invalid_argument("parameter '" + name_ + "': value is not finite");
    value_ = value;
  }

 private:
  std::string name_;
  double value_ = 0.0;
};

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_PARAMETER_H_
