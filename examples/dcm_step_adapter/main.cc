// The DCM controller with the step adapter on the seed's walks (seed §4;
// docs/dcm-controller.md): nominal, 94 N sagittal and 78 N lateral pushes
// during the 6th step, ideal and physical plant, mean-ZMP and constant-ZMP
// adapter forms. Prints one line per run and writes, per run, the files of
// `steplab simulate` to OUT/<run>/ (log.csv, footsteps.csv, summary.json),
// which plot_dcm.py turns into the figures of the doc.
//
//   dcm_step_adapter [--solver NAME] [--out DIR] [--scenarios DIR] [--min-step-width M]
//
// --min-step-width M: a user constraint on the step adapter, added after
// construction and kept by the controller's tick hook (dcm_controller.h,
// SetTickHook): the landing foot's lateral distance from the support foot,
// in the support foot's frame and signed by side, is at least M metres.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "dcm/dcm_from_scenario.h"
#include "footsteps/scenario_planning.h"
#include "model/problem.h"
#include "scenario/scenario.h"
#include "scenario/yaml_reader.h"
#include "sim/output_files.h"
#include "sim/run.h"

namespace {

using steplab::dcm::AdapterForm;

struct RunSpec {
  const char* name;
  const char* scenario;
  steplab::scenario::PlantMode plant;
  AdapterForm form;
};

int Column(const steplab::sim::SimulationLog& log, const std::string& name) {
  const auto& c = log.controller_columns();
  return steplab::sim::SimulationLog::kNumColumns +
         static_cast<int>(std::find(c.begin(), c.end(), name) - c.begin());
}

// The minimum step width: one row [0 1]·r_T over the adapter's step block
// (r_T, the next footstep in the stance frame [m]), added once; the hook sets
// its bounds every tick from the landing foot's side: r_T,y ≥ w for a left
// foot, −r_T,y ≥ w for a right one. The row is held by pointer: no lookup by
// name, no allocation per tick.
void AddMinStepWidth(steplab::dcm::DcmController* controller, double w_min_m) {
  using steplab::model::kInfinity;
  steplab::dcm::StepAdapter& adapter = *controller->step_adapter();
  steplab::model::SparseMatrix row(1, 2);
  row.insert(0, 1) = 1.0;
  row.makeCompressed();
  steplab::model::LinearConstraint* width = &adapter.problem().AddLinearConstraint(
      "min_step_width", {adapter.step_block()}, row, Eigen::VectorXd::Constant(1, -kInfinity),
      Eigen::VectorXd::Constant(1, kInfinity));
  controller->SetTickHook(
      [width, w_min_m](const steplab::dcm::DcmController& c, steplab::model::Problem&) {
        const bool left = c.adapter_tick().landing_foot == steplab::walk::Foot::kLeft;
        width->mutable_lower()(0) = left ? w_min_m : -kInfinity;
        width->mutable_upper()(0) = left ? kInfinity : -w_min_m;
      });
}

// The smallest lateral distance of footstep j (≥ 2) from footstep j−1, in
// j−1's frame, signed by j's side [m].
double MinStepWidth(const steplab::walk::FootstepPlan& plan) {
  double w = INFINITY;
  for (int j = 2; j < plan.size(); ++j) {
    const steplab::walk::Footstep& s = plan.steps[j - 1];
    const Eigen::Vector2d d = plan.steps[j].position - s.position;
    const double lateral = -std::sin(s.yaw_rad) * d.x() + std::cos(s.yaw_rad) * d.y();
    w = std::min(w, plan.steps[j].foot == steplab::walk::Foot::kLeft ? lateral : -lateral);
  }
  return w;
}

void Usage(const char* argv0, FILE* to) {
  std::fprintf(to,
               "usage: %s [--solver NAME] [--out DIR] [--scenarios DIR] [--min-step-width M]\n"
               "  --solver NAME          the step adapter's QP solver (default ipopt)\n"
               "  --out DIR              where the runs' files go (default dcm_runs)\n"
               "  --scenarios DIR        the seed scenarios (default examples/scenarios)\n"
               "  --min-step-width M     the landing foot at least M [m] sideways from the\n"
               "                         support foot, in its frame (a user constraint kept\n"
               "                         by the tick hook); M in (0, 1) m, default none\n",
               argv0);
}

}  // namespace

int main(int argc, char** argv) {
  std::string solver = "ipopt", out = "dcm_runs",
              scenarios = std::string(STEPLAB_SOURCE_DIR) + "/examples/scenarios";
  double min_step_width_m = 0;  // none
  for (int i = 1; i < argc; i += 2) {
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      Usage(argv[0], stdout);
      return 0;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "dcm_step_adapter: %s needs a value\n", argv[i]);
      Usage(argv[0], stderr);
      return 2;
    }
    if (!std::strcmp(argv[i], "--solver")) solver = argv[i + 1];
    else if (!std::strcmp(argv[i], "--out")) out = argv[i + 1];
    else if (!std::strcmp(argv[i], "--scenarios")) scenarios = argv[i + 1];
    else if (!std::strcmp(argv[i], "--min-step-width")) {
      char* end = nullptr;
      min_step_width_m = std::strtod(argv[i + 1], &end);
      if (end == argv[i + 1] || *end != '\0' || !(min_step_width_m > 0 && min_step_width_m < 1)) {
        std::fprintf(stderr,
                     "dcm_step_adapter: --min-step-width: expected a width in (0, 1) m, got '%s'\n",
                     argv[i + 1]);
        return 2;
      }
    } else {
      std::fprintf(stderr, "dcm_step_adapter: unknown option '%s'\n", argv[i]);
      Usage(argv[0], stderr);
      return 2;
    }
  }
  using steplab::scenario::PlantMode;
  const std::vector<RunSpec> runs = {
      {"nominal_ideal", "seed_nominal", PlantMode::kIdeal, AdapterForm::kMeanZmp},
      {"nominal_physical", "seed_nominal", PlantMode::kPhysical, AdapterForm::kMeanZmp},
      {"sagittal_ideal", "seed_push_sagittal", PlantMode::kIdeal, AdapterForm::kMeanZmp},
      {"sagittal_physical", "seed_push_sagittal", PlantMode::kPhysical, AdapterForm::kMeanZmp},
      {"sagittal_ideal_constant_zmp", "seed_push_sagittal", PlantMode::kIdeal,
       AdapterForm::kConstantZmp},
      {"lateral_ideal", "seed_push_lateral", PlantMode::kIdeal, AdapterForm::kMeanZmp},
      {"lateral_physical", "seed_push_lateral", PlantMode::kPhysical, AdapterForm::kMeanZmp},
      {"lateral_ideal_constant_zmp", "seed_push_lateral", PlantMode::kIdeal,
       AdapterForm::kConstantZmp},
  };
  std::printf(
      "%-28s %-9s %7s %6s %7s %7s %7s %9s %9s %9s %8s %9s %9s\n", "run", "verdict", "adapted",
      "replan", "dx6[m]", "dy6[m]", "dt6[s]", "dcmerr[m]", "vrpout[m]", "vrpout_p", "median_us",
      "wall[s]", "width[m]");
  try {
    for (const RunSpec& spec : runs) {
      steplab::scenario::Scenario s =
          steplab::scenario::LoadScenario(scenarios + "/" + spec.scenario + ".yaml");
      s.plant = spec.plant;
      const steplab::walk::FootstepPlan nominal = steplab::footsteps::PlanScenario(s).plan;
      steplab::scenario::YamlReader reader(s.ControllerSection("dcm"), s.file, "controller.dcm");
      steplab::dcm::DcmSettings settings = steplab::dcm::ParseDcmSettings(reader, s.robot);
      settings.solver = solver;
      settings.adapter.form = spec.form;
      auto controller = steplab::dcm::MakeDcmController(s, nominal, settings, "--solver");
      if (min_step_width_m > 0) AddMinStepWidth(controller.get(), min_step_width_m);
      steplab::sim::SimulateOverrides flags;
      flags.controller = "dcm";
      flags.solver = solver;
      const steplab::sim::RunReport report =
          steplab::sim::RunWithController(s, nominal, *controller, flags);
      steplab::sim::WriteRunOutputs(out + "/" + spec.name, report);

      const steplab::sim::SimulationResult& r = report.result;
      const int j = 6;  // the footstep the pushed swing lands (the seed's 6th step)
      const double dx = r.executed.steps[j].position.x() - nominal.steps[j].position.x();
      const double dy = r.executed.steps[j].position.y() - nominal.steps[j].position.y();
      const double dt = r.executed.steps[j].t_impact_s - nominal.steps[j].t_impact_s;
      // VRP outside the support polygon: over the run, and from the push on.
      const double t_push = r.pushes.empty() ? 1e300 : r.pushes[0].t_begin_s;
      double out_push = 0;
      const int c = Column(r.log, "vrp_outside_m");
      for (int row = 0; row < r.log.rows(); ++row) {
        if (r.log.value(row, steplab::sim::SimulationLog::kT) >= t_push) {
          out_push = std::max(out_push, r.log.value(row, c));
        }
      }
      std::printf("%-28s %-9s %7d %6d %7.4f %7.4f %7.3f %9.2e %9.4f %9.4f %8.0f %9.2f %9.4f\n",
                  spec.name,
                  r.verdict.fell ? "fell" : (r.verdict.recovered ? "recovered" : "standing"),
                  r.plan_change.steps_adapted, controller->stats().replans, dx, dy, dt,
                  controller->stats().max_dcm_error_m, controller->vrp_monitor().summary().max_outside_m,
                  r.pushes.empty() ? 0.0 : out_push, r.solve_time.median_us, r.wall_time_s,
                  MinStepWidth(r.executed));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dcm_step_adapter: %s\n", e.what());
    return 1;
  }
  return 0;
}
