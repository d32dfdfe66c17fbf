// The timing problem (timing_problem.h) solved with Ceres.
//
// Variables: the step durations Δt_j, one parameter block each, so that
// t_min ≤ Δt_j ≤ t_max are Ceres parameter bounds (Ceres handles boxes only);
// t_j = t_anchor + Σ_{i≤j} Δt_i. Residuals per step (autodiff,
// ceres::DynamicAutoDiffCostFunction over Δt_0..Δt_j):
//   √K_t / Δt_j,  √K_x (p_j − p_{j−1})                    (½Σr² = ½φ)
//   √w · max(0, ‖p_j − p_{j−1}‖ − d_max),  √w · max(0, |Δθ_j| − θ_max)
// plus √w · max(0, t_arrival − t_{M−1}) for closed walks. The distance,
// angle and arrival limits are thus a quadratic PENALTY (not a
// reparameterisation): solved for w = 10², 10⁴, … 10¹² from the previous
// solution until the largest violation is below `tolerance`. The caller
// (planner.h) restores exact feasibility towards the greedy start if needed.
#ifndef STEPLAB_FOOTSTEPS_CERES_TIMING_H_
#define STEPLAB_FOOTSTEPS_CERES_TIMING_H_

#include <vector>

#include "footsteps/timing_problem.h"

namespace steplab::footsteps {

struct CeresTimingOptions {
  int max_iterations_per_round = 200;
  double tolerance = 1e-9;  // largest violation accepted [m, rad, s]
};

TimingSolution OptimizeTimingCeres(const TimingProblem& problem,
                                   const std::vector<double>& initial_times_s,
                                   const CeresTimingOptions& options = {});

}  // namespace steplab::footsteps

#endif  // STEPLAB_FOOTSTEPS_CERES_TIMING_H_
