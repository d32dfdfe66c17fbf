// A downstream project's minimum step width for the DCM controller's step
// adapter (issue #18), against the installed headers: a user linear
// constraint added to the adapter's QP after construction, its bounds set
// every tick by the controller's tick hook, run in closed loop with
// `--solver auto` on the seed pushes, with and without it.
//
//   dcm_min_step_width SCENARIO   (examples/scenarios/seed_push_sagittal.yaml;
//                                   its sibling seed_push_lateral.yaml is run too)
//
// The width: the landing foot's lateral distance from the support foot, in
// the support foot's frame, signed by side (left foot: +y), at least
// kMinWidth_m. With steplab's default stance region (|r_T,y ∓ ℓ| ≤ 0.025 m,
// ℓ = 0.2 m) no step is narrower than 0.175 m and both pushes put the pushed
// step there; 0.19 m lies between that edge and the nominal 0.2 m.
// Exit status 0 when, on both pushes, the plain run has a step narrower than
// the minimum, the constrained one has none (1 mm), and both recover.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>

#include <steplab/dcm/dcm_controller.h>
#include <steplab/dcm/dcm_from_scenario.h>
#include <steplab/footsteps/scenario_planning.h>
#include <steplab/model/problem.h>
#include <steplab/scenario/scenario.h>
#include <steplab/sim/run.h>

namespace {

using namespace steplab;

constexpr double kMinWidth_m = 0.19;
constexpr double kTolerance_m = 1e-3;

// One row [0 1]·r_T over the adapter's step block (r_T [m], stance frame);
// the hook writes its bounds from the landing side, through the pointer kept
// here (no lookup by name, no allocation per tick).
void AddMinStepWidth(dcm::DcmController* controller, double w_min_m) {
  dcm::StepAdapter& adapter = *controller->step_adapter();
  model::SparseMatrix row(1, 2);
  row.insert(0, 1) = 1.0;
  row.makeCompressed();
  model::LinearConstraint* width = &adapter.problem().AddLinearConstraint(
      "min_step_width", {adapter.step_block()}, row,
      Eigen::VectorXd::Constant(1, -model::kInfinity),
      Eigen::VectorXd::Constant(1, model::kInfinity));
  controller->SetTickHook([width, w_min_m](const dcm::DcmController& c, model::Problem&) {
    const bool left = c.adapter_tick().landing_foot == walk::Foot::kLeft;
    width->mutable_lower()(0) = left ? w_min_m : -model::kInfinity;
    width->mutable_upper()(0) = left ? model::kInfinity : -w_min_m;
  });
}

// The smallest width of footsteps 2.. of a plan [m].
double MinWidth(const walk::FootstepPlan& plan) {
  double w = INFINITY;
  for (int j = 2; j < plan.size(); ++j) {
    const walk::Footstep& s = plan.steps[j - 1];
    const Eigen::Vector2d d = plan.steps[j].position - s.position;
    const double lateral = -std::sin(s.yaw_rad) * d.x() + std::cos(s.yaw_rad) * d.y();
    w = std::min(w, plan.steps[j].foot == walk::Foot::kLeft ? lateral : -lateral);
  }
  return w;
}

struct Outcome {
  bool recovered = false;
  int steps_adapted = 0, qp_failures = 0;
  double min_width_m = 0;
};

Outcome Run(const std::string& file, bool constrained) {
  const scenario::Scenario s = scenario::LoadScenario(file);
  const walk::FootstepPlan nominal = footsteps::PlanScenario(s).plan;
  std::unique_ptr<dcm::DcmController> controller =
      dcm::MakeDcmController(s, nominal, std::string("auto"));
  if (constrained) AddMinStepWidth(controller.get(), kMinWidth_m);
  sim::SimulateOverrides flags;
  flags.controller = "dcm";
  flags.solver = "auto";
  const sim::RunReport report = sim::RunWithController(s, nominal, *controller, flags);
  Outcome o;
  o.recovered = report.result.verdict.recovered && !report.result.verdict.fell;
  o.steps_adapted = report.result.plan_change.steps_adapted;
  o.qp_failures = report.result.qp_failures;
  o.min_width_m = MinWidth(report.result.executed);
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s SCENARIO (the seed sagittal push)\n", argv[0]);
    return 2;
  }
  const std::string sagittal = argv[1];
  const std::string::size_type slash = sagittal.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : sagittal.substr(0, slash);
  int failures = 0;
  try {
    for (const std::string& file : {sagittal, dir + "/seed_push_lateral.yaml"}) {
      const Outcome plain = Run(file, false), wide = Run(file, true);
      std::printf("%s: smallest step width plain %.4f m (%s), with w_min %.3f m: %.4f m (%s, %d "
                  "steps adapted, %d QP failures)\n",
                  file.c_str(), plain.min_width_m, plain.recovered ? "recovered" : "not recovered",
                  kMinWidth_m, wide.min_width_m, wide.recovered ? "recovered" : "not recovered",
                  wide.steps_adapted, wide.qp_failures);
      if (!(plain.min_width_m < kMinWidth_m - kTolerance_m)) {
        std::printf("FAIL: the plain run never steps narrower than w_min (nothing to show)\n");
        ++failures;
      }
      if (!(wide.min_width_m >= kMinWidth_m - kTolerance_m)) {
        std::printf("FAIL: a step narrower than w_min with the constraint\n");
        ++failures;
      }
      if (!wide.recovered || wide.qp_failures != 0 || wide.steps_adapted == 0) {
        std::printf("FAIL: with the constraint: not recovered, QP failures or no adaptation\n");
        ++failures;
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dcm_min_step_width: %s\n", e.what());
    return 1;
  }
  return failures == 0 ? 0 : 1;
}
