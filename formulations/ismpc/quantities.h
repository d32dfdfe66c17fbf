// The quantities of quantity.h as affine maps of an IS-MPC problem's
// decision vector, in whichever formulation it was built (ismpc_problem.h):
//
//                   condensed             sparse           offset
//   ZMP z_i         z_0 + δ Σ_{l<i} u_l   z_i (variable)   c_i(f) + R(θ_i) v_i
//   ZMP velocity    u_i (variable)        u_i (variable)   (z_{i+1} − z_i)/δ
//   footstep s      f_s (variable)        f_s              f_s
//   CoM, CoM velocity, DCM: the exact LIP over those z_l, u_l, l < i, from
//   the tick's measured CoM state (a fixed linear combination, computed once).
//
// Each quantity is a fixed combination of bases: the ZMP samples z_i and
// velocities u_l, which the formulation writes (QuantityBases, below:
// IsmpcFormulation::SetUpQuantityBases / RefreshQuantityBases), the
// footsteps, and the measured CoM state.
//
// Structure once, values per tick: Get() registers a quantity (set-up: it
// allocates, and makes its pattern cover every column that can ever enter:
// in the offset formulation every footstep slot of the axis, since which
// slot's box a sample is in changes from tick to tick); Refresh(), called by
// every IsmpcFormulation::Update, rewrites the coefficients (offset only: in
// the other two they are constant) and the constants (z_0 and the CoM
// state) in place, allocating nothing.
#ifndef STEPLAB_ISMPC_QUANTITIES_H_
#define STEPLAB_ISMPC_QUANTITIES_H_

#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "ismpc/affine_expression.h"
#include "ismpc/quantity.h"

namespace steplab::ismpc {

class IsmpcFormulation;
struct IsmpcTick;

// The bases of the quantities per axis a (0: x, 1: y), affine maps of x:
//   zmp(i, a)       z_i, i = 0..C; z_0 is the measured ZMP x_z^k, a constant
//                   Quantities writes; z_1..z_C the formulation's
//   velocity(l, a)  u_l, l = 0..C−1, the formulation's; unused when
//                   velocities_are_differences (the formulation has no u
//                   variable: u_l = (z_{l+1} − z_l)/δ)
//   footstep(s, a)  f_s, s = 0..F−1 (the footstep variable, Quantities')
// coefficients_vary: the formulation rewrites coefficients per tick, not
// only constants.
class QuantityBases {
 public:
  QuantityBases(int C, int F) : C_(C), F_(F), bases_(2 * (C + 1) + 2 * C + 2 * F) {}
  int size() const { return static_cast<int>(bases_.size()); }
  int ZmpIndex(int i, int a) const { return a * (C_ + 1) + i; }
  int VelocityIndex(int l, int a) const { return 2 * (C_ + 1) + a * C_ + l; }
  int FootstepIndex(int s, int a) const { return 2 * (C_ + 1) + 2 * C_ + a * F_ + s; }
  AffineExpression& operator[](int t) { return bases_[t]; }
  const AffineExpression& operator[](int t) const { return bases_[t]; }
  AffineExpression& zmp(int i, int a) { return bases_[ZmpIndex(i, a)]; }
  AffineExpression& velocity(int l, int a) { return bases_[VelocityIndex(l, a)]; }
  AffineExpression& footstep(int s, int a) { return bases_[FootstepIndex(s, a)]; }

  bool velocities_are_differences = false;
  bool coefficients_vary = false;

 private:
  int C_, F_;
  std::vector<AffineExpression> bases_;
};

class Quantities {
 public:
  // For qp (the formulation makes its own once its blocks exist).
  explicit Quantities(const IsmpcFormulation& qp);

  // The expression of q (registered on first use; the same reference after:
  // its address is stable). Valid after the next Refresh (every Update).
  // Throws std::invalid_argument for an index out of range (sample i in
  // 0..C, 0..C−1 for the ZMP velocity; slot s in 0..max_footsteps−1).
  const AffineExpression& Get(const Quantity& q);
  // Whether the coefficients (not only the constants) change per tick.
  bool coefficients_vary() const { return bases_.coefficients_vary; }
  int num_registered() const { return static_cast<int>(entries_.size()); }

  // Rewrites every registered expression for the tick (after the problem's
  // own values). No allocation.
  void Refresh(const IsmpcTick& tick);

 private:
  // A registered quantity: Σ_t weight_t · base_t + com·c_0 + com_velocity·ċ_0.
  struct Entry {
    Quantity q;
    AffineExpression e;
    std::vector<int> bases;       // base indices
    std::vector<double> weights;  // per base
    std::vector<int> map;         // base t's column k → entry column (flattened)
    std::vector<int> map_begin;   // base t: map[begin[t], begin[t + 1])
    double com_weight = 0.0, com_velocity_weight = 0.0;
  };
  void CheckIndex(const Quantity& q) const;
  // Adds weight · u_l (axis a) to (bases, weights) as the formulation writes it.
  void AddVelocity(int l, int a, double weight, std::vector<double>* per_base) const;
  void RefreshEntry(Entry* e, const IsmpcTick& tick) const;

  const IsmpcFormulation& qp_;
  int C_, F_;
  double delta_, eta_;
  QuantityBases bases_;
  std::vector<std::unique_ptr<Entry>> entries_;  // stable addresses
};

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_QUANTITIES_H_
