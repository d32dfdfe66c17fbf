// The tail of the IS-MPC stability constraint [IS-MPC §V] (formulations.md
// §2): the ZMP velocities conjectured beyond the control horizon enter the
// constraint through the sum
//
//   T_k = Σ_{i≥C} e^{−iηδ} ẋ̃_z^{k+i}.
//
// Every tail writes it as an affine function of the decision velocities,
//
//   T_k = Σ_{i<C} g_i ẋ_z^{k+i} + b        (g the same on both axes),
//
// recomputed every tick: truncated (g = 0, b = 0), periodic (g ∝ e^{−iηδ}),
// anticipative (b from the candidate footsteps beyond T_c). A new tail is a
// new class implementing Tail; the QP builder does not change.
#ifndef STEPLAB_ISMPC_TAIL_H_
#define STEPLAB_ISMPC_TAIL_H_

#include <Eigen/Dense>
#include <memory>

#include "ismpc/horizon.h"
#include "ismpc/ismpc_settings.h"
#include "walk/footstep_plan.h"

namespace steplab::ismpc {

// What a tail may look at, at t_k.
struct TailContext {
  const HorizonLayout* layout = nullptr;   // supports of samples 0..P
  const walk::FootstepPlan* plan = nullptr;  // footstep positions (current plan)
  double eta = 0;                          // η = sqrt(g/h) [1/s]
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();  // x_z^k [m]
};

// T_k = g·u + b, per axis.
struct TailSum {
  Eigen::VectorXd g;  // size C [s⁰]
  Eigen::Vector2d b = Eigen::Vector2d::Zero();  // [m/s]
};

class Tail {
 public:
  virtual ~Tail() = default;
  virtual const char* name() const = 0;
  // Writes g (already sized C) and b for this tick. Must not allocate.
  virtual void Evaluate(const TailContext& context, TailSum* sum) const = 0;
};

// The tail named by the settings (residual: for the anticipative tail).
std::unique_ptr<Tail> MakeTail(TailKind kind, Residual residual = Residual::kTruncated);

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_TAIL_H_
