#include "footsteps/timing_nlp.h"

#include <cmath>
#include <stdexcept>

#include "footsteps/dual2.h"
#include "model/qp_data.h"

namespace steplab::footsteps {

namespace {

// Dual numbers of step j's two times: (t_{j−1}, t_j) as variables 0 and 1.
void StepDuals(const Eigen::VectorXd& x, int j, Dual2* t_prev, Dual2* t_j) {
  *t_prev = Dual2::Variable(j > 0 ? x[j - 1] : 0.0, 0);
  *t_j = Dual2::Variable(x[j], 1);
}

// Tridiagonal upper pattern: (i, i) then (i, i+1), for i = 0..m−1.
std::vector<model::SparsityEntry> TridiagonalPattern(int m) {
  std::vector<model::SparsityEntry> p;
  for (int i = 0; i < m; ++i) {
    p.emplace_back(i, i);
    if (i + 1 < m) p.emplace_back(i, i + 1);
  }
  return p;
}
// Index of (i, i) and (i, i+1) in TridiagonalPattern.
int DiagonalSlot(int i) { return 2 * i; }
int OffDiagonalSlot(int i) { return 2 * i + 1; }

// Adds w · (2×2 Hessian of step j's local function) into tridiagonal values.
void AddStepHessian(const Dual2& f, int j, double w, double* values) {
  values[DiagonalSlot(j)] += w * f.h[2];
  if (j > 0) {
    values[DiagonalSlot(j - 1)] += w * f.h[0];
    values[OffDiagonalSlot(j - 1)] += w * f.h[1];
  }
}

}  // namespace

StepCostTerm::StepCostTerm(const TimingProblem* problem, model::BlockId times)
    : NonlinearCost("step_cost", {times}), problem_(problem) {}

double StepCostTerm::Evaluate(const Eigen::VectorXd& x) const {
  double f = 0;
  for (int j = 0; j < problem_->num_free(); ++j) {
    f += problem_->StepCost(j, j > 0 ? x[j - 1] : 0.0, x[j]);
  }
  return f;
}

void StepCostTerm::FillGradient(const Eigen::VectorXd& x,
                                Eigen::Ref<Eigen::VectorXd> gradient) const {
  gradient.setZero();
  for (int j = 0; j < problem_->num_free(); ++j) {
    Dual2 a, b;
    StepDuals(x, j, &a, &b);
    const Dual2 f = problem_->StepCost(j, a, b);
    if (j > 0) gradient[j - 1] += f.g[0];
    gradient[j] += f.g[1];
  }
}

std::vector<model::SparsityEntry> StepCostTerm::HessianPattern() const {
  return TridiagonalPattern(problem_->num_free());
}

void StepCostTerm::FillHessian(const Eigen::VectorXd& x, double* values) const {
  const int m = problem_->num_free();
  for (int i = 0; i < 2 * m - 1; ++i) values[i] = 0;
  for (int j = 0; j < m; ++j) {
    Dual2 a, b;
    StepDuals(x, j, &a, &b);
    AddStepHessian(problem_->StepCost(j, a, b), j, 1.0, values);
  }
}

StepLimitTerm::StepLimitTerm(const TimingProblem* problem, model::BlockId times, Kind kind,
                             double margin)
    : NonlinearConstraint(kind == Kind::kTurn ? "step_turn" : "step_distance", {times},
                          problem->num_free()),
      problem_(problem),
      kind_(kind) {
  const int m = problem->num_free();
  const PlannerSettings& s = problem->settings;
  if (kind == Kind::kTurn) {
    lower = Eigen::VectorXd::Constant(m, -s.theta_max_rad + margin);
    upper = Eigen::VectorXd::Constant(m, s.theta_max_rad - margin);
  } else {
    lower = Eigen::VectorXd::Constant(m, -model::kInfinity);
    upper = Eigen::VectorXd::Constant(m, s.d_max_m * s.d_max_m - margin);
  }
}

namespace {
template <typename T>
T LimitQuantity(const TimingProblem& p, StepLimitTerm::Kind kind, int j, const T& a, const T& b) {
  T dt, dx[2], dth;
  p.StepQuantities(j, a, b, &dt, dx, &dth);
  return kind == StepLimitTerm::Kind::kTurn ? dth : dx[0] * dx[0] + dx[1] * dx[1];
}
}  // namespace

void StepLimitTerm::Evaluate(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g) const {
  for (int j = 0; j < rows(); ++j) {
    g[j] = LimitQuantity<double>(*problem_, kind_, j, j > 0 ? x[j - 1] : 0.0, x[j]);
  }
}

std::vector<model::SparsityEntry> StepLimitTerm::JacobianPattern() const {
  std::vector<model::SparsityEntry> p;
  for (int j = 0; j < rows(); ++j) {
    if (j > 0) p.emplace_back(j, j - 1);
    p.emplace_back(j, j);
  }
  return p;
}

void StepLimitTerm::FillJacobian(const Eigen::VectorXd& x, double* values) const {
  int n = 0;
  for (int j = 0; j < rows(); ++j) {
    Dual2 a, b;
    StepDuals(x, j, &a, &b);
    const Dual2 q = LimitQuantity(*problem_, kind_, j, a, b);
    if (j > 0) values[n++] = q.g[0];
    values[n++] = q.g[1];
  }
}

std::vector<model::SparsityEntry> StepLimitTerm::HessianPattern() const {
  return TridiagonalPattern(rows());
}

void StepLimitTerm::FillHessian(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda,
                                double* values) const {
  for (int i = 0; i < 2 * rows() - 1; ++i) values[i] = 0;
  for (int j = 0; j < rows(); ++j) {
    Dual2 a, b;
    StepDuals(x, j, &a, &b);
    AddStepHessian(LimitQuantity(*problem_, kind_, j, a, b), j, lambda[j], values);
  }
}

void BuildTimingNlp(const TimingProblem* problem, const std::vector<double>& initial,
                    model::Problem* nlp, double margin) {
  CheckTimingProblem(*problem, initial);
  if (nlp->num_blocks() != 0) throw std::invalid_argument("BuildTimingNlp: problem not empty");
  const int m = problem->num_free();
  const PlannerSettings& s = problem->settings;
  const double t_a = problem->anchor.t_impact_s;
  Eigen::VectorXd lo(m), hi(m), x0(m);
  for (int j = 0; j < m; ++j) {
    lo[j] = t_a + (j + 1) * (s.t_min_s + margin);
    hi[j] = t_a + (j + 1) * (s.t_max_s - margin);
    x0[j] = initial[j];
  }
  const model::BlockId t = nlp->AddVariables("impact_times", m, lo, hi, x0);

  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd d_lo(m), d_hi(m);
  for (int j = 0; j < m; ++j) {
    entries.emplace_back(j, j, 1.0);
    if (j > 0) entries.emplace_back(j, j - 1, -1.0);
    d_lo[j] = s.t_min_s + margin + (j == 0 ? t_a : 0.0);
    d_hi[j] = s.t_max_s - margin + (j == 0 ? t_a : 0.0);
  }
  model::SparseMatrix A(m, m);
  A.setFromTriplets(entries.begin(), entries.end());
  nlp->AddLinearConstraint("step_durations", {t}, A, d_lo, d_hi);
  if (problem->closed) {
    model::SparseMatrix a(1, m);
    a.insert(0, std::max(0, m - 2)) = 1.0;
    a.makeCompressed();
    nlp->AddLinearConstraint("arrival", {t}, a,
                             Eigen::VectorXd::Constant(1, problem->arrival_time_s + margin),
                             Eigen::VectorXd::Constant(1, model::kInfinity));
  }
  nlp->AddNonlinearCost(std::make_shared<StepCostTerm>(problem, t));
  nlp->AddNonlinearConstraint(
      std::make_shared<StepLimitTerm>(problem, t, StepLimitTerm::Kind::kDistanceSquared, margin));
  nlp->AddNonlinearConstraint(
      std::make_shared<StepLimitTerm>(problem, t, StepLimitTerm::Kind::kTurn, margin));
}

}  // namespace steplab::footsteps
