// The desired DCM trajectory of a footstep plan (seed §2.1.2, Eqs. 4–9;
// [DCM] Romualdi et al. 2018; formulations.md §3).
//
// Indices follow walk/footstep_plan.h: steps[0], steps[1] are the initial
// feet, t_j = steps[j].t_impact_s, Δ_j = t_{j+1} − t_j, f the plan's
// double-support fraction.
//
//  * r_j, the ZMP of step j, is the centre of foot j (steps[j].position).
//  * Step j (1 ≤ j ≤ N−2) is the stance of foot j from its impact t_j to the
//    next impact t_{j+1}. Its exponential (seed Eq. 6)
//        ξ_j(t) = r_j + e^{ω(t − t_{j+1})} (ξ_j^eos − r_j)
//    has the VRP r_j and reaches ξ_j^eos, the end-of-step DCM, at t_{j+1}.
//  * End-of-step recursion (seed Eq. 5): the last step N−1 never leaves the
//    ground, its exponential is the constant r_{N−1}, so ξ_{N−2}^eos = r_{N−1}
//    and backwards ξ_{j−1}^eos = r_j + e^{−ωΔ_j} (ξ_j^eos − r_j).
//  * Phases, with the plan's convention for single and double support:
//      t < t_0                          hold at ξ_start (ξ̇ = 0)
//      [t_0, t_1 + fΔ_1)                initial DS: cubic from (ξ_start, 0)
//                                       to ξ_1 at t_1 + fΔ_1
//      [t_j + fΔ_j, t_{j+1} − fΔ_j)     SS of foot j: ξ_j(t)
//      [t_{j+1} − fΔ_j, t_{j+1} + fΔ_{j+1})   DS around impact j+1: cubic per
//                                       axis from ξ_j to ξ_{j+1}, matching
//                                       position and velocity (seed Eqs. 8–9)
//      [t_{N−1} − fΔ_{N−2}, t_{N−1} + fΔ_{N−2})  final DS: cubic from ξ_{N−2}
//                                       to (r_{N−1}, 0) (the plan's last DS is
//                                       unending; the cubic lasts fΔ_{N−2}
//                                       after the last impact)
//      t ≥ t_{N−1} + fΔ_{N−2}           at rest on r_{N−1}
//    The result is C¹ in time, so the VRP r = ξ − ξ̇/ω is continuous.
//  * ξ_start is the DCM the walk starts from at rest (by default the midpoint
//    of the two initial feet).
//
// Set-up (Generate / Regenerate) precomputes the coefficients of every phase;
// Evaluate is allocation-free. Storage grows only if a plan has more steps
// than any plan seen before (capacity is reserved for twice the first).
#ifndef STEPLAB_DCM_DCM_REFERENCE_H_
#define STEPLAB_DCM_DCM_REFERENCE_H_

#include <Eigen/Dense>
#include <vector>

#include "walk/footstep_plan.h"

namespace steplab::dcm {

// One piece of the reference on [t_begin_s, t_end_s).
struct DcmPhase {
  enum class Kind { kHold, kExponential, kCubic };
  Kind kind = Kind::kHold;
  double t_begin_s = 0, t_end_s = 0;
  // kExponential: ξ = zmp + e^{ω(t − t_eos)} (xi_eos − zmp), for step `step`.
  // kHold: ξ = zmp (at rest).
  int step = 0;
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();
  Eigen::Vector2d xi_eos = Eigen::Vector2d::Zero();
  double t_eos_s = 0;
  // kCubic: ξ = Σ_k a.col(k) s^k with s = t − t_begin_s (seed Eq. 8).
  Eigen::Matrix<double, 2, 4> a = Eigen::Matrix<double, 2, 4>::Zero();
};

struct DcmSample {
  Eigen::Vector2d xi = Eigen::Vector2d::Zero();      // ξ_ref [m]
  Eigen::Vector2d xi_dot = Eigen::Vector2d::Zero();  // ξ̇_ref [m/s]
  Eigen::Vector2d vrp = Eigen::Vector2d::Zero();     // ξ_ref − ξ̇_ref/ω [m]
};

class DcmReference {
 public:
  // ω = sqrt(g/h) [1/s]; throws std::invalid_argument unless finite and > 0.
  explicit DcmReference(double omega);

  // Builds the whole reference: the recursion for every ξ_j^eos and every
  // phase. Throws std::invalid_argument if the plan has fewer than 2 steps,
  // impact times are not finite, t_0 > t_1, or t_1 < t_2 < ... fails, or f
  // is outside [0, 0.5).
  void Generate(const walk::FootstepPlan& plan, const Eigen::Vector2d& xi_start);
  // As Generate with ξ_start the midpoint of the two initial feet.
  void Generate(const walk::FootstepPlan& plan);

  // After the plan changed from step `from_step` on (1 ≤ from_step ≤ N−2;
  // Generate must have run; the plan may have a different number of steps):
  // ξ_j^eos for j ≥ from_step follow the recursion of the new plan, those of
  // earlier steps (the past) are kept, and every phase is rebuilt.
  void Regenerate(const walk::FootstepPlan& plan, int from_step);
  // The same, but step from_step ends at the given ξ^eos (the step adapter's
  // r_T + γ_T) instead of the recursion's value; later steps follow the
  // recursion.
  void Regenerate(const walk::FootstepPlan& plan, int from_step,
                  const Eigen::Vector2d& xi_eos_from_step);

  // ξ_ref, ξ̇_ref and the VRP at time t (any t). Allocation-free.
  DcmSample Evaluate(double t_s) const;

  double omega() const { return omega_; }
  int num_steps() const { return num_steps_; }
  // ξ_j^eos for 1 ≤ j ≤ N−2 (the DCM at impact j+1 of step j's exponential);
  // for j = N−1 it is r_{N−1}.
  const Eigen::Vector2d& xi_eos(int step) const;
  const Eigen::Vector2d& xi_start() const { return xi_start_; }
  int num_phases() const { return num_phases_; }
  const DcmPhase& phase(int i) const { return phases_[i]; }
  // Index of the phase containing t.
  int PhaseIndexAt(double t_s) const;
  // Phase i's formula at t (also outside its interval: to check continuity).
  DcmSample EvaluatePhase(int i, double t_s) const { return EvaluatePhase(phases_[i], t_s); }
  // The exponential of step j (1 ≤ j ≤ N−2) at t, over its whole step
  // (including the parts the double-support cubics replace).
  DcmSample ExponentialOf(int step, double t_s) const;

 private:
  static void CheckPlan(const walk::FootstepPlan& plan);
  void Resize(int num_steps);
  void Recursion(const walk::FootstepPlan& plan, int from_step);
  void BuildPhases(const walk::FootstepPlan& plan);
  DcmSample EvaluatePhase(const DcmPhase& p, double t_s) const;
  DcmPhase& NextPhase();

  double omega_;
  int num_steps_ = 0;
  int num_phases_ = 0;
  Eigen::Vector2d xi_start_ = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> xi_eos_;
  std::vector<DcmPhase> phases_;
};

}  // namespace steplab::dcm

#endif  // STEPLAB_DCM_DCM_REFERENCE_H_
