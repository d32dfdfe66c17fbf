#include "dcm/dcm_reference.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace steplab::dcm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Impact(const walk::FootstepPlan& plan, int j) { return plan.steps[j].t_impact_s; }

// Cubic Hermite coefficients on [0, d] from (p0, v0) to (p1, v1).
Eigen::Matrix<double, 2, 4> Hermite(const Eigen::Vector2d& p0, const Eigen::Vector2d& v0,
                                    const Eigen::Vector2d& p1, const Eigen::Vector2d& v1,
                                    double d) {
  Eigen::Matrix<double, 2, 4> a;
  a.col(0) = p0;
  a.col(1) = v0;
  a.col(2) = (3.0 * (p1 - p0) - (2.0 * v0 + v1) * d) / (d * d);
  a.col(3) = (2.0 * (p0 - p1) + (v0 + v1) * d) / (d * d * d);
  return a;
}

}  // namespace

DcmReference::DcmReference(double omega) : omega_(omega) {
  if (!std::isfinite(omega) || omega <= 0.0) {
    throw std::invalid_argument("DcmReference: omega must be finite and > 0, got " +
                                std::to_string(omega));
  }
}

void DcmReference::CheckPlan(const walk::FootstepPlan& plan) {
  const int n = plan.size();
  if (n < 2) throw std::invalid_argument("DcmReference: a footstep plan needs at least 2 steps");
  const double f = plan.double_support_fraction;
  if (!(f >= 0.0 && f < 0.5)) {
    throw std::invalid_argument("DcmReference: double_support_fraction must be in [0, 0.5), got " +
                                std::to_string(f));
  }
  for (int j = 0; j < n; ++j) {
    if (!std::isfinite(Impact(plan, j)) || !plan.steps[j].position.allFinite()) {
      throw std::invalid_argument("DcmReference: footstep " + std::to_string(j) +
                                  " has a non-finite position or impact time");
    }
  }
  if (Impact(plan, 0) > Impact(plan, 1)) {
    throw std::invalid_argument("DcmReference: t_impact of step 0 (walk start) is after step 1's");
  }
  for (int j = 2; j < n; ++j) {
    if (!(Impact(plan, j) > Impact(plan, j - 1))) {
      throw std::invalid_argument("DcmReference: impact times must increase from step 1 on; step " +
                                  std::to_string(j) + " lands at " +
                                  std::to_string(Impact(plan, j)) + " s, not after step " +
                                  std::to_string(j - 1) + " (" +
                                  std::to_string(Impact(plan, j - 1)) + " s)");
    }
  }
}

void DcmReference::Resize(int num_steps) {
  if (static_cast<int>(xi_eos_.capacity()) < num_steps) xi_eos_.reserve(2 * num_steps);
  xi_eos_.resize(num_steps, Eigen::Vector2d::Zero());
  const int max_phases = 2 * num_steps + 2;
  if (static_cast<int>(phases_.capacity()) < max_phases) phases_.reserve(2 * max_phases);
  phases_.resize(max_phases);
  num_steps_ = num_steps;
}

void DcmReference::Generate(const walk::FootstepPlan& plan) {
  CheckPlan(plan);
  Generate(plan, 0.5 * (plan.steps[0].position + plan.steps[1].position));
}

void DcmReference::Generate(const walk::FootstepPlan& plan, const Eigen::Vector2d& xi_start) {
  CheckPlan(plan);
  if (!xi_start.allFinite()) throw std::invalid_argument("DcmReference: xi_start is not finite");
  Resize(plan.size());
  xi_start_ = xi_start;
  Recursion(plan, 1);
  BuildPhases(plan);
}

void DcmReference::Regenerate(const walk::FootstepPlan& plan, int from_step) {
  CheckPlan(plan);
  const int n = plan.size();
  if (from_step < 1 || from_step > n - 2) {
    throw std::invalid_argument("DcmReference::Regenerate: from_step " + std::to_string(from_step) +
                                " outside [1, " + std::to_string(n - 2) + "]");
  }
  if (num_phases_ == 0) throw std::logic_error("DcmReference::Regenerate before Generate");
  Resize(n);
  Recursion(plan, from_step);
  BuildPhases(plan);
}

void DcmReference::Regenerate(const walk::FootstepPlan& plan, int from_step,
                              const Eigen::Vector2d& xi_eos_from_step) {
  CheckPlan(plan);
  const int n = plan.size();
  if (from_step < 1 || from_step > n - 2) {
    throw std::invalid_argument("DcmReference::Regenerate: from_step " + std::to_string(from_step) +
                                " outside [1, " + std::to_string(n - 2) + "]");
  }
  if (!xi_eos_from_step.allFinite()) {
    throw std::invalid_argument("DcmReference::Regenerate: xi_eos is not finite");
  }
  if (num_phases_ == 0) throw std::logic_error("DcmReference::Regenerate before Generate");
  Resize(n);
  Recursion(plan, from_step + 1);
  xi_eos_[from_step] = xi_eos_from_step;
  BuildPhases(plan);
}

// ξ^eos of steps from_step..N−1 (the last step's is r_{N−1}).
void DcmReference::Recursion(const walk::FootstepPlan& plan, int from_step) {
  const int n = plan.size();
  xi_eos_[n - 1] = plan.steps[n - 1].position;
  for (int j = n - 2; j >= from_step; --j) {
    if (j == n - 2) {
      xi_eos_[j] = plan.steps[n - 1].position;
      continue;
    }
    // ξ_j^eos = r_{j+1} + e^{−ωΔ_{j+1}} (ξ_{j+1}^eos − r_{j+1}).
    const Eigen::Vector2d& r = plan.steps[j + 1].position;
    const double d = Impact(plan, j + 2) - Impact(plan, j + 1);
    xi_eos_[j] = r + std::exp(-omega_ * d) * (xi_eos_[j + 1] - r);
  }
}

DcmPhase& DcmReference::NextPhase() { return phases_[num_phases_++]; }

void DcmReference::BuildPhases(const walk::FootstepPlan& plan) {
  const int n = plan.size();
  const double f = plan.double_support_fraction;
  num_phases_ = 0;

  const double t0 = Impact(plan, 0);
  {
    DcmPhase& p = NextPhase();
    p.kind = DcmPhase::Kind::kHold;
    p.t_begin_s = -kInf;
    p.t_end_s = n == 2 ? kInf : t0;
    p.step = 0;
    p.zmp = xi_start_;
  }
  if (n == 2) return;

  // Exponential of step j (1 ≤ j ≤ N−2), and the phase before its SS.
  auto exponential = [&](int j) {
    DcmPhase e;
    e.kind = DcmPhase::Kind::kExponential;
    e.step = j;
    e.zmp = plan.steps[j].position;
    e.xi_eos = xi_eos_[j];
    e.t_eos_s = Impact(plan, j + 1);
    const double dj = Impact(plan, j + 1) - Impact(plan, j);
    e.t_begin_s = Impact(plan, j) + f * dj;
    e.t_end_s = Impact(plan, j + 1) - f * dj;
    return e;
  };
  // The cubic whose double support ends with the single support of `step`
  // (the final one: step N−1).
  auto cubic = [&](int step, double t_begin, const DcmSample& from, double t_end,
                   const DcmSample& to) {
    if (!(t_end > t_begin)) return;  // zero-length double support (f = 0)
    DcmPhase& c = NextPhase();
    c.kind = DcmPhase::Kind::kCubic;
    c.step = step;
    c.t_begin_s = t_begin;
    c.t_end_s = t_end;
    c.a = Hermite(from.xi, from.xi_dot, to.xi, to.xi_dot, t_end - t_begin);
  };

  DcmSample rest;
  rest.xi = xi_start_;
  DcmPhase prev = exponential(1);
  cubic(1, t0, rest, prev.t_begin_s, EvaluatePhase(prev, prev.t_begin_s));
  for (int j = 1; j <= n - 2; ++j) {
    phases_[num_phases_] = prev;
    ++num_phases_;
    const DcmSample end_of_ss = EvaluatePhase(prev, prev.t_end_s);
    if (j + 1 <= n - 2) {
      DcmPhase next = exponential(j + 1);
      cubic(j + 1, prev.t_end_s, end_of_ss, next.t_begin_s, EvaluatePhase(next, next.t_begin_s));
      prev = next;
    } else {
      const double dj = Impact(plan, j + 1) - Impact(plan, j);
      DcmSample final_rest;
      final_rest.xi = plan.steps[n - 1].position;
      final_rest.vrp = final_rest.xi;
      const double t_rest = Impact(plan, j + 1) + f * dj;
      cubic(n - 1, prev.t_end_s, end_of_ss, t_rest, final_rest);
      DcmPhase& h = NextPhase();
      h.kind = DcmPhase::Kind::kHold;
      h.step = n - 1;
      h.zmp = final_rest.xi;
      h.t_begin_s = t_rest;
      h.t_end_s = kInf;
    }
  }
}

const Eigen::Vector2d& DcmReference::xi_eos(int step) const {
  if (step < 1 || step >= num_steps_) {
    throw std::invalid_argument("DcmReference::xi_eos: step " + std::to_string(step) +
                                " outside [1, " + std::to_string(num_steps_ - 1) + "]");
  }
  return xi_eos_[step];
}

int DcmReference::PhaseIndexAt(double t_s) const {
  // Last phase with t_begin ≤ t (phases are sorted and contiguous).
  int lo = 0, hi = num_phases_ - 1;
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    if (phases_[mid].t_begin_s <= t_s) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

DcmSample DcmReference::EvaluatePhase(const DcmPhase& p, double t_s) const {
  DcmSample s;
  switch (p.kind) {
    case DcmPhase::Kind::kHold:
      s.xi = p.zmp;
      s.xi_dot.setZero();
      break;
    case DcmPhase::Kind::kExponential: {
      const double e = std::exp(omega_ * (t_s - p.t_eos_s));
      s.xi = p.zmp + e * (p.xi_eos - p.zmp);
      s.xi_dot = omega_ * e * (p.xi_eos - p.zmp);
      break;
    }
    case DcmPhase::Kind::kCubic: {
      const double u = t_s - p.t_begin_s;
      s.xi = p.a.col(0) + u * (p.a.col(1) + u * (p.a.col(2) + u * p.a.col(3)));
      s.xi_dot = p.a.col(1) + u * (2.0 * p.a.col(2) + u * 3.0 * p.a.col(3));
      break;
    }
  }
  s.vrp = s.xi - s.xi_dot / omega_;
  return s;
}

DcmSample DcmReference::Evaluate(double t_s) const {
  if (num_phases_ == 0) throw std::logic_error("DcmReference::Evaluate before Generate");
  return EvaluatePhase(phases_[PhaseIndexAt(t_s)], t_s);
}

DcmSample DcmReference::ExponentialOf(int step, double t_s) const {
  for (int i = 0; i < num_phases_; ++i) {
    if (phases_[i].kind == DcmPhase::Kind::kExponential && phases_[i].step == step) {
      return EvaluatePhase(phases_[i], t_s);
    }
  }
  throw std::invalid_argument("DcmReference::ExponentialOf: step " + std::to_string(step) +
                              " has no single support");
}

}  // namespace steplab::dcm
