// Prototyping constraints on IS-MPC without editing formulations/, written
// once over formulation-independent quantities (ismpc/quantity.h) so that
// it runs unchanged in the condensed, sparse and offset formulations:
//
//   "com_velocity_limit": |ẏ_c| ≤ v_com at horizon samples 10, 20, ..., C
//     (the lateral CoM velocity, exact LIP from the measured state; the
//     default 0.15 m/s is plain IS-MPC's measured peak in this scenario,
//     0.150 m/s, so that the bound binds at the peaks of the sway);
//   "zmp_velocity_limit": |ẋ_z|, |ẏ_z| ≤ v_zmp(t) over every sample, v_zmp a
//     parameter: 2 v_zmp for the first second of the walk, then v_zmp (the
//     tick hook sets it: no lookup, no allocation; the controller re-syncs);
//   a ZMP margin (RestrictZmpRegion): the ZMP box the QP, the feasibility
//     region and the timing adaptation use shrinks; the plant's foot does not.
//
// Runs the seed sagittal push on the physical plant, plain and with the
// constraints, and prints what the closed-loop log measured. With --check
// it exits 1 unless, in the constrained run, the walk recovered and the
// logged lateral CoM velocity stayed within v_com + --check-tolerance
// outside the push and the second after it. These bounds are outside
// IS-MPC's stability theory (docs/ismpc.md): a tighter v_com makes QPs
// infeasible (measured: 0.13 m/s, 109 failed QPs, recovers; 0.14 m/s falls).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "footsteps/scenario_planning.h"
#include "ismpc/ismpc_controller.h"
#include "scenario/scenario.h"
#include "sim/run.h"
#include "sim/simulation.h"
#include "solvers/registry.h"

using namespace steplab;

namespace {

struct Options {
  ismpc::Formulation formulation = ismpc::Formulation::kOffset;
  std::string solver = "auto";
  std::string scenario =
      std::string(STEPLAB_SOURCE_DIR) + "/examples/scenarios/seed_push_sagittal.yaml";
  double v_com_mps = 0.15;
  double v_zmp_mps = 1.5;
  double margin_m = 0.0;
  bool check = false;
  double check_tolerance_mps = 0.0;
};

void PrintHelp() {
  std::printf(
      "usage: ismpc_custom_constraint [options]\n"
      "  --formulation F        IS-MPC formulation, %s (default offset)\n"
      "  --solver NAME          QP back-end, auto|sparse|dense|pdas|ipopt|... (default auto)\n"
      "  --v-com MPS            lateral CoM velocity bound [m/s], > 0 (default 0.15)\n"
      "  --v-zmp MPS            ZMP velocity limit [m/s], > 0 (default 1.5)\n"
      "  --zmp-margin M         ZMP margin per side [m], 0 <= M < d_z/2 (default 0)\n"
      "  --scenario PATH        scenario file (default examples/scenarios/seed_push_sagittal.yaml)\n"
      "  --check                exit 1 unless the constrained run recovered and kept |CoM\n"
      "                         velocity y| <= v-com + tolerance outside the push (+1 s)\n"
      "  --check-tolerance MPS  [m/s], >= 0 (default 0)\n"
      "  --help                 this text\n",
      ismpc::FormulationChoices());
}

[[noreturn]] void Bad(const std::string& message) {
  std::fprintf(stderr, "ismpc_custom_constraint: %s (see --help)\n", message.c_str());
  std::exit(2);
}

double Number(const std::string& flag, const char* text, bool positive) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v) || (positive ? !(v > 0) : !(v >= 0))) {
    Bad(flag + ": expected a finite number " + (positive ? "> 0" : ">= 0") + ", got '" + text +
        "'");
  }
  return v;
}

Options Parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      PrintHelp();
      std::exit(0);
    }
    if (a == "--check") {
      o.check = true;
      continue;
    }
    if (i + 1 >= argc) Bad("unknown option or missing value: '" + a + "'");
    const char* v = argv[++i];
    if (a == "--formulation") {
      try {
        o.formulation = ismpc::ParseFormulation(v);
      } catch (const std::exception& e) {
        Bad(std::string("--formulation: ") + e.what());
      }
    } else if (a == "--solver") {
      o.solver = v;
      bool known = false;
      for (const std::string& n : solvers::SolverNames()) known = known || n == o.solver;
      if (!known) Bad("--solver: unknown back-end '" + o.solver + "'");
    } else if (a == "--v-com") {
      o.v_com_mps = Number(a, v, true);
    } else if (a == "--v-zmp") {
      o.v_zmp_mps = Number(a, v, true);
    } else if (a == "--zmp-margin") {
      o.margin_m = Number(a, v, false);
    } else if (a == "--scenario") {
      o.scenario = v;
    } else if (a == "--check-tolerance") {
      o.check_tolerance_mps = Number(a, v, false);
    } else {
      Bad("unknown option '" + a + "'");
    }
  }
  return o;
}

struct Outcome {
  sim::SimulationResult result;
  double max_zmp_speed_mps = 0;  // after the first second
  double max_com_vy_mps = 0;     // outside the push and the second after it
  double peak_com_vy_mps = 0;    // over the whole run
};

// The constraints of this example, on any formulation.
void AddConstraints(const Options& o, double t0_s, ismpc::IsmpcController* controller) {
  using ismpc::Axis;
  const int C = controller->settings().control_samples();
  std::vector<ismpc::Row> com;
  for (int i = 10; i <= C; i += 10) com.emplace_back(ismpc::ComVelocityAt(i, Axis::kY));
  const int R = static_cast<int>(com.size());
  controller->AddLinearConstraint("com_velocity_limit", com,
                                  ismpc::Bound::Fixed(Eigen::VectorXd::Constant(R, -o.v_com_mps)),
                                  ismpc::Bound::Fixed(Eigen::VectorXd::Constant(R, o.v_com_mps)));
  std::vector<ismpc::Row> zmp;
  for (int i = 0; i < C; ++i) {
    zmp.emplace_back(ismpc::ZmpVelocityAt(i, Axis::kX));
    zmp.emplace_back(ismpc::ZmpVelocityAt(i, Axis::kY));
  }
  ismpc::Parameter& v = controller->AddParameter("v_zmp", 2 * o.v_zmp_mps);
  controller->AddLinearConstraint("zmp_velocity_limit", zmp,
                                  ismpc::Bound::Scaled(v, -Eigen::VectorXd::Ones(2 * C)),
                                  ismpc::Bound::Scaled(v, Eigen::VectorXd::Ones(2 * C)));
  const double v_max = o.v_zmp_mps;
  controller->SetTickHook([&v, v_max, t0_s](const ismpc::IsmpcController& c, model::Problem&) {
    v.Set(c.state().t_s < t0_s + 1.0 ? 2 * v_max : v_max);  // a store: no allocation
  });
  if (o.margin_m > 0) controller->RestrictZmpRegion(o.margin_m, o.margin_m);
}

Outcome Run(const Options& o, const scenario::Scenario& sc, const walk::FootstepPlan& nominal,
            bool constrained) {
  ismpc::IsmpcSettings s;
  s.solver = o.solver;
  s.formulation = o.formulation;
  s.sampling_s = sc.timing.control_period_s;
  ismpc::IsmpcController controller(s, sc.robot, nominal, solvers::MakeSolver(o.solver));
  const double t0 = nominal.steps[0].t_impact_s;
  if (constrained) AddConstraints(o, t0, &controller);
  sim::SimulationConfig config = sim::MakeSimulationConfig(sc, nominal);
  config.plant = scenario::PlantMode::kPhysical;
  Outcome out;
  out.result = sim::Simulate(config, nominal, controller);
  const sim::SimulationLog& log = out.result.log;
  using L = sim::SimulationLog;
  const double dt = config.control_period_s;
  for (int k = 0; k + 1 < log.rows(); ++k) {
    const double t = log.value(k, L::kT);
    if (t >= t0 + 1.0) {
      const Eigen::Vector2d z0(log.value(k, L::kZmpX), log.value(k, L::kZmpY));
      const Eigen::Vector2d z1(log.value(k + 1, L::kZmpX), log.value(k + 1, L::kZmpY));
      out.max_zmp_speed_mps =
          std::max(out.max_zmp_speed_mps, ((z1 - z0) / dt).lpNorm<Eigen::Infinity>());
    }
    bool near_push = false;
    for (const lip::TimedPush& p : out.result.pushes)
      near_push = near_push || (t >= p.t_begin_s && t <= p.t_end_s + 1.0);
    out.peak_com_vy_mps = std::max(out.peak_com_vy_mps, std::abs(log.value(k, L::kComdotY)));
    if (!near_push)
      out.max_com_vy_mps = std::max(out.max_com_vy_mps, std::abs(log.value(k, L::kComdotY)));
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = Parse(argc, argv);
  scenario::Scenario sc;
  walk::FootstepPlan nominal;
  try {
    sc = scenario::LoadScenario(o.scenario);
    nominal = footsteps::PlanScenario(sc).plan;
    const double half = 0.5 * std::min(sc.robot.d_zx_m, sc.robot.d_zy_m);
    if (!(o.margin_m < half)) {
      Bad("--zmp-margin: " + std::to_string(o.margin_m) + " m, expected < d_z/2 = " +
          std::to_string(half) + " m");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ismpc_custom_constraint: %s\n", e.what());
    return 2;
  }
  Outcome constrained;
  try {
    std::printf("%s, physical plant, formulation %s, solver %s; v_com %.3f m/s, v_zmp %.3f m/s, "
                "zmp margin %.3f m\n",
                sc.description.c_str(), ismpc::ToString(o.formulation), o.solver.c_str(),
                o.v_com_mps, o.v_zmp_mps, o.margin_m);
    for (const bool with : {false, true}) {
      const Outcome r = Run(o, sc, nominal, with);
      std::printf("%-16s max |com velocity y| %.3f m/s (outside the push +1 s %.3f), max |zmp "
                  "velocity| after 1 s %.3f m/s, qp fails %d, %s: %s\n",
                  with ? "with the limits" : "plain IS-MPC", r.peak_com_vy_mps, r.max_com_vy_mps,
                  r.max_zmp_speed_mps, r.result.qp_failures,
                  r.result.verdict.fell ? "fell" : "walking", r.result.verdict.detail.c_str());
      if (with) constrained = r;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ismpc_custom_constraint: %s\n", e.what());
    return 2;
  }
  if (o.check) {
    const bool bound = constrained.max_com_vy_mps <= o.v_com_mps + o.check_tolerance_mps;
    const bool recovered = !constrained.result.verdict.fell;
    std::printf("check: CoM velocity bound %s, walk %s\n", bound ? "held" : "VIOLATED",
                recovered ? "recovered" : "FELL");
    if (!bound || !recovered) return 1;
  }
  return 0;
}
