// Truncated tail [IS-MPC §V-A]: the ZMP stops at the end of the control
// horizon, ẋ̃_z^{k+i} = 0 for i ≥ C. Equivalent terminal constraint:
// x_u^{k+C} = x_z^{k+C} (the robot is captured at t_k + T_c).
#ifndef STEPLAB_ISMPC_TRUNCATED_TAIL_H_
#define STEPLAB_ISMPC_TRUNCATED_TAIL_H_

#include "ismpc/tail.h"

namespace steplab::ismpc {

class TruncatedTail : public Tail {
 public:
  const char* name() const override { return "truncated"; }
  void Evaluate(const TailContext& context, TailSum* sum) const override;
};

}  // namespace steplab::ismpc

#endif  // STEPLAB_ISMPC_TRUNCATED_TAIL_H_
