#include "lip/discretization.h"

#include <cmath>
#include <stdexcept>

namespace steplab::lip {
namespace {

void Check(double eta, double delta_s) {
  if (!(std::isfinite(eta) && eta > 0.0)) {
    throw std::invalid_argument("LIP discretisation: eta must be finite and > 0");
  }
  if (!(std::isfinite(delta_s) && delta_s >= 0.0)) {
    throw std::invalid_argument("LIP discretisation: delta must be finite and >= 0");
  }
}

}  // namespace

ZmpVelocityLip DiscretizeZmpVelocity(double eta, double delta_s) {
  Check(eta, delta_s);
  const double ch = std::cosh(eta * delta_s), sh = std::sinh(eta * delta_s);
  ZmpVelocityLip d;
  d.A << ch, sh / eta, 1.0 - ch,  //
      eta * sh, ch, -eta * sh,    //
      0.0, 0.0, 1.0;
  d.B << delta_s - sh / eta, 1.0 - ch, delta_s;
  d.E << (ch - 1.0) / (eta * eta), sh / eta, 0.0;
  return d;
}

ZmpLip DiscretizeZmp(double eta, double delta_s) {
  Check(eta, delta_s);
  const double ch = std::cosh(eta * delta_s), sh = std::sinh(eta * delta_s);
  ZmpLip d;
  d.A << ch, sh / eta,  //
      eta * sh, ch;
  d.B << 1.0 - ch, -eta * sh;
  d.E << (ch - 1.0) / (eta * eta), sh / eta;
  return d;
}

}  // namespace steplab::lip
