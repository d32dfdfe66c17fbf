// The timing problem solved by Ipopt (solvers/ipopt) over the modelling-layer
// NLP of timing_nlp.h, exact Hessian.
#ifndef STEPLAB_FOOTSTEPS_IPOPT_TIMING_H_
#define STEPLAB_FOOTSTEPS_IPOPT_TIMING_H_

#include <vector>

#include "footsteps/timing_problem.h"

namespace steplab::footsteps {

TimingSolution OptimizeTimingIpopt(const TimingProblem& problem,
                                   const std::vector<double>& initial_times_s);

}  // namespace steplab::footsteps

#endif  // STEPLAB_FOOTSTEPS_IPOPT_TIMING_H_
