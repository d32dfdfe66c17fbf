#include "ismpc/quantities.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ismpc/ismpc_formulation.h"

namespace steplab::ismpc {

const char* ToString(Quantity::Kind kind) {
  switch (kind) {
    case Quantity::Kind::kZmp: return "ZMP";
    case Quantity::Kind::kZmpVelocity: return "ZMP velocity";
    case Quantity::Kind::kCom: return "CoM";
    case Quantity::Kind::kComVelocity: return "CoM velocity";
    case Quantity::Kind::kDcm: return "DCM";
    case Quantity::Kind::kFootstep: return "footstep";
  }
  return "?";
}

Quantities::Quantities(const IsmpcFormulation& qp)
    : qp_(qp),
      C_(qp.config().control_samples),
      F_(qp.config().max_footsteps),
      delta_(qp.config().delta_s),
      eta_(qp.config().robot.eta()),
      bases_(C_, F_) {
  const model::Problem& p = qp.problem();
  const IsmpcBlocks& b = qp.blocks();
  for (int a = 0; a < 2; ++a) {
    const int f0 = p.block(a == 0 ? b.footstep_x : b.footstep_y).offset;
    for (int s = 0; s < F_; ++s) {
      AffineExpression& e = bases_.footstep(s, a);
      e = AffineExpression({f0 + s});
      e.mutable_coefficients()[0] = 1.0;
    }
  }
  // Z_0 = the measured ZMP: a constant (Refresh), no column.
  qp.SetUpQuantityBases(&bases_);
}

void Quantities::CheckIndex(const Quantity& q) const {
  int hi = C_;  // samples 0..C
  if (q.kind == Quantity::Kind::kZmpVelocity) hi = C_ - 1;
  if (q.kind == Quantity::Kind::kFootstep) hi = F_ - 1;
  if (q.index < 0 || q.index > hi || (q.axis != Axis::kX && q.axis != Axis::kY)) {
    throw std::invalid_argument(std::string("IS-MPC quantity: ") + ToString(q.kind) + " index " +
                                std::to_string(q.index) + " outside [0, " + std::to_string(hi) +
                                "]" +
                                (q.kind == Quantity::Kind::kFootstep
                                     ? " (footstep slots, max_footsteps)"
                                     : " (horizon samples, C = " + std::to_string(C_) + ")"));
  }
}

void Quantities::AddVelocity(int l, int a, double weight, std::vector<double>* per_base) const {
  if (bases_.velocities_are_differences) {  // u_l = (z_{l+1} − z_l)/δ
    (*per_base)[bases_.ZmpIndex(l + 1, a)] += weight / delta_;
    (*per_base)[bases_.ZmpIndex(l, a)] -= weight / delta_;
  } else {
    (*per_base)[bases_.VelocityIndex(l, a)] += weight;
  }
}

const AffineExpression& Quantities::Get(const Quantity& q) {
  for (const auto& e : entries_)
    if (e->q == q) return e->e;
  CheckIndex(q);
  const int a = static_cast<int>(q.axis);
  std::vector<double> per_base(bases_.size(), 0.0);
  double com_weight = 0.0, com_velocity_weight = 0.0;
  switch (q.kind) {
    case Quantity::Kind::kZmp: per_base[bases_.ZmpIndex(q.index, a)] = 1.0; break;
    case Quantity::Kind::kZmpVelocity: AddVelocity(q.index, a, 1.0, &per_base); break;
    case Quantity::Kind::kFootstep: per_base[bases_.FootstepIndex(q.index, a)] = 1.0; break;
    default: {
      // The exact LIP over one sample with ż = u_l constant (c − z(t) is a
      // sum of cosh and sinh; z(t) = z_l + u_l t):
      //   c_{l+1} = ch c_l + (sh/η) ċ_l + (1 − ch) z_l + (δ − sh/η) u_l
      //   ċ_{l+1} = η sh c_l + ch ċ_l − η sh z_l + (1 − ch) u_l
      // c_i, ċ_i as (c_0, ċ_0, z_l, u_l) weights, l < i.
      const double ch = std::cosh(eta_ * delta_), sh = std::sinh(eta_ * delta_);
      const int i = q.index;
      Eigen::VectorXd pc = Eigen::VectorXd::Zero(std::max(i, 1)), qc = pc, pv = pc, qv = pc;
      double ac = 1.0, bc = 0.0, av = 0.0, bv = 1.0;
      for (int l = 0; l < i; ++l) {
        const Eigen::VectorXd pc1 = ch * pc + (sh / eta_) * pv, qc1 = ch * qc + (sh / eta_) * qv;
        const Eigen::VectorXd pv1 = eta_ * sh * pc + ch * pv, qv1 = eta_ * sh * qc + ch * qv;
        const double ac1 = ch * ac + (sh / eta_) * av, bc1 = ch * bc + (sh / eta_) * bv;
        const double av1 = eta_ * sh * ac + ch * av, bv1 = eta_ * sh * bc + ch * bv;
        pc = pc1;
        qc = qc1;
        pv = pv1;
        qv = qv1;
        pc[l] += 1.0 - ch;
        qc[l] += delta_ - sh / eta_;
        pv[l] += -eta_ * sh;
        qv[l] += 1.0 - ch;
        ac = ac1;
        bc = bc1;
        av = av1;
        bv = bv1;
      }
      double wc = 1.0, wv = 0.0;  // the CoM
      if (q.kind == Quantity::Kind::kComVelocity) {
        wc = 0.0;
        wv = 1.0;
      } else if (q.kind == Quantity::Kind::kDcm) {
        wv = 1.0 / eta_;
      }
      com_weight = wc * ac + wv * av;
      com_velocity_weight = wc * bc + wv * bv;
      for (int l = 0; l < i; ++l) {
        per_base[bases_.ZmpIndex(l, a)] += wc * pc[l] + wv * pv[l];
        AddVelocity(l, a, wc * qc[l] + wv * qv[l], &per_base);
      }
    }
  }
  auto entry = std::make_unique<Entry>();
  entry->q = q;
  entry->com_weight = com_weight;
  entry->com_velocity_weight = com_velocity_weight;
  std::vector<int> columns;
  for (int t = 0; t < bases_.size(); ++t) {
    if (per_base[t] == 0.0) continue;
    entry->bases.push_back(t);
    entry->weights.push_back(per_base[t]);
    const std::vector<int>& c = bases_[t].columns();
    columns.insert(columns.end(), c.begin(), c.end());
  }
  std::sort(columns.begin(), columns.end());
  columns.erase(std::unique(columns.begin(), columns.end()), columns.end());
  entry->map_begin.push_back(0);
  for (const int t : entry->bases) {
    for (const int col : bases_[t].columns()) {
      entry->map.push_back(static_cast<int>(
          std::lower_bound(columns.begin(), columns.end(), col) - columns.begin()));
    }
    entry->map_begin.push_back(static_cast<int>(entry->map.size()));
  }
  entry->e = AffineExpression(std::move(columns));
  // Constant coefficients (condensed, sparse): written once here.
  Eigen::VectorXd& coefficients = entry->e.mutable_coefficients();
  for (size_t t = 0; t < entry->bases.size(); ++t) {
    const Eigen::VectorXd& bc = bases_[entry->bases[t]].coefficients();
    for (int k = 0; k < bc.size(); ++k)
      coefficients[entry->map[entry->map_begin[t] + k]] += entry->weights[t] * bc[k];
  }
  entries_.push_back(std::move(entry));
  return entries_.back()->e;
}

void Quantities::RefreshEntry(Entry* entry, const IsmpcTick& tick) const {
  const int a = static_cast<int>(entry->q.axis);
  double constant =
      entry->com_weight * tick.com[a] + entry->com_velocity_weight * tick.com_velocity[a];
  Eigen::VectorXd& coefficients = entry->e.mutable_coefficients();
  if (bases_.coefficients_vary) coefficients.setZero();
  for (size_t t = 0; t < entry->bases.size(); ++t) {
    const AffineExpression& base = bases_[entry->bases[t]];
    const double w = entry->weights[t];
    constant += w * base.constant();
    if (!bases_.coefficients_vary) continue;
    const Eigen::VectorXd& bc = base.coefficients();
    const int* map = entry->map.data() + entry->map_begin[t];
    for (int k = 0; k < bc.size(); ++k) coefficients[map[k]] += w * bc[k];
  }
  entry->e.set_constant(constant);
}

void Quantities::Refresh(const IsmpcTick& tick) {
  if (entries_.empty()) return;
  for (int a = 0; a < 2; ++a) bases_.zmp(0, a).set_constant(tick.zmp[a]);
  qp_.RefreshQuantityBases(tick, &bases_);
  for (const auto& e : entries_) RefreshEntry(e.get(), tick);
}

}  // namespace steplab::ismpc
