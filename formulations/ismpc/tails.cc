#include <cmath>
#include <stdexcept>

#include "ismpc/anticipative_tail.h"
#include "ismpc/periodic_tail.h"
#include "ismpc/tail.h"
#include "ismpc/truncated_tail.h"

namespace steplab::ismpc {

void TruncatedTail::Evaluate(const TailContext& /*context*/, TailSum* sum) const {
  sum->g.setZero();
  sum->b.setZero();
}

void PeriodicTail::Evaluate(const TailContext& context, TailSum* sum) const {
  const HorizonLayout& layout = *context.layout;
  const int C = layout.control_samples();
  const double a = std::exp(-context.eta * layout.delta_s());  // e^{−ηδ}
  const double eC = std::pow(a, C);
  const double r = eC / (1.0 - eC);
  double e = 1.0;
  for (int i = 0; i < C; ++i, e *= a) sum->g[i] = r * e;
  sum->b.setZero();
}

void AnticipativeTail::Evaluate(const TailContext& context, TailSum* sum) const {
  const HorizonLayout& layout = *context.layout;
  const walk::FootstepPlan& plan = *context.plan;
  const int C = layout.control_samples(), P = layout.preview_samples();
  const double delta = layout.delta_s();
  const double a = std::exp(-context.eta * delta);
  const double eC = std::pow(a, C);
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  if (P > C) {
    Eigen::Vector2d prev = SupportCentre(plan, layout.sample(C + 1));
    b = eC * (prev - context.zmp) / delta;
    sum->g.setConstant(-eC);
    double e = eC * a;  // e^{−(C+1)ηδ}
    for (int i = C + 1; i < P; ++i, e *= a) {
      const Eigen::Vector2d next = SupportCentre(plan, layout.sample(i + 1));
      b += e * (next - prev) / delta;
      prev = next;
    }
  } else {
    sum->g.setZero();  // no preview: the ZMP stays at x_z^{k+C}
  }
  if (residual_ == Residual::kPeriodic) {
    // The first P velocities (decided and conjectured) repeat for ever.
    const double eP = std::pow(a, P);
    const double r = eP / (1.0 - eP);
    double e = 1.0;
    for (int i = 0; i < C; ++i, e *= a) sum->g[i] += r * (e + sum->g[i]);
    b *= 1.0 + r;
  }
  sum->b = b;
}

std::unique_ptr<Tail> MakeTail(TailKind kind, Residual residual) {
  switch (kind) {
    case TailKind::kTruncated:
      return std::make_unique<TruncatedTail>();
    case TailKind::kPeriodic:
      return std::make_unique<PeriodicTail>();
    case TailKind::kAnticipative:
      return std::make_unique<AnticipativeTail>(residual);
  }
  throw std::invalid_argument("MakeTail: unknown tail kind");
}

}  // namespace steplab::ismpc
