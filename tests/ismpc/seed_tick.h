// A tick of the seed walk for the IS-MPC unit tests: the nominal plan of
// examples/scenarios/seed_nominal.yaml and the IS-MPC objects at t_k.
#ifndef STEPLAB_TESTS_ISMPC_SEED_TICK_H_
#define STEPLAB_TESTS_ISMPC_SEED_TICK_H_

#include <memory>
#include <string>

#include "footsteps/scenario_planning.h"
#include "ismpc/feasibility_region.h"
#include "ismpc/horizon.h"
#include "ismpc/ismpc_problem.h"
#include "ismpc/stability_constraint.h"
#include "ismpc/step_reach.h"
#include "ismpc/step_timing_adaptation.h"
#include "ismpc/tail.h"
#include "scenario/scenario.h"

namespace steplab::ismpc::testing {

inline walk::FootstepPlan SeedPlan() {
  static const walk::FootstepPlan plan = footsteps::PlanScenario(scenario::LoadScenario(
      std::string(STEPLAB_SOURCE_DIR) + "/examples/scenarios/seed_nominal.yaml")).plan;
  return plan;
}

struct SeedTick {
  walk::RobotParams robot = walk::RobotPreset("hrp4_seed");
  walk::FootstepPlan plan = SeedPlan();
  double delta = 0.01;
  int C, P;
  HorizonLayout layout;
  StabilityConstraint stability;
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();
  Eigen::Vector2d dcm = Eigen::Vector2d::Zero();
  StepReach reach;  // slot 0's reach (inactive: the paper's QP)

  SeedTick(TailKind tail, double horizon_s, double preview_s, double delta_s = 0.01,
           Residual residual = Residual::kTruncated)
      : delta(delta_s),
        C(static_cast<int>(std::lround(horizon_s / delta_s))),
        P(static_cast<int>(std::lround(preview_s / delta_s))),
        layout(C, P, MaxAdaptableFootsteps(horizon_s, 0.2, SeedPlan()), delta_s, 0.08, 0.08),
        stability(MakeTail(tail, residual), C, walk::RobotPreset("hrp4_seed").eta(), delta_s) {}

  // Layout, tail and stability row at t_k with the given ZMP and DCM.
  void At(double t_k, const Eigen::Vector2d& zmp_now, const Eigen::Vector2d& dcm_now) {
    zmp = zmp_now;
    dcm = dcm_now;
    layout.Update(plan, t_k);
    TailContext ctx{&layout, &plan, robot.eta(), zmp};
    stability.Update(ctx, dcm);
  }
  FeasibilityRegion Region() const {
    return ComputeFeasibilityRegion(layout, plan, stability, zmp);
  }
  IsmpcTick Tick() const {
    IsmpcTick t;
    t.layout = &layout;
    t.plan = &plan;
    t.nominal = &plan;
    t.stability = &stability;
    t.zmp = zmp;
    t.reach = reach;
    return t;
  }
  // The problem for this tick's sizes in formulation f.
  IsmpcProblemConfig Config(Formulation f) const {
    IsmpcProblemConfig c;
    c.control_samples = C;
    c.max_footsteps = layout.max_adaptable();
    c.delta_s = delta;
    c.formulation = f;
    c.robot = robot;
    return c;
  }
};

// The step timing adaptation's settings for the tick's robot.
inline StepTimingSettings TimingSettings(const SeedTick& t, double margin = 0.0) {
  StepTimingSettings s;
  s.t_min_s = t.robot.t_min_s;
  s.t_max_s = t.robot.t_max_s;
  s.margin_m = margin;
  s.eta = t.robot.eta();
  s.delta_s = t.delta;
  s.d_zx_m = t.robot.d_zx_m;
  s.d_zy_m = t.robot.d_zy_m;
  return s;
}

}  // namespace steplab::ismpc::testing

#endif  // STEPLAB_TESTS_ISMPC_SEED_TICK_H_
