// The quantities of quantity.h as affine maps of an IsmpcProblem's decision
// vector, in whichever formulation it was built (ismpc_problem.h):
//
//                   condensed             sparse           offset
//   ZMP z_i         z_0 + δ Σ_{l<i} u_l   z_i (variable)   c_i(f) + R(θ_i) v_i
//   ZMP velocity    u_i (variable)        u_i (variable)   (z_{i+1} − z_i)/δ
//   footstep s      f_s (variable)        f_s              f_s
//   CoM, CoM velocity, DCM: the exact LIP over those z_l, u_l, l < i, from
//   the tick's measured CoM state (a fixed linear combination, computed once).
//
// Structure once, values per tick: Get() registers a quantity (set-up: it
// allocates, and makes its pattern cover every column that can ever enter:
// in the offset formulation every footstep slot of the axis, since which
// slot's box a sample is in changes from tick to tick); Refresh(), called by
// every IsmpcProblem::Update, rewrites the coefficients (offset only: in the
// other two they are constant) and the constants (z_0 and the CoM state) in
// place, allocating nothing.
#ifndef STEPLAB_ISMPC_QUANTITIES_H_
#define STEPLAB_ISMPC_QUANTITIES_H_

#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "ismpc/affine_expression.h"
#include "ismpc/quantity.h"

namespace steplab::ismpc {

class IsmpcProblem;
struct IsmpcTick;

class Quantities {
 public:
  // For qp (IsmpcProblem makes its own; the blocks must exist).
  explicit Quantities(const IsmpcProblem& qp);

  // The expression of q (registered on first use; the same reference after:
  // its address is stable). Valid after the next Refresh (IsmpcProblem::Update).
  // Throws std::invalid_argument for an index out of range (sample i in
  // 0..C, 0..C−1 for the ZMP velocity; slot s in 0..max_footsteps−1).
  const AffineExpression& Get(const Quantity& q);
  // Whether the coefficients (not only the constants) change per tick.
  bool coefficients_vary() const { return coefficients_vary_; }
  int num_registered() const { return static_cast<int>(entries_.size()); }

  // Rewrites every registered expression for the tick (after the problem's
  // own values). No allocation.
  void Refresh(const IsmpcTick& tick);

 private:
  // A formulation-specific building block (a ZMP sample z_i, a ZMP velocity
  // variable u_l, a footstep variable), one per axis.
  struct Base {
    AffineExpression e;
  };
  // A registered quantity: Σ_t weight_t · base_t + com·c_0 + com_velocity·ċ_0.
  struct Entry {
    Quantity q;
    AffineExpression e;
    std::vector<int> bases;         // base indices
    std::vector<double> weights;    // per base
    std::vector<int> map;           // base t's column k → entry column (flattened)
    std::vector<int> map_begin;     // base t: map[begin[t], begin[t + 1])
    double com_weight = 0.0, com_velocity_weight = 0.0;
  };
  int ZmpBase(int i, int axis) const { return axis * (C_ + 1) + i; }
  int VelocityBase(int l, int axis) const { return 2 * (C_ + 1) + axis * C_ + l; }
  int FootstepBase(int s, int axis) const { return 2 * (C_ + 1) + 2 * C_ + axis * F_ + s; }
  void CheckIndex(const Quantity& q) const;
  // Adds weight · u_l (axis a) to (bases, weights) as the formulation writes it.
  void AddVelocity(int l, int a, double weight, std::vector<double>* per_base) const;
  void RefreshBases(const IsmpcTick& tick);
  void RefreshEntry(Entry* e, const IsmpcTick& tick) const;

  const IsmpcProblem& qp_;
  int C_, F_;
  double delta_, eta_;
  bool offset_, coefficients_vary_;
  std::vector<Base> bases_;
  std::vector<std::unique_ptr<Entry>> entries_;  // stable addresses
};

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_QUANTITIES_H_
