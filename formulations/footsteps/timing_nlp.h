// The timing problem (timing_problem.h) written over the modelling layer, as
// an NLP for Ipopt (or any model::Solver supporting kNLP).
//
// Variables: block "impact_times" (t_0..t_{M−1} of the free steps), bounds
// t_a + (j+1)·t_min ≤ t_j ≤ t_a + (j+1)·t_max (t_a: the anchor's time).
// Linear constraints: "step_durations" t_min ≤ t_j − t_{j−1} ≤ t_max (row 0
// against t_a); "arrival" t_{M−2} ≥ t_arrival for closed walks.
// Nonlinear terms, each over two consecutive impact times per step (sparse,
// declared patterns; derivatives from dual numbers on the same templated
// code the Ceres formulation uses, exact first and second derivatives of the
// C¹ piecewise-cubic interpolant):
//   StepCostTerm         Σ_j K_t/Δt_j² + K_x‖Δx_j‖²            (gradient, Hessian)
//   StepDistanceTerm     ‖Δx_j‖² ≤ d_max²   (squared: smooth)   (Jacobian, Hessian)
//   StepTurnTerm         −θ_max ≤ Δθ_j ≤ θ_max                  (Jacobian, Hessian)
// Using impact times instead of the durations Ceres uses keeps every
// nonlinear row on two variables.
#ifndef STEPLAB_FOOTSTEPS_TIMING_NLP_H_
#define STEPLAB_FOOTSTEPS_TIMING_NLP_H_

#include <memory>
#include <vector>

#include "footsteps/timing_problem.h"
#include "model/nonlinear_term.h"
#include "model/problem.h"

namespace steplab::footsteps {

class StepCostTerm : public model::NonlinearCost {
 public:
  StepCostTerm(const TimingProblem* problem, model::BlockId times);
  double Evaluate(const Eigen::VectorXd& x) const override;
  void FillGradient(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> gradient) const override;
  bool HasHessian() const override { return true; }
  std::vector<model::SparsityEntry> HessianPattern() const override;
  void FillHessian(const Eigen::VectorXd& x, double* values) const override;

 private:
  const TimingProblem* problem_;
};

// Per-step quantity q_j(t_{j−1}, t_j) as constraint rows; Kind selects it.
class StepLimitTerm : public model::NonlinearConstraint {
 public:
  enum class Kind { kDistanceSquared, kTurn };
  StepLimitTerm(const TimingProblem* problem, model::BlockId times, Kind kind, double margin = 0.0);
  void Evaluate(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g) const override;
  std::vector<model::SparsityEntry> JacobianPattern() const override;
  void FillJacobian(const Eigen::VectorXd& x, double* values) const override;
  bool HasHessian() const override { return true; }
  std::vector<model::SparsityEntry> HessianPattern() const override;
  void FillHessian(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda,
                   double* values) const override;

 private:
  const TimingProblem* problem_;
  Kind kind_;
};

// Builds the NLP above into `nlp` (empty), started at `initial_times_s`.
// Every limit is tightened by `margin` (in its own unit: s, m², rad) so that
// a solution within the solver's tolerance still meets the true limits.
void BuildTimingNlp(const TimingProblem* problem, const std::vector<double>& initial_times_s,
                    model::Problem* nlp, double margin = 0.0);

}  // namespace steplab::footsteps

#endif  // STEPLAB_FOOTSTEPS_TIMING_NLP_H_
