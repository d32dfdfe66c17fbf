// Periodic tail [IS-MPC §V-B]: the control sequence repeats for ever,
// ẋ̃_z^{k+i+C} = ẋ_z^{k+i}. Then T_k = e^{−Cηδ}/(1 − e^{−Cηδ}) Σ_{i<C} e^{−iηδ}
// ẋ_z^{k+i}, and the stability constraint becomes
//   Σ_{i<C} e^{−iηδ} ẋ_z^{k+i} = (1 − e^{−Cηδ}) η/(1 − e^{−ηδ}) (x_u^k − x_z^k).
// Equivalent terminal constraint: x_u^{k+C} − x_z^{k+C} = x_u^k − x_z^k.
#ifndef STEPLAB_ISMPC_PERIODIC_TAIL_H_
#define STEPLAB_ISMPC_PERIODIC_TAIL_H_

#include "ismpc/tail.h"

namespace steplab::ismpc {

class PeriodicTail : public Tail {
 public:
  const char* name() const override { return "periodic"; }
  void Evaluate(const TailContext& context, TailSum* sum) const override;
};

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_PERIODIC_TAIL_H_
