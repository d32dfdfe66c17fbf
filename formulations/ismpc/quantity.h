// A formulation-independent quantity of the IS-MPC horizon: what a user
// constraint is written over (quantities.h turns it into an affine map of
// the QP's decision vector, valid in every formulation).
//
//   ZmpAt(i, Axis::kX)          x_z at horizon sample i = 0..C          [m]
//   ZmpVelocityAt(i, axis)      ẋ_z over sample i = 0..C−1 (piecewise
//                               constant, the QP's input)               [m/s]
//   ComAt(i, axis)              x_c at sample i = 0..C                  [m]
//   ComVelocityAt(i, axis)      ẋ_c at sample i = 0..C                  [m/s]
//   DcmAt(i, axis)              ξ = x_c + ẋ_c/η, η = sqrt(g/h), i = 0..C [m]
//   Footstep(s, axis)           the adaptable footstep of slot s (plan
//                               index layout.first_adaptable() + s)     [m]
//
// Sample i is at t_k + i·δ (i = 0: now, where the ZMP and the CoM are the
// measured ones: constant, no decision variable enters). Coordinates are
// the tick's support frame (support_frame.h), as everything in the QP.
// CoM, CoM velocity and DCM follow the exact LIP ẍ_c = η²(x_c − x_z) with
// the ZMP piecewise linear between samples (docs/formulations.md §1), from
// the tick's measured CoM state.
#ifndef STEPLAB_ISMPC_QUANTITY_H_
#define STEPLAB_ISMPC_QUANTITY_H_

namespace steplab::ismpc {

enum class Axis { kX = 0, kY = 1 };

struct Quantity {
  enum class Kind { kZmp, kZmpVelocity, kCom, kComVelocity, kDcm, kFootstep };
  Kind kind = Kind::kZmp;
  int index = 0;  // sample i, or footstep slot s
  Axis axis = Axis::kX;
  bool operator==(const Quantity& o) const {
    return kind == o.kind && index == o.index && axis == o.axis;
  }
};

inline Quantity ZmpAt(int i, Axis a) { return {Quantity::Kind::kZmp, i, a}; }
inline Quantity ZmpVelocityAt(int i, Axis a) { return {Quantity::Kind::kZmpVelocity, i, a}; }
inline Quantity ComAt(int i, Axis a) { return {Quantity::Kind::kCom, i, a}; }
inline Quantity ComVelocityAt(int i, Axis a) { return {Quantity::Kind::kComVelocity, i, a}; }
inline Quantity DcmAt(int i, Axis a) { return {Quantity::Kind::kDcm, i, a}; }
inline Quantity Footstep(int s, Axis a) { return {Quantity::Kind::kFootstep, s, a}; }

const char* ToString(Quantity::Kind kind);

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_QUANTITY_H_
