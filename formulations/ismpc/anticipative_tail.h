// Anticipative tail [IS-MPC §V-C] (formulations.md §2): beyond T_c the ZMP
// follows a path x̃_z through the centre of the admissible region of the
// candidate footsteps (at a foot centre in single support, linear between
// centres in double support: the centre of the moving box, horizon.h), up to
// the preview horizon T_p = Pδ; after T_p the residual is truncated (the ZMP
// stays at x̃_z(T_p)) or periodic (the first P velocities repeat).
//
// Samples C+1..P of the conjectured ZMP are the path's samples and sample C
// is the decided ZMP x_z^{k+C}, so the first tail velocity is
// (x̃_z^{k+C+1} − x_z^{k+C})/δ: the tail is anchored to the path itself, not
// only to its slope. With x_z^{k+C} = x_z^k + δ Σ_{i<C} ẋ_z^{k+i},
//   T_k = e^{−Cηδ}(x̃_z^{k+C+1} − x_z^k)/δ − e^{−Cηδ} Σ_{i<C} ẋ_z^{k+i}
//         + Σ_{i=C+1}^{P−1} e^{−iηδ}(x̃_z^{k+i+1} − x̃_z^{k+i})/δ   (truncated residual),
// a constant b and g_i = −e^{−Cηδ}, computed each tick in O(P − C).
// Equivalent terminal constraint: x_u^{k+C} equals the capture point of the
// conjectured ZMP from t_k + T_c on (x_u of the path, started at x_z^{k+C}).
// This is the form whose feasibility region has, for fixed footsteps, the
// width d_z (1 − e^{−ηT_c}) of [IS-MPC Prop. 4] (feasibility_region.h).
#ifndef STEPLAB_ISMPC_ANTICIPATIVE_TAIL_H_
#define STEPLAB_ISMPC_ANTICIPATIVE_TAIL_H_

#include "ismpc/tail.h"

namespace steplab::ismpc {

class AnticipativeTail : public Tail {
 public:
  explicit AnticipativeTail(Residual residual = Residual::kTruncated) : residual_(residual) {}
  const char* name() const override { return "anticipative"; }
  Residual residual() const { return residual_; }
  void Evaluate(const TailContext& context, TailSum* sum) const override;

 private:
  Residual residual_;
};

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_ANTICIPATIVE_TAIL_H_
