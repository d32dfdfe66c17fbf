// The whole-body QP on recorded ticks (issue #19): native solvers against
// Ipopt on the same problems; its solution checked against MuJoCo's own
// inverse dynamics (mj_rne, mj_applyFT: not the QP's matrices), the friction
// pyramid and the model's torque limits; infeasibility reported as a status
// with the last good torques kept; no allocation per tick.
//
// The ticks are recorded along a walk of the whole-body QP alone (no walking
// controller, as in standing_test.cc): the ZMP command is the DCM feedback
// z = ξ + (k/η)(ξ − ξ*) with ξ* moving from the feet's midpoint onto the left
// foot, a plan of the two initial feet and a step of each foot, ξ* onto the
// landed right foot after the first; recorded every 100 physics ticks up to
// the right foot's single support: both feet, left only, right only.
//
// Its own executable: counting_malloc.h wraps malloc and operator new.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "counting_malloc.h"
#include "humanoid/humanoid_model.h"
#include "humanoid/mujoco_plant.h"
#include "model/solution.h"
#include "model/solver.h"
#include "solvers/registry.h"
#include "walk/robot.h"
#include "wholebody/wholebody_qp.h"
#include "wholebody/wholebody_walker.h"

namespace steplab::wholebody {
namespace {

using humanoid::kCornersPerFoot;

// A recorded tick: the state one physics step before (so that the QP's
// finite-difference J̇ q̇ is that of the loop) and the state solved at, the
// walker's targets and contact set there.
struct RecordedTick {
  mjData* before = nullptr;
  mjData* now = nullptr;
  ContactSet contacts = ContactSet::kBoth;
  WholeBodyTargets targets;
  double t_s = 0;
};

struct Recording {
  std::unique_ptr<humanoid::HumanoidModel> model;
  std::vector<RecordedTick> ticks;
  int count[kNumContactSets] = {0, 0, 0};
};

walk::FootstepPlan WalkPlan(const humanoid::HumanoidModel& model) {
  const double half = 0.5 * model.walking_foot_distance_m();
  walk::FootstepPlan plan;
  walk::Footstep right, left;
  right.foot = walk::Foot::kRight;
  right.position = {0.0, -half};
  left.foot = walk::Foot::kLeft;
  left.position = {0.0, half};
  left.t_impact_s = 1.0;
  walk::Footstep step1 = right, step2 = left;
  step1.position = {0.1, -half};
  step1.t_impact_s = 1.8;
  step2.position = {0.2, half};
  step2.t_impact_s = 5.4;
  plan.steps = {right, left, step1, step2};
  plan.double_support_fraction = 0.2;
  return plan;
}

const Recording& TheRecording() {
  static const Recording* recording = [] {
    auto* r = new Recording;
    r->model = std::make_unique<humanoid::HumanoidModel>();
    const humanoid::HumanoidModel& model = *r->model;
    const mjModel* m = model.mj();
    humanoid::MujocoPlant plant(model);
    const walk::FootstepPlan plan = WalkPlan(model);
    plant.Reset(0.0, plan.steps[1], plan.steps[0]);
    const walk::RobotParams lip = model.LipParams(walk::RobotPreset("hrp4_seed"));
    WholeBodyWalker walker(model, lip, WalkerSettings(), WholeBodyQpSettings(), "auto");
    walker.Reset(plant);
    const double eta = lip.eta();
    const Eigen::Vector2d mid = 0.5 * (plan.steps[0].position + plan.steps[1].position);
    const Eigen::Vector2d left = plan.steps[1].position, right = plan.steps[2].position;
    double t_landed = 0;
    int landed = 0;
    mjData* before = mj_makeData(m);
    control::ControlCommand command;
    for (int k = 0; k < 2900; ++k) {
      const double t = plant.t_s();
      if (k % 10 == 0) {
        Eigen::Vector2d target;
        if (landed == 0) {
          target = mid + std::clamp((t - 0.3) / 0.6, 0.0, 1.0) * (left - mid);
        } else {
          target = left + std::min(1.0, (t - t_landed) / 0.2) * (right - left);
        }
        const Eigen::Vector2d dcm = plant.com().head<2>() + plant.com_velocity().head<2>() / eta;
        command.zmp = dcm + (3.0 / eta) * (dcm - target);
        walker.SetCommand(plant, command, plan);
      }
      const humanoid::ContactReading contacts = plant.ReadContacts();
      const PhysicsTick tick = walker.Tick(plant, plan, contacts);
      if (tick.touchdown.happened) {
        ++landed;
        t_landed = t;
      }
      if (k > 0 && k % 100 == 0) {
        RecordedTick rec;
        rec.before = before;
        before = mj_makeData(m);
        rec.now = mj_makeData(m);
        mj_copyData(rec.now, m, plant.data());
        rec.contacts = tick.contacts;
        rec.targets = walker.targets();
        rec.t_s = t;
        ++r->count[static_cast<int>(tick.contacts)];
        r->ticks.push_back(rec);
      }
      mj_copyData(before, m, plant.data());
      plant.Step(walker.torques(), Eigen::Vector2d::Zero());
    }
    mj_deleteData(before);
    return r;
  }();
  return *recording;
}

// Writes the recorded tick into `plant` and `qp`: the step before (Update
// only, for J̇ q̇), then the tick itself. Returns its problem.
model::Problem& UpdateAt(const RecordedTick& rec, humanoid::MujocoPlant* plant, WholeBodyQp* qp) {
  const mjModel* m = plant->model().mj();
  mj_copyData(plant->data(), m, rec.before);
  qp->Update(*plant, rec.contacts, rec.targets);
  mj_copyData(plant->data(), m, rec.now);
  return qp->Update(*plant, rec.contacts, rec.targets);
}

Eigen::VectorXd BlockOf(const model::Problem& p, const model::Solution& s, const char* name) {
  const model::VariableBlock& b = p.block(p.block_id(name));
  return s.x.segment(b.offset, b.size);
}

TEST(WholeBodyQpRecording, CoversEveryContactSet) {
  const Recording& r = TheRecording();
  EXPECT_GE(r.count[0], 5);
  EXPECT_GE(r.count[1], 2);
  EXPECT_GE(r.count[2], 2);
  std::printf("recorded %zu ticks: both %d, left %d, right %d\n", r.ticks.size(), r.count[0],
              r.count[1], r.count[2]);
}

// Every solver at tolerance ε = 1e-9 (absolute primal and dual residual,
// unscaled). The QP is strongly convex with modulus at least
// μ = min(torque, force regularisation) = 1e-6 (the task Hessians only add
// curvature), so a point whose dual residual is ε lies within ε/μ of the
// optimum: two such points within 2ε/μ = 2e-3 N·m in τ.
TEST(WholeBodyQpAgreement, NativeSolversMatchIpopt) {
  const Recording& r = TheRecording();
  humanoid::MujocoPlant plant(*r.model);
  const WholeBodyQpSettings settings;
  WholeBodyQp qp(*r.model, settings, "auto");
  const double tolerance = 1e-9;
  const double torque_tolerance_nm =
      2 * tolerance / std::min(settings.torque_regularization, settings.force_regularization);
  const model::SolverOptions options = {{"tolerance", tolerance}};
  auto ipopt = solvers::MakeSolver("ipopt", options);
  for (const RecordedTick& rec : r.ticks) {
    model::Problem& p = UpdateAt(rec, &plant, &qp);
    model::Solution reference;
    ipopt->Solve(p, &reference);
    ASSERT_TRUE(model::IsSuccess(reference.status)) << model::ToString(reference.status);
    const Eigen::VectorXd tau_ref = BlockOf(p, reference, "joint_torques");
    for (const char* name : {"dense", "pdas", "sparse"}) {
      auto solver = solvers::MakeSolver(name, options);
      model::Solution s;
      solver->Solve(p, &s);
      ASSERT_TRUE(model::IsSuccess(s.status)) << name << " at t = " << rec.t_s;
      const Eigen::VectorXd tau = BlockOf(p, s, "joint_torques");
      EXPECT_LE(std::abs(s.objective - reference.objective),
                1e-6 * std::max(1.0, std::abs(reference.objective)))
          << name << " at t = " << rec.t_s << " (" << ToString(rec.contacts) << ")";
      EXPECT_LE((tau - tau_ref).lpNorm<Eigen::Infinity>(), torque_tolerance_nm)
          << name << " at t = " << rec.t_s << " (" << ToString(rec.contacts) << ")";
    }
  }
}

// M q̈ + c − passive − Sᵀτ − Σ J_cᵀ f by MuJoCo (mj_rne, armature, mj_applyFT).
Eigen::VectorXd DynamicsResidual(const mjModel* m, const mjData* state, const Eigen::VectorXd& qdd,
                                 const Eigen::VectorXd& tau, const std::vector<int>& feet,
                                 const Eigen::VectorXd& forces,
                                 const humanoid::HumanoidModel& model, double* scale) {
  mjData* d = mj_makeData(m);
  mj_copyData(d, m, state);
  const int nv = m->nv;
  for (int i = 0; i < nv; ++i) d->qacc[i] = qdd[i];
  Eigen::VectorXd r(nv), applied = Eigen::VectorXd::Zero(nv);
  mj_rne(m, d, 1, r.data());  // M q̈ + c without the armature (MuJoCo adds it in mj_inverse)
  for (int i = 0; i < nv; ++i) r[i] += m->dof_armature[i] * qdd[i] - d->qfrc_passive[i];
  for (int a = 0; a < m->nu; ++a) {
    const int joint = m->actuator_trnid[2 * a];
    r[m->jnt_dofadr[joint]] -= m->actuator_gear[6 * a] * tau[a];
  }
  for (size_t k = 0; k < feet.size(); ++k) {
    const humanoid::FootIndices& fi = model.foot(feet[k] == 0 ? walk::Foot::kLeft : walk::Foot::kRight);
    const mjtNum* xmat = d->xmat + 9 * fi.body;
    for (int c = 0; c < kCornersPerFoot; ++c) {
      const int g = fi.corner_geoms[c];
      mjtNum point[3], zero[3] = {0, 0, 0}, force[3];
      for (int i = 0; i < 3; ++i) {
        point[i] = d->geom_xpos[3 * g + i] - m->geom_size[3 * g] * xmat[3 * i + 2];
        force[i] = forces[12 * k + 3 * c + i];
      }
      mj_applyFT(m, d, force, zero, point, fi.body, applied.data());
    }
  }
  mj_deleteData(d);
  *scale = std::max(r.lpNorm<Eigen::Infinity>(), applied.lpNorm<Eigen::Infinity>());
  return r - applied;
}

// The solution "auto" returns with the default tolerance ε = 1e-6 (absolute
// primal residual of the QP's rows and bounds), checked row by row against
// MuJoCo's inverse dynamics: the residual is within ε plus rounding
// (1e-12 of the largest generalised force); forces in the pyramid and torques
// in the ctrlrange within ε.
constexpr double kTolerance = 1e-6;

TEST(WholeBodyQpSolution, SatisfiesMujocoDynamicsFrictionAndLimits) {
  const Recording& r = TheRecording();
  const mjModel* m = r.model->mj();
  humanoid::MujocoPlant plant(*r.model);
  WholeBodyQp qp(*r.model, WholeBodyQpSettings(), "auto");
  for (const RecordedTick& rec : r.ticks) {
    mj_copyData(plant.data(), m, rec.before);
    qp.Update(plant, rec.contacts, rec.targets);
    mj_copyData(plant.data(), m, rec.now);
    const model::Solution& s = qp.Solve(plant, rec.contacts, rec.targets);
    ASSERT_TRUE(model::IsSuccess(s.status));
    const model::Problem& p = qp.problem(rec.contacts);
    std::vector<int> feet;
    for (int f = 0; f < 2; ++f) {
      if (InContact(rec.contacts, f == 0 ? walk::Foot::kLeft : walk::Foot::kRight)) feet.push_back(f);
    }
    const Eigen::VectorXd forces = BlockOf(p, s, "contact_forces");
    double scale = 0;  // the largest generalised force in the balance [N, N·m]
    const Eigen::VectorXd res = DynamicsResidual(m, rec.now, BlockOf(p, s, "joint_accelerations"),
                                                 qp.torques(), feet, forces, *r.model, &scale);
    EXPECT_LE(res.lpNorm<Eigen::Infinity>(), kTolerance + 1e-12 * scale)
        << "t = " << rec.t_s << " (" << ToString(rec.contacts) << ")";
    const double mu = qp.settings().friction_coefficient;
    for (int c = 0; c < forces.size() / 3; ++c) {
      const Eigen::Vector3d f = forces.segment<3>(3 * c);
      EXPECT_GE(f.z(), -kTolerance) << "corner " << c << " at t = " << rec.t_s;
      EXPECT_LE(std::abs(f.x()), mu * f.z() + kTolerance) << "corner " << c << " at t = " << rec.t_s;
      EXPECT_LE(std::abs(f.y()), mu * f.z() + kTolerance) << "corner " << c << " at t = " << rec.t_s;
    }
    for (int a = 0; a < m->nu; ++a) {
      EXPECT_GE(qp.torques()[a], m->actuator_ctrlrange[2 * a] - kTolerance) << "actuator " << a;
      EXPECT_LE(qp.torques()[a], m->actuator_ctrlrange[2 * a + 1] + kTolerance) << "actuator " << a;
    }
  }
}

// hrp4_class.xml with every actuator's ctrlrange set to ±limit, written to
// the test's temporary directory.
std::string ModelWithTorqueLimits(double limit_nm) {
  std::ifstream in(humanoid::DefaultModelPath());
  std::stringstream text;
  text << in.rdbuf();
  const std::string limit = std::to_string(limit_nm);
  const std::string out_text = std::regex_replace(
      text.str(), std::regex("ctrlrange=\"[^\"]*\""), "ctrlrange=\"-" + limit + " " + limit + "\"");
  const std::string path = testing::TempDir() + "/hrp4_class_tiny_torques.xml";
  std::ofstream(path) << out_text;
  return path;
}

// ±0.5 N·m on every joint and a near-frictionless floor (μ = 1e-4): the
// straight posture (all joints at 0, gravity through the joint axes) can be
// held with vertical forces, the bent walking posture cannot (it would need
// horizontal ground forces to keep the feet still while the legs fold). With
// ±0.5 N·m alone the walking posture is feasible: the QP lets the robot fold
// (measured, issue #19's brief). Every solver must say primal_infeasible,
// and torques() and the contact forces keep the straight posture's solution.
TEST(WholeBodyQpInfeasible, ReportedWithTheLastGoodTorquesKept) {
  const humanoid::HumanoidModel model(ModelWithTorqueLimits(0.5));
  ASSERT_NEAR(model.torque_limits_nm().maxCoeff(), 0.5, 1e-12);
  const mjModel* m = model.mj();
  humanoid::MujocoPlant plant(model);
  walk::Footstep left, right;
  left.position = {0.0, 0.5 * model.walking_foot_distance_m()};
  right.position = {0.0, -0.5 * model.walking_foot_distance_m()};
  right.foot = walk::Foot::kRight;
  WholeBodyTargets targets;
  targets.joint_acceleration.setZero(model.nu());
  WholeBodyQpSettings settings;
  settings.friction_coefficient = 1e-4;
  for (const char* name : {"auto", "dense", "pdas", "sparse", "ipopt"}) {
    WholeBodyQp qp(model, settings, name);
    mj_resetData(m, plant.data());  // qpos0: the straight posture, at rest
    mj_forward(m, plant.data());
    const model::Solution& good = qp.Solve(plant, ContactSet::kBoth, targets);
    ASSERT_TRUE(model::IsSuccess(good.status)) << name << ": " << good.message;
    const Eigen::VectorXd tau_good = qp.torques();
    const Eigen::Vector3d force_good = qp.contact_force(walk::Foot::kLeft, 0);
    EXPECT_GT(force_good.z(), 0) << name;
    plant.Reset(0.0, left, right);  // the walking posture
    const model::Solution& bad = qp.Solve(plant, ContactSet::kBoth, targets);
    EXPECT_EQ(bad.status, model::SolveStatus::kPrimalInfeasible)
        << name << ": " << model::ToString(bad.status) << ", " << bad.message;
    EXPECT_EQ(qp.torques(), tau_good) << name;
    EXPECT_EQ(qp.contact_force(walk::Foot::kLeft, 0), force_good) << name;
  }
}

// The back-ends alone: after their first solve (which sizes their
// workspaces), re-solving the whole-body QP of each recorded tick allocates
// nothing, with every native solver (one solver per contact set, as
// WholeBodyQp makes them). Ipopt is left out: it allocates inside every solve
// (its own data structures), which is why the loop uses the native solvers.
TEST(WholeBodyQpAllocation, NativeBackendsNoneAfterTheFirstSolve) {
  const Recording& r = TheRecording();
  const mjModel* m = r.model->mj();
  humanoid::MujocoPlant plant(*r.model);
  WholeBodyQp qp(*r.model, WholeBodyQpSettings(), "auto");
  for (const char* name : {"auto", "dense", "pdas", "sparse"}) {
    std::unique_ptr<model::Solver> solvers[kNumContactSets];
    model::Solution solutions[kNumContactSets];
    for (auto& s : solvers) s = solvers::MakeSolver(name);
    bool warm[kNumContactSets] = {false, false, false};
    for (const RecordedTick& rec : r.ticks) {
      const int set = static_cast<int>(rec.contacts);
      mj_copyData(plant.data(), m, rec.now);
      model::Problem& p = qp.Update(plant, rec.contacts, rec.targets);
      const long allocations = test_support::CountAllocations(
          [&] { solvers[set]->Solve(p, &solutions[set]); });
      EXPECT_TRUE(model::IsSuccess(solutions[set].status)) << name << " at t = " << rec.t_s;
      if (warm[set]) {
        EXPECT_EQ(allocations, 0) << name << " at t = " << rec.t_s << " (" << ToString(rec.contacts)
                                  << ")";
      }
      warm[set] = true;
    }
  }
}

// The same for WholeBodyQp::Update + Solve, the walker's tick: nothing
// allocates once each contact set has been solved once (Update writes every
// value into preallocated storage; the Jacobian rates are two products, not
// a product of a temporary difference).
TEST(WholeBodyQpAllocation, UpdateAndSolveNoneAfterTheFirstTick) {
  const Recording& r = TheRecording();
  const mjModel* m = r.model->mj();
  humanoid::MujocoPlant plant(*r.model);
  for (const char* name : {"auto", "dense", "pdas", "sparse"}) {
    WholeBodyQp qp(*r.model, WholeBodyQpSettings(), name);
    bool warm[kNumContactSets] = {false, false, false};
    for (const RecordedTick& rec : r.ticks) {
      if (warm[static_cast<int>(rec.contacts)]) continue;
      warm[static_cast<int>(rec.contacts)] = true;
      mj_copyData(plant.data(), m, rec.now);
      qp.Solve(plant, rec.contacts, rec.targets);
    }
    for (const RecordedTick& rec : r.ticks) {
      long allocations = 0;
      model::SolveStatus status = model::SolveStatus::kNotSolved;
      mj_copyData(plant.data(), m, rec.before);
      allocations += test_support::CountAllocations(
          [&] { qp.Update(plant, rec.contacts, rec.targets); });
      mj_copyData(plant.data(), m, rec.now);
      allocations += test_support::CountAllocations(
          [&] { status = qp.Solve(plant, rec.contacts, rec.targets).status; });
      EXPECT_TRUE(model::IsSuccess(status)) << name << " at t = " << rec.t_s;
      EXPECT_EQ(allocations, 0) << name << " at t = " << rec.t_s << " (" << ToString(rec.contacts)
                                << ")";
    }
  }
}

}  // namespace
}  // namespace steplab::wholebody
