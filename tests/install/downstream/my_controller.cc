// A downstream controller in the whole steplab command line: "my_dcm", a DCM
// tracking controller on fixed footsteps (the footstep plan is never
// adapted) whose ZMP is the solution of a small QP each tick,
//
//   min ½‖z − z_d‖²  s.t.  z in the current support polygon (≤ 8 edges),
//   z_d = z_ref + (1 + k/η)(ξ − ξ_ref)   (the DCM error decays as e^{−kt}),
//
// with the reference ZMP z_ref on the stance foot (the midpoint of the feet
// before the first and after the last impact) and the reference DCM ξ_ref
// from it by the backward recursion ξ(t_j) = z_j + e^{−ηΔ_j}(ξ(t_{j+1}) − z_j).
// The QP is declared once (2 variables, one 8×2 linear constraint, one cost)
// and refreshed every tick (no allocation), solved by the solver named by
// --solver or the scenario's controller.my_dcm.solver (default auto). It is
// registered with STEPLAB_REGISTER_CONTROLLER and shows its QP, so that
// `simulate`, `compare` (against ismpc), `sweep` and `export-qp` run it: this
// program calls steplab::cli::Main with each command line and checks the exit
// status and the files written.
//
// usage: my_controller SCENARIO   (the checks; examples/scenarios/seed_push_sagittal.yaml)
//        my_controller SUBCOMMAND ...  (steplab itself: `compare` and `sweep`
//                                       re-execute this program for their runs)
#include <steplab/cli/controller_registry.h>
#include <steplab/cli/main.h>
#include <steplab/control/built_controller.h>
#include <steplab/control/controller.h>
#include <steplab/model/problem.h>
#include <steplab/model/solution.h>
#include <steplab/scenario/input_error.h>
#include <steplab/scenario/scenario.h>
#include <steplab/scenario/yaml_reader.h>
#include <steplab/solvers/registry.h>
#include <steplab/walk/support_polygon.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mine {

using namespace steplab;
namespace fs = std::filesystem;

constexpr int kRows = walk::ConvexPolygon::kCapacity;  // one per polygon edge
constexpr double kInf = std::numeric_limits<double>::infinity();

class MyDcmController : public control::Controller {
 public:
  MyDcmController(walk::FootstepPlan plan, const walk::RobotParams& robot, double gain_per_s,
                  std::unique_ptr<model::Solver> solver)
      : plan_(std::move(plan)), robot_(robot), gain_(gain_per_s), solver_(std::move(solver)) {
    zmp_ = problem_.AddVariables("zmp", 2);
    problem_.AddQuadraticCost("track", {zmp_}, Eigen::MatrixXd::Identity(2, 2).sparseView(),
                              Eigen::VectorXd::Zero(2));
    // A dense 8×2 pattern (explicit ones); rows of a smaller polygon are 0 ≤ ∞.
    problem_.AddLinearConstraint("support", {zmp_}, Eigen::MatrixXd::Ones(kRows, 2).sparseView(),
                                 Eigen::VectorXd::Constant(kRows, -kInf),
                                 Eigen::VectorXd::Constant(kRows, kInf));
    cost_ = &problem_.quadratic_cost("track");
    support_ = &problem_.linear_constraint("support");
    lower_.setConstant(-kInf);
    upper_.setConstant(kInf);
    // The reference: segment j = [t_j, t_{j+1}) has the ZMP at zmp_ref_[j]
    // (segment 0: both initial feet; the last, after the last impact: both
    // last feet, for ever) and the DCM dcm_end_[j] at its end.
    const int n = plan_.size();
    zmp_ref_.resize(n);
    dcm_end_.resize(n);
    zmp_ref_[0] = 0.5 * (plan_.steps[0].position + plan_.steps[1].position);
    for (int j = 1; j < n - 1; ++j) zmp_ref_[j] = plan_.steps[j].position;
    zmp_ref_[n - 1] = 0.5 * (plan_.steps[n - 2].position + plan_.steps[n - 1].position);
    dcm_end_[n - 1] = zmp_ref_[n - 1];
    for (int j = n - 2; j >= 0; --j) {  // ξ at the end of j = ξ at the start of j + 1
      dcm_end_[j] = DcmAt(j + 1, plan_.steps[j + 1].t_impact_s);
    }
  }

  std::string name() const override { return "my_dcm"; }

  void Step(const control::PlantState& state, control::ControlCommand* command,
            double*) override {
    while (segment_ + 1 < plan_.size() && state.t_s >= plan_.steps[segment_ + 1].t_impact_s) {
      ++segment_;
    }
    const Eigen::Vector2d dcm_ref = DcmAt(segment_, state.t_s);
    const Eigen::Vector2d desired =
        zmp_ref_[segment_] + (1.0 + gain_ / robot_.eta()) * (state.dcm - dcm_ref);
    const walk::ConvexPolygon polygon =
        walk::SupportPolygonAt(plan_, state.t_s, robot_.d_zx_m, robot_.d_zy_m);
    const Eigen::Vector2d q = -desired;
    cost_->SetLinear(q);
    // Counter-clockwise vertices: edge e_i = v_{i+1} − v_i, outward normal
    // (e_y, −e_x); inside: nᵀz ≤ nᵀv_i. CSC order: column x, then column y.
    double* a = support_->mutable_values();
    for (int i = 0; i < kRows; ++i) {
      if (i < polygon.size) {
        const Eigen::Vector2d& v = polygon.vertices[i];
        const Eigen::Vector2d e = polygon.vertices[(i + 1) % polygon.size] - v;
        const Eigen::Vector2d n(e.y(), -e.x());
        a[i] = n.x();
        a[kRows + i] = n.y();
        upper_[i] = n.dot(v);
      } else {
        a[i] = a[kRows + i] = 0;
        upper_[i] = kInf;
      }
    }
    support_->SetBounds(lower_, upper_);
    solver_->Solve(problem_, &solution_);
    command->status = solution_.status;
    command->solver_status = solution_.solver_status;
    command->solve_time_us = solution_.timing.total_s * 1e6;
    if (model::IsSuccess(solution_.status)) {
      command->zmp = solution_.x.head<2>();
    } else {  // the documented fallback: the desired ZMP projected on the polygon
      command->zmp = walk::ProjectOnto(polygon, desired);
      command->fallback = true;
    }
    command->zmp_velocity.setZero();
  }

  const walk::FootstepPlan& plan() const override { return plan_; }

  model::Problem& problem() { return problem_; }
  const model::Solution& solution() const { return solution_; }
  const model::Solver& solver() const { return *solver_; }

 private:
  walk::FootstepPlan plan_;
  walk::RobotParams robot_;
  double gain_;
  std::unique_ptr<model::Solver> solver_;
  model::Problem problem_;
  model::BlockId zmp_ = -1;
  model::QuadraticCost* cost_ = nullptr;
  model::LinearConstraint* support_ = nullptr;
  Eigen::Matrix<double, kRows, 1> lower_, upper_;
  model::Solution solution_;
  std::vector<Eigen::Vector2d> zmp_ref_, dcm_end_;  // per segment
  int segment_ = 0;

  // ξ_ref(t) = z_j + e^{η(t − t_{j+1})}(ξ(t_{j+1}) − z_j) in segment j.
  Eigen::Vector2d DcmAt(int j, double t_s) const {
    if (j + 1 >= plan_.size()) return dcm_end_[j];
    const double to_end_s = plan_.steps[j + 1].t_impact_s - t_s;
    return zmp_ref_[j] + std::exp(-robot_.eta() * to_end_s) * (dcm_end_[j] - zmp_ref_[j]);
  }
};

// controller.my_dcm: {gain_per_s: 3.0, solver: auto}; --solver overrides.
control::BuiltController MakeMyDcm(const scenario::Scenario& s, const walk::FootstepPlan& nominal,
                                   const sim::SimulateOverrides& flags) {
  for (const auto& [given, flag] :
       {std::pair{flags.tail.has_value(), "--tail"}, {flags.formulation.has_value(), "--formulation"},
        {flags.horizon_s.has_value(), "--horizon"}, {flags.preview_s.has_value(), "--preview"},
        {flags.timing_adaptation.has_value(), "--timing-adaptation"}}) {
    if (given) {
      throw scenario::InputError(std::string("command line: ") + flag +
                                 ": expected no value with --controller my_dcm");
    }
  }
  scenario::YamlReader reader(s.ControllerSection("my_dcm"), s.file, "controller.my_dcm");
  const double gain = reader.Double("gain_per_s", 3.0, 0.1, 100.0);
  std::string solver_name = reader.String("solver", "auto");
  reader.Finish();
  if (flags.solver) solver_name = *flags.solver;
  std::unique_ptr<model::Solver> solver;
  try {
    solver = solvers::MakeSolver(solver_name);
  } catch (const std::invalid_argument& e) {
    throw scenario::InputError(std::string("command line: --solver: ") + e.what());
  }
  auto controller = std::make_unique<MyDcmController>(nominal, s.robot, gain, std::move(solver));
  control::BuiltController built;
  built.qp.problem = &controller->problem();
  built.qp.solution = &controller->solution();
  built.qp.solver = &controller->solver();
  built.formulation = "zmp_in_support";
  built.controller = std::move(controller);
  return built;
}

// ---- the checks ----

int failures = 0;

void Check(bool ok, const std::string& what) {
  std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
  if (!ok) ++failures;
}

int RunMain(std::vector<std::string> args) {
  args.insert(args.begin(), "my_controller");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  return steplab::cli::Main(static_cast<int>(args.size()), argv.data());
}

// The file's JSON object, or an empty object when it is missing or not one.
nlohmann::json ReadJson(const fs::path& p) {
  std::ifstream f(p);
  if (!f) return nlohmann::json::object();
  try {
    nlohmann::json j = nlohmann::json::parse(f);
    return j.is_object() ? j : nlohmann::json::object();
  } catch (const std::exception&) {
    return nlohmann::json::object();
  }
}

int Checks(const std::string& scenario_path) {
  char tmpl[] = "/tmp/steplab_my_controller.XXXXXX";
  if (::mkdtemp(tmpl) == nullptr) {
    std::perror("mkdtemp");
    return 1;
  }
  const fs::path dir = tmpl;

  // simulate: the whole run, with the default solver (auto).
  const int sim_rc = RunMain({"simulate", scenario_path, "--controller", "my_dcm", "--out",
                              (dir / "sim").string(), "--quiet"});
  Check(sim_rc == 0, "simulate --controller my_dcm exits 0 (got " + std::to_string(sim_rc) + ")");
  const nlohmann::json summary = ReadJson(dir / "sim" / "summary.json");
  Check(summary.value("controller", "") == "my_dcm", "summary.json: controller my_dcm");
  Check(summary.value("solver", "") == "auto", "summary.json: solver auto (the default)");
  Check(summary.contains("solver_backends") && summary["solver_backends"] ==
                                                   nlohmann::json::array({"dense"}),
        "summary.json: auto answered every QP with dense (2 variables)");
  Check(summary.value("formulation", "") == "zmp_in_support", "summary.json: formulation");
  Check(summary.contains("steplab") && summary["steplab"]["version"].is_string(),
        "summary.json: steplab version");
  Check(summary.value("ticks", 0) > 100, "summary.json: the run has ticks");
  Check(summary.value("qp_failures", -1) == 0, "summary.json: every QP solved");
  // The QP's constraint keeps the commanded ZMP in the support polygon.
  Check(summary.value("max_zmp_violation_m", 1.0) < 1e-9,
        "summary.json: max_zmp_violation_m < 1e-9 (got " +
            std::to_string(summary.value("max_zmp_violation_m", 1.0)) + ")");
  Check(fs::is_regular_file(dir / "sim" / "log.csv"), "simulate wrote log.csv");
  // Without step adaptation the seed's push is too strong for it, but it
  // falls only after the push starts (the run stops at the fall).
  const double t_push_s = summary.contains("push") && summary["push"]["t_start_s"].is_number()
                              ? summary["push"]["t_start_s"].get<double>()
                              : 0.0;
  const double t_end_s = summary.value("ticks", 0) * 0.01;  // control period 0.01 s, t_0 = 0
  Check(!summary.value("fell", true) || t_end_s > t_push_s,
        "simulate: the run ends (" + std::to_string(t_end_s) + " s) after the push starts (" +
            std::to_string(t_push_s) + " s)");
  // Unpushed, it walks the plan: recovered under every criterion.
  const int walk_rc = RunMain({"simulate", scenario_path, "--controller", "my_dcm",
                               "--push-force", "0", "--out", (dir / "walk").string(), "--quiet"});
  const nlohmann::json walk = ReadJson(dir / "walk" / "summary.json");
  Check(walk_rc == 0 && walk.value("recovered", false) && walk.contains("criteria") &&
            walk["criteria"].value("recovered_strict", false),
        "simulate --push-force 0: my_dcm walks the plan (recovered_strict)");

  // Bad input for it: exit 2, nothing written.
  const int bad_rc = RunMain({"simulate", scenario_path, "--controller", "my_dcm", "--tail",
                              "periodic", "--out", (dir / "bad").string(), "--quiet"});
  Check(bad_rc == 2 && !fs::exists(dir / "bad"), "simulate my_dcm --tail: exit 2, no output");

  // compare: my_dcm against ismpc, one plant and tail, no capability search.
  const int cmp_rc =
      RunMain({"compare", scenario_path, "--controllers", "my_dcm", "ismpc", "--tails",
               "anticipative", "--plants", "ideal", "--no-capability", "--no-figures", "--jobs",
               "2", "--out", (dir / "compare").string(), "--quiet"});
  Check(cmp_rc == 0, "compare --controllers my_dcm ismpc exits 0 (got " +
                         std::to_string(cmp_rc) + ")");
  int my_runs = 0, ismpc_runs = 0;
  if (fs::is_directory(dir / "compare" / "runs")) {
    for (const auto& e : fs::directory_iterator(dir / "compare" / "runs")) {
      if (!e.is_directory()) continue;
      const nlohmann::json s = ReadJson(e.path() / "summary.json");
      if (s.value("controller", "") == "my_dcm") ++my_runs;
      if (s.value("controller", "") == "ismpc") ++ismpc_runs;
    }
  }
  Check(my_runs == 1 && ismpc_runs == 1, "compare: one my_dcm run and one ismpc run (got " +
                                             std::to_string(my_runs) + ", " +
                                             std::to_string(ismpc_runs) + ")");
  Check(fs::is_regular_file(dir / "compare" / "comparison.md"), "compare wrote comparison.md");

  // sweep: a small grid of pushes.
  const int sweep_rc = RunMain({"sweep", scenario_path, "--controllers", "my_dcm", "--plants",
                                "ideal", "--directions", "0,90", "--offsets", "0.15",
                                "--forces", "0,40", "--no-figures", "--jobs", "2", "--out",
                                (dir / "sweep").string(), "--quiet"});
  Check(sweep_rc == 0, "sweep --controllers my_dcm exits 0 (got " + std::to_string(sweep_rc) + ")");
  int rows = -1;
  {
    std::ifstream f(dir / "sweep" / "sweep.csv");
    std::string line;
    while (std::getline(f, line)) ++rows;
  }
  Check(rows == 4, "sweep.csv: 2 directions x 2 forces = 4 rows (got " + std::to_string(rows) + ")");

  // export-qp: its QPs, in the MAT layout, with the reference solutions.
  const int exp_rc = RunMain({"export-qp", scenario_path, "--controller", "my_dcm", "--ticks",
                              "0:4", "--out", (dir / "export").string(), "--quiet"});
  Check(exp_rc == 0, "export-qp --controller my_dcm exits 0 (got " + std::to_string(exp_rc) + ")");
  const nlohmann::json manifest = ReadJson(dir / "export" / "export.json");
  Check(manifest.value("controller", "") == "my_dcm" && manifest.contains("files") &&
            manifest["files"].size() == 5,
        "export.json: 5 QPs of my_dcm");
  Check(fs::is_regular_file(dir / "export" / "tick_000000.mat"), "export-qp wrote tick_000000.mat");
  const nlohmann::json sol = ReadJson(dir / "export" / "tick_000000.solution.json");
  Check(sol.contains("x") && sol["x"].size() == 2 && sol.contains("reference") &&
            sol["reference"].is_object() &&
            sol["reference"].value("primal_residual", 1.0) < 1e-9,
        "tick_000000.solution.json: 2-vector x with primal residual < 1e-9");

  // solve-qp on the exported QPs reproduces them.
  const int solve_rc = RunMain({"solve-qp", (dir / "export").string(), "--solver", "dense"});
  Check(solve_rc == 0, "solve-qp on the exported QPs exits 0 (got " + std::to_string(solve_rc) +
                           ")");

  std::error_code ec;
  fs::remove_all(dir, ec);
  std::printf("%s: %d failure(s)\n", failures == 0 ? "passed" : "FAILED", failures);
  return failures == 0 ? 0 : 1;
}

}  // namespace mine

STEPLAB_REGISTER_CONTROLLER(my_dcm, mine::MakeMyDcm);

int main(int argc, char** argv) {
  // A child of `compare` / `sweep` (or a user) with a subcommand: steplab itself.
  if (argc > 2 || (argc == 2 && argv[1][0] == '-')) return steplab::cli::Main(argc, argv);
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s SCENARIO | SUBCOMMAND ...\n", argv[0]);
    return 2;
  }
  return mine::Checks(argv[1]);
}
