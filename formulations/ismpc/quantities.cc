#include "ismpc/quantities.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ismpc/ismpc_problem.h"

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

namespace {

std::vector<int> Range(int first, int count) {
  std::vector<int> v(count);
  for (int k = 0; k < count; ++k) v[k] = first + k;
  return v;
}

}  // namespace

Quantities::Quantities(const IsmpcProblem& qp)
    : qp_(qp),
      C_(qp.config().control_samples),
      F_(qp.config().max_footsteps),
      delta_(qp.config().delta_s),
      eta_(qp.config().robot.eta()),
      offset_(qp.config().formulation == Formulation::kOffset),
      coefficients_vary_(offset_) {
  const model::Problem& p = qp.problem();
  const IsmpcBlocks& b = qp.blocks();
  const int fx = p.block(b.footstep_x).offset, fy = p.block(b.footstep_y).offset;
  bases_.resize(2 * (C_ + 1) + 2 * C_ + 2 * F_);
  for (int a = 0; a < 2; ++a) {
    const int f0 = a == 0 ? fx : fy;
    for (int s = 0; s < F_; ++s) {
      Base& base = bases_[FootstepBase(s, a)];
      base.e = AffineExpression({f0 + s});
      base.e.mutable_coefficients()[0] = 1.0;
    }
    // Z_0 = the measured ZMP: a constant (Refresh), no column.
    if (offset_) {
      const int vx = p.block(b.zmp_offset_x).offset, vy = p.block(b.zmp_offset_y).offset;
      if (!(vx + C_ <= vy && vy + C_ <= f0)) {
        throw std::logic_error("Quantities: unexpected block order of the offset formulation");
      }
      for (int i = 1; i <= C_; ++i) {
        std::vector<int> cols = {vx + i - 1, vy + i - 1};
        for (int s = 0; s < F_; ++s) cols.push_back(f0 + s);
        bases_[ZmpBase(i, a)].e = AffineExpression(std::move(cols));
      }
      continue;
    }
    const int u0 = p.block(a == 0 ? b.zmp_velocity_x : b.zmp_velocity_y).offset;
    for (int l = 0; l < C_; ++l) {
      Base& base = bases_[VelocityBase(l, a)];
      base.e = AffineExpression({u0 + l});
      base.e.mutable_coefficients()[0] = 1.0;
    }
    for (int i = 1; i <= C_; ++i) {
      Base& base = bases_[ZmpBase(i, a)];
      if (qp.config().formulation == Formulation::kSparse) {
        base.e = AffineExpression({p.block(a == 0 ? b.zmp_x : b.zmp_y).offset + i - 1});
        base.e.mutable_coefficients()[0] = 1.0;
      } else {  // condensed: z_0 + δ Σ_{l<i} u_l
        base.e = AffineExpression(Range(u0, i));
        base.e.mutable_coefficients().setConstant(delta_);
      }
    }
  }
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
  if (offset_) {  // u_l = (z_{l+1} − z_l)/δ
    (*per_base)[ZmpBase(l + 1, a)] += weight / delta_;
    (*per_base)[ZmpBase(l, a)] -= weight / delta_;
  } else {
    (*per_base)[VelocityBase(l, a)] += weight;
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
    case Quantity::Kind::kZmp: per_base[ZmpBase(q.index, a)] = 1.0; break;
    case Quantity::Kind::kZmpVelocity: AddVelocity(q.index, a, 1.0, &per_base); break;
    case Quantity::Kind::kFootstep: per_base[FootstepBase(q.index, a)] = 1.0; break;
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
        per_base[ZmpBase(l, a)] += wc * pc[l] + wv * pv[l];
        AddVelocity(l, a, wc * qc[l] + wv * qv[l], &per_base);
      }
    }
  }
  auto entry = std::make_unique<Entry>();
  entry->q = q;
  entry->com_weight = com_weight;
  entry->com_velocity_weight = com_velocity_weight;
  std::vector<int> columns;
  for (int t = 0; t < static_cast<int>(bases_.size()); ++t) {
    if (per_base[t] == 0.0) continue;
    entry->bases.push_back(t);
    entry->weights.push_back(per_base[t]);
    const std::vector<int>& c = bases_[t].e.columns();
    columns.insert(columns.end(), c.begin(), c.end());
  }
  std::sort(columns.begin(), columns.end());
  columns.erase(std::unique(columns.begin(), columns.end()), columns.end());
  entry->map_begin.push_back(0);
  for (const int t : entry->bases) {
    for (const int col : bases_[t].e.columns()) {
      entry->map.push_back(static_cast<int>(
          std::lower_bound(columns.begin(), columns.end(), col) - columns.begin()));
    }
    entry->map_begin.push_back(static_cast<int>(entry->map.size()));
  }
  entry->e = AffineExpression(std::move(columns));
  // Constant coefficients (condensed, sparse): written once here.
  Eigen::VectorXd& coefficients = entry->e.mutable_coefficients();
  for (size_t t = 0; t < entry->bases.size(); ++t) {
    const Eigen::VectorXd& bc = bases_[entry->bases[t]].e.coefficients();
    for (int k = 0; k < bc.size(); ++k)
      coefficients[entry->map[entry->map_begin[t] + k]] += entry->weights[t] * bc[k];
  }
  entries_.push_back(std::move(entry));
  return entries_.back()->e;
}

void Quantities::RefreshBases(const IsmpcTick& tick) {
  for (int a = 0; a < 2; ++a) bases_[ZmpBase(0, a)].e.set_constant(tick.zmp[a]);
  if (!offset_) {
    if (qp_.config().formulation == Formulation::kCondensed) {
      for (int a = 0; a < 2; ++a)
        for (int i = 1; i <= C_; ++i) bases_[ZmpBase(i, a)].e.set_constant(tick.zmp[a]);
    }
    return;
  }
  // z_i = c_i(f) + R(θ_i) v_i, sample k = i − 1 (ismpc_problem.h); columns
  // (v_x,k, v_y,k, f_a,0..F−1).
  for (int k = 0; k < C_; ++k) {
    const double c = qp_.cos_[k], s = qp_.sin_[k];
    for (int a = 0; a < 2; ++a) {
      AffineExpression& e = bases_[ZmpBase(k + 1, a)].e;
      Eigen::VectorXd& w = e.mutable_coefficients();
      w[0] = a == 0 ? c : s;
      w[1] = a == 0 ? -s : c;
      for (int slot = 0; slot < F_; ++slot) w[2 + slot] = qp_.SlotWeight(slot, k);
      e.set_constant(qp_.data_centre_(a, k));
    }
  }
}

void Quantities::RefreshEntry(Entry* entry, const IsmpcTick& tick) const {
  const int a = static_cast<int>(entry->q.axis);
  double constant =
      entry->com_weight * tick.com[a] + entry->com_velocity_weight * tick.com_velocity[a];
  Eigen::VectorXd& coefficients = entry->e.mutable_coefficients();
  if (coefficients_vary_) coefficients.setZero();
  for (size_t t = 0; t < entry->bases.size(); ++t) {
    const AffineExpression& base = bases_[entry->bases[t]].e;
    const double w = entry->weights[t];
    constant += w * base.constant();
    if (!coefficients_vary_) continue;
    const Eigen::VectorXd& bc = base.coefficients();
    const int* map = entry->map.data() + entry->map_begin[t];
    for (int k = 0; k < bc.size(); ++k) coefficients[map[k]] += w * bc[k];
  }
  entry->e.set_constant(constant);
}

void Quantities::Refresh(const IsmpcTick& tick) {
  if (entries_.empty()) return;
  RefreshBases(tick);
  for (const auto& e : entries_) RefreshEntry(e.get(), tick);
}

}  // namespace steplab::ismpc
