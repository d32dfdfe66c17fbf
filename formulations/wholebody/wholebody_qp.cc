#include "wholebody/wholebody_qp.h"

#include <stdexcept>
#include <vector>

#include "solvers/registry.h"

namespace steplab::wholebody {
namespace {

using humanoid::FootIndex;
using humanoid::FootOfIndex;

using humanoid::kCornersPerFoot;
using model::SparseMatrix;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kForcesPerFoot = 3 * kCornersPerFoot;


// The dofs that move `body` (its own and its ancestors'), ascending.
std::vector<int> DofsMoving(const mjModel* m, int body) {
  while (body > 0 && m->body_dofnum[body] == 0) body = m->body_parentid[body];
  std::vector<int> dofs;
  if (body <= 0) return dofs;
  for (int d = m->body_dofadr[body] + m->body_dofnum[body] - 1; d >= 0; d = m->dof_parentid[d]) {
    dofs.insert(dofs.begin(), d);
  }
  return dofs;
}

// Dof a is dof b or one of its ancestors.
bool IsAncestorOrSelf(const mjModel* m, int a, int b) {
  for (int d = b; d >= 0; d = m->dof_parentid[d]) {
    if (d == a) return true;
  }
  return false;
}

SparseMatrix FromTriplets(int rows, int cols, const std::vector<Eigen::Triplet<double>>& t) {
  SparseMatrix A(rows, cols);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

// Upper triangle over dofs × dofs (all pairs: the structural pattern of JᵀJ
// for a Jacobian whose columns are `dofs`).
SparseMatrix UpperPattern(int n, const std::vector<int>& dofs) {
  std::vector<Eigen::Triplet<double>> t;
  for (int i : dofs) {
    for (int j : dofs) {
      if (i <= j) t.emplace_back(i, j, 1.0);
    }
  }
  return FromTriplets(n, n, t);
}

// Writes dense(row, col) into every structural entry of `pattern`'s layout.
void FillFromDense(const SparseMatrix& pattern, const Eigen::MatrixXd& dense, double* values) {
  int k = 0;
  for (int col = 0; col < pattern.outerSize(); ++col) {
    for (SparseMatrix::InnerIterator it(pattern, col); it; ++it) values[k++] = dense(it.row(), col);
  }
}

}  // namespace

const char* ToString(ContactSet set) {
  switch (set) {
    case ContactSet::kBoth: return "both";
    case ContactSet::kLeft: return "left";
    case ContactSet::kRight: return "right";
  }
  return "?";
}

bool InContact(ContactSet set, walk::Foot foot) {
  return set == ContactSet::kBoth || (set == ContactSet::kLeft) == (foot == walk::Foot::kLeft);
}

struct WholeBodyQp::Phase {
  ContactSet set;
  std::vector<int> feet;  // foot indices in contact, in force-block order
  model::Problem problem;
  model::BlockId qdd, forces, tau;
  model::LinearConstraint* dynamics = nullptr;
  std::array<model::LinearConstraint*, 2> stance{nullptr, nullptr};
  model::QuadraticCost* com = nullptr;
  model::QuadraticCost* swing = nullptr;
  model::QuadraticCost* torso = nullptr;
  model::QuadraticCost* posture = nullptr;
  int swing_foot = -1;
  std::unique_ptr<model::Solver> solver;
  model::Solution solution;
  Eigen::VectorXd stance_rhs;  // 6 entries
};

WholeBodyQp::WholeBodyQp(const humanoid::HumanoidModel& model, const WholeBodyQpSettings& s,
                         const std::string& solver, const model::SolverOptions& options)
    : model_(model), settings_(s), solver_name_(solver), options_(options) {
  if (!(s.friction_coefficient > 0) || !(s.stance_damping_per_s >= 0) || !(s.com_weight > 0) ||
      !(s.swing_weight > 0) || !(s.torso_weight >= 0) || !(s.posture_weight > 0) ||
      !(s.force_regularization > 0) || !(s.torque_regularization > 0)) {
    throw std::invalid_argument(
        "WholeBodyQp: friction coefficient and weights must be positive (torso ≥ 0), damping ≥ 0");
  }
  nv_ = model.nv();
  nu_ = model.nu();
  mass_.setZero(nv_, nv_);
  bias_.setZero(nv_);
  neg_bias_.setZero(nv_);
  qvel_.setZero(nv_);
  jac_com_.setZero(3, nv_);
  jac_com_prev_.setZero(3, nv_);
  jac_torso_.setZero(3, nv_);
  jac_torso_prev_.setZero(3, nv_);
  mj_jacp_.setZero(3, nv_);
  mj_jacr_.setZero(3, nv_);
  for (int f = 0; f < 2; ++f) {
    jac_sole_[f].setZero(6, nv_);
    jac_sole_prev_[f].setZero(6, nv_);
    for (auto& j : jac_corner_[f]) j.setZero(3, nv_);
    for (auto& v : forces_[f]) v.setZero();
    sole_bias_[f].setZero();
    sole_velocity_[f].setZero();
  }
  com_bias_.setZero();
  torso_bias_.setZero();
  torques_.setZero(nu_);
  hessian_.setZero(nv_, nv_);
  gradient_.setZero(nv_);
  for (int p = 0; p < kNumContactSets; ++p) BuildPhase(static_cast<ContactSet>(p));
}

WholeBodyQp::~WholeBodyQp() = default;

void WholeBodyQp::BuildPhase(ContactSet set) {
  const mjModel* m = model_.mj();
  auto phase = std::make_unique<Phase>();
  Phase& ph = *phase;
  ph.set = set;
  for (int f = 0; f < 2; ++f) {
    if (InContact(set, FootOfIndex(f))) {
      ph.feet.push_back(f);
    } else {
      ph.swing_foot = f;
    }
  }
  const int nf = kForcesPerFoot * static_cast<int>(ph.feet.size());
  model::Problem& p = ph.problem;
  ph.qdd = p.AddVariables("joint_accelerations", nv_);  // q̈ (base 6, then joints)
  Eigen::VectorXd f_lower = Eigen::VectorXd::Constant(nf, -kInf), f_upper = Eigen::VectorXd::Constant(nf, kInf);
  for (int c = 0; c < nf / 3; ++c) f_lower[3 * c + 2] = 0.0;  // unilateral: f_z ≥ 0
  ph.forces = p.AddVariables("contact_forces", nf, f_lower, f_upper, Eigen::VectorXd::Zero(nf));
  const Eigen::VectorXd& tmax = model_.torque_limits_nm();
  ph.tau = p.AddVariables("joint_torques", nu_, -tmax, tmax, Eigen::VectorXd::Zero(nu_));

  // Dynamics: [M, −J_cᵀ, −Sᵀ] (q̈, f, τ) = −h.
  std::vector<Eigen::Triplet<double>> t;
  for (int j = 0; j < nv_; ++j) {
    for (int i = 0; i < nv_; ++i) {
      if (IsAncestorOrSelf(m, i, j) || IsAncestorOrSelf(m, j, i)) t.emplace_back(i, j, 1.0);
    }
  }
  for (int k = 0; k < static_cast<int>(ph.feet.size()); ++k) {
    const auto& dofs = model_.foot(FootOfIndex(ph.feet[k])).dofs;
    for (int c = 0; c < kForcesPerFoot; ++c) {
      for (int d : dofs) t.emplace_back(d, nv_ + kForcesPerFoot * k + c, 1.0);
    }
  }
  for (int a = 0; a < nu_; ++a) t.emplace_back(model_.actuated_dofs()[a], nv_ + nf + a, -1.0);
  ph.dynamics = &p.AddLinearConstraint("dynamics", {ph.qdd, ph.forces, ph.tau},
                                       FromTriplets(nv_, nv_ + nf + nu_, t),
                                       Eigen::VectorXd::Zero(nv_), Eigen::VectorXd::Zero(nv_));
  // Stance soles: J_foot q̈ = −J̇ q̇ − k_d v.
  ph.stance_rhs.setZero(6);
  for (int f : ph.feet) {
    std::vector<Eigen::Triplet<double>> ts;
    for (int r = 0; r < 6; ++r) {
      for (int d : model_.foot(FootOfIndex(f)).dofs) ts.emplace_back(r, d, 1.0);
    }
    ph.stance[f] = &p.AddLinearConstraint(f == 0 ? "stance_left" : "stance_right", {ph.qdd},
                                          FromTriplets(6, nv_, ts), Eigen::VectorXd::Zero(6),
                                          Eigen::VectorXd::Zero(6));
  }
  // Friction pyramid: ±f_x − μ f_z ≤ 0, ±f_y − μ f_z ≤ 0 per corner.
  if (nf > 0) {
    const double mu = settings_.friction_coefficient;
    std::vector<Eigen::Triplet<double>> tf;
    const int corners = nf / 3;
    for (int c = 0; c < corners; ++c) {
      for (int axis = 0; axis < 2; ++axis) {
        for (int sign = 0; sign < 2; ++sign) {
          const int row = 4 * c + 2 * axis + sign;
          tf.emplace_back(row, 3 * c + axis, sign == 0 ? 1.0 : -1.0);
          tf.emplace_back(row, 3 * c + 2, -mu);
        }
      }
    }
    p.AddLinearConstraint("friction_pyramid", {ph.forces}, FromTriplets(4 * corners, nf, tf),
                          Eigen::VectorXd::Constant(4 * corners, -kInf),
                          Eigen::VectorXd::Zero(4 * corners));
  }
  // Tasks.
  std::vector<int> all(nv_);
  for (int i = 0; i < nv_; ++i) all[i] = i;
  ph.com = &p.AddQuadraticCost("com_task", {ph.qdd}, UpperPattern(nv_, all), Eigen::VectorXd::Zero(nv_));
  if (ph.swing_foot >= 0) {
    ph.swing = &p.AddQuadraticCost("swing_task", {ph.qdd},
                                   UpperPattern(nv_, model_.foot(FootOfIndex(ph.swing_foot)).dofs),
                                   Eigen::VectorXd::Zero(nv_));
  }
  ph.torso = &p.AddQuadraticCost("torso_task", {ph.qdd},
                                 UpperPattern(nv_, DofsMoving(m, model_.torso_body())),
                                 Eigen::VectorXd::Zero(nv_));
  std::vector<Eigen::Triplet<double>> tp;
  for (int a = 0; a < nu_; ++a) {
    const int d = model_.actuated_dofs()[a];
    tp.emplace_back(d, d, settings_.posture_weight);
  }
  ph.posture = &p.AddQuadraticCost("posture_task", {ph.qdd}, FromTriplets(nv_, nv_, tp),
                                   Eigen::VectorXd::Zero(nv_));
  if (nf > 0) {
    SparseMatrix I(nf, nf);
    I.setIdentity();
    I *= settings_.force_regularization;
    p.AddQuadraticCost("force_regularization", {ph.forces}, I, Eigen::VectorXd::Zero(nf));
  }
  SparseMatrix It(nu_, nu_);
  It.setIdentity();
  It *= settings_.torque_regularization;
  p.AddQuadraticCost("torque_regularization", {ph.tau}, It, Eigen::VectorXd::Zero(nu_));
  p.SealTerms("the whole-body QP (WholeBodyQp)");
  ph.solver = solvers::MakeSolver(solver_name_, options_);
  phases_[static_cast<int>(set)] = std::move(phase);
}

model::Problem& WholeBodyQp::problem(ContactSet set) {
  return phases_[static_cast<int>(set)]->problem;
}

const Eigen::Vector3d& WholeBodyQp::contact_force(walk::Foot foot, int corner) const {
  return forces_[FootIndex(foot)][corner];
}

void WholeBodyQp::ComputeKinematics(const humanoid::MujocoPlant& plant) {
  const mjModel* m = model_.mj();
  // mj_jacSubtreeCom takes a mutable mjData but only reads the kinematics.
  mjData* d = const_cast<mjData*>(plant.data());
  mj_fullM(m, mass_.data(), d->qM);  // symmetric: row/column order does not matter
  for (int i = 0; i < nv_; ++i) {
    bias_[i] = d->qfrc_bias[i] - d->qfrc_passive[i];
    qvel_[i] = d->qvel[i];
  }
  mj_jacSubtreeCom(m, d, mj_jacp_.data(), model_.pelvis_body());
  jac_com_ = mj_jacp_;
  mj_jacBody(m, d, nullptr, mj_jacr_.data(), model_.torso_body());
  jac_torso_ = mj_jacr_;
  for (int f = 0; f < 2; ++f) {
    const humanoid::FootIndices& fi = model_.foot(FootOfIndex(f));
    mj_jacSite(m, d, mj_jacp_.data(), mj_jacr_.data(), fi.sole_site);
    jac_sole_[f].topRows<3>() = mj_jacp_;
    jac_sole_[f].bottomRows<3>() = mj_jacr_;
    sole_velocity_[f].noalias() = jac_sole_[f] * qvel_;
    for (int c = 0; c < kCornersPerFoot; ++c) {
      const Eigen::Vector3d p = plant.corner_position(FootOfIndex(f), c);
      mj_jac(m, d, mj_jacp_.data(), nullptr, p.data(), fi.body);
      jac_corner_[f][c] = mj_jacp_;
    }
  }
  // J̇ q̇ by a backward difference of the Jacobians over the last step.
  const double dt = plant.t_s() - prev_time_s_;
  if (have_prev_ && dt > 0) {
    // (J − J_prev) q̇ as two products: a difference of dynamic matrices
    // would be evaluated into a heap temporary.
    com_bias_.noalias() = jac_com_ * qvel_;
    com_bias_.noalias() -= jac_com_prev_ * qvel_;
    com_bias_ /= dt;
    torso_bias_.noalias() = jac_torso_ * qvel_;
    torso_bias_.noalias() -= jac_torso_prev_ * qvel_;
    torso_bias_ /= dt;
    for (int f = 0; f < 2; ++f) {
      sole_bias_[f].noalias() = jac_sole_[f] * qvel_;
      sole_bias_[f].noalias() -= jac_sole_prev_[f] * qvel_;
      sole_bias_[f] /= dt;
    }
  }
  if (!have_prev_ || dt > 0) {
    jac_com_prev_ = jac_com_;
    jac_torso_prev_ = jac_torso_;
    for (int f = 0; f < 2; ++f) jac_sole_prev_[f] = jac_sole_[f];
    prev_time_s_ = plant.t_s();
    have_prev_ = true;
  }
}

model::Problem& WholeBodyQp::Update(const humanoid::MujocoPlant& plant, ContactSet set,
                                    const WholeBodyTargets& targets) {
  if (targets.joint_acceleration.size() != nu_) {
    throw std::invalid_argument("WholeBodyQp: joint_acceleration needs one entry per actuator");
  }
  ComputeKinematics(plant);
  Phase& ph = *phases_[static_cast<int>(set)];
  const int nf = kForcesPerFoot * static_cast<int>(ph.feet.size());
  // Dynamics values, column by column of the pattern.
  {
    const SparseMatrix& A = ph.dynamics->A();
    double* v = ph.dynamics->mutable_values();
    int k = 0;
    for (int col = 0; col < A.outerSize(); ++col) {
      for (SparseMatrix::InnerIterator it(A, col); it; ++it, ++k) {
        const int row = static_cast<int>(it.row());
        if (col < nv_) {
          v[k] = mass_(row, col);
        } else if (col < nv_ + nf) {
          const int local = col - nv_;
          const int foot = ph.feet[local / kForcesPerFoot];
          const int corner = (local % kForcesPerFoot) / 3, axis = local % 3;
          v[k] = -jac_corner_[foot][corner](axis, row);
        } else {
          v[k] = -1.0;
        }
      }
    }
    neg_bias_ = -bias_;
    ph.dynamics->SetBounds(neg_bias_, neg_bias_);
  }
  for (int f : ph.feet) {
    model::LinearConstraint& c = *ph.stance[f];
    FillFromDense(c.A(), jac_sole_[f], c.mutable_values());
    ph.stance_rhs = -sole_bias_[f] - settings_.stance_damping_per_s * sole_velocity_[f];
    c.SetBounds(ph.stance_rhs, ph.stance_rhs);
  }
  // Task costs: ½ w ‖J q̈ − (a* − J̇ q̇)‖² → P = w JᵀJ, q = −w Jᵀ (a* − J̇ q̇).
  const auto set_task = [&](model::QuadraticCost* cost, const auto& J, const auto& residual,
                            double w) {
    hessian_.noalias() = w * J.transpose() * J;
    FillFromDense(cost->P(), hessian_, cost->mutable_hessian_values());
    gradient_.noalias() = -w * J.transpose() * residual;
    cost->SetLinear(gradient_);
  };
  set_task(ph.com, jac_com_, targets.com_acceleration - com_bias_, settings_.com_weight);
  if (ph.swing != nullptr) {
    set_task(ph.swing, jac_sole_[ph.swing_foot],
             targets.swing_acceleration - sole_bias_[ph.swing_foot], settings_.swing_weight);
  }
  set_task(ph.torso, jac_torso_, targets.torso_angular_acceleration - torso_bias_,
           settings_.torso_weight);
  gradient_.setZero();
  for (int a = 0; a < nu_; ++a) {
    gradient_[model_.actuated_dofs()[a]] = -settings_.posture_weight * targets.joint_acceleration[a];
  }
  ph.posture->SetLinear(gradient_);
  return ph.problem;
}

const model::Solution& WholeBodyQp::Solve(const humanoid::MujocoPlant& plant, ContactSet set,
                                          const WholeBodyTargets& targets) {
  Phase& ph = *phases_[static_cast<int>(set)];
  Update(plant, set, targets);
  ph.solver->Solve(ph.problem, &ph.solution);
  if (model::IsSuccess(ph.solution.status)) {
    torques_ = ph.solution.x.segment(ph.problem.block(ph.tau).offset, nu_);
    const int f0 = ph.problem.block(ph.forces).offset;
    for (int f = 0; f < 2; ++f) {
      for (auto& v : forces_[f]) v.setZero();
    }
    for (int k = 0; k < static_cast<int>(ph.feet.size()); ++k) {
      for (int c = 0; c < kCornersPerFoot; ++c) {
        forces_[ph.feet[k]][c] = ph.solution.x.segment<3>(f0 + kForcesPerFoot * k + 3 * c);
      }
    }
  }
  return ph.solution;
}

}  // namespace steplab::wholebody
