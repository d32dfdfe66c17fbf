#include "walk/footstep_plan.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace steplab::walk {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Impact(const FootstepPlan& plan, int j) { return plan.steps[j].t_impact_s; }

SupportPhase DoubleSupport(int from, double t_begin, double t_end, double t) {
  SupportPhase p;
  p.double_support = true;
  p.from = from;
  p.to = from + 1;
  p.stance = from;
  p.t_begin_s = t_begin;
  p.t_end_s = t_end;
  if (t_end == kInf || t_end <= t_begin) {
    p.lambda = 0.0;
  } else {
    p.lambda = std::clamp((t - t_begin) / (t_end - t_begin), 0.0, 1.0);
  }
  return p;
}

}  // namespace

SupportPhase PhaseAt(const FootstepPlan& plan, double t_s) {
  const int n = plan.size();
  if (n < 2) throw std::invalid_argument("PhaseAt: a footstep plan needs at least 2 steps");
  const double f = plan.double_support_fraction;
  const double t0 = Impact(plan, 0);
  if (n == 2) return DoubleSupport(0, t0, kInf, t_s);

  // Initial double support: both initial feet until the first single support.
  const double first_ss = Impact(plan, 1) + f * (Impact(plan, 2) - Impact(plan, 1));
  if (t_s < first_ss) return DoubleSupport(0, t0, first_ss, t_s);

  // Stance foot j in [1, n-2]: the last j whose single support has begun.
  // Single support of j: [t_j + f·Δ_j, t_{j+1} − f·Δ_j]; the double support
  // that follows runs to t_{j+1} + f·Δ_{j+1} (to +inf after the last impact).
  for (int j = 1; j <= n - 2; ++j) {
    const double dj = Impact(plan, j + 1) - Impact(plan, j);
    const double ss_end = Impact(plan, j + 1) - f * dj;
    if (t_s < ss_end) {
      SupportPhase p;
      p.double_support = false;
      p.stance = j;
      p.from = j;
      p.to = j + 1;
      p.lambda = 0.0;
      p.t_begin_s = Impact(plan, j) + f * dj;
      p.t_end_s = ss_end;
      return p;
    }
    if (j + 1 == n - 1) return DoubleSupport(j, ss_end, kInf, t_s);
    const double dnext = Impact(plan, j + 2) - Impact(plan, j + 1);
    const double ds_end = Impact(plan, j + 1) + f * dnext;
    if (t_s < ds_end) return DoubleSupport(j, ss_end, ds_end, t_s);
  }
  // Unreachable: the loop returns at j = n - 2 at the latest.
  return DoubleSupport(n - 2, Impact(plan, n - 1), kInf, t_s);
}

int LastLandedStep(const FootstepPlan& plan, double t_s) {
  const int n = plan.size();
  if (n < 2) {
    throw std::invalid_argument("LastLandedStep: a footstep plan needs at least 2 steps");
  }
  int last = 1;
  for (int j = 2; j < n; ++j) {
    if (Impact(plan, j) <= t_s) last = j;
    else break;
  }
  return last;
}

}  // namespace steplab::walk
