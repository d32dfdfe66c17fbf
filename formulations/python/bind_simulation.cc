// The closed loop from Python: Run (the `steplab simulate` pipeline of
// cli/run_simulation.cc, split so that a controller's hooks can be set
// between building it and running it) and RunResult (the data the CLI
// writes: summary.json's content from sim::SummaryJson, log.csv's columns,
// footsteps.csv). run() releases the GIL; hooks and the progress callback
// take it back.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bindings.h"
#include "cli/multibody_simulation.h"
#include "cli/controller_registry.h"
#include "cli/plan_provider.h"
#include "cli/run_simulation.h"
#include "ismpc/ismpc_controller.h"
#include "dcm/dcm_controller.h"
#include "run_handle.h"
#include "scenario/input_error.h"
#include "sim/output_files.h"
#include "sim/simulation_log.h"

namespace steplab::python {

namespace {
thread_local int g_hook_depth = 0;
}  // namespace

bool InTickHook() { return g_hook_depth > 0; }
TickHookScope::TickHookScope() { ++g_hook_depth; }
TickHookScope::~TickHookScope() { --g_hook_depth; }
void CheckSetUp(const char* what) {
  if (InTickHook()) {
    throw std::logic_error(std::string(what) +
                           ": set-up only (adds structure); not allowed inside a tick hook");
  }
}

std::shared_ptr<py::function> KeepCallable(py::function f) {
  return std::shared_ptr<py::function>(new py::function(std::move(f)), [](py::function* p) {
    py::gil_scoped_acquire gil;
    delete p;
  });
}

namespace {

using L = sim::SimulationLog;

py::dict LogColumns(const sim::SimulationLog& log) {
  const int n = log.rows();
  py::dict d;
  auto numeric = [&](int c, const std::string& name) {
    Eigen::VectorXd v(n);
    for (int k = 0; k < n; ++k) v[k] = log.value(k, c);
    d[py::str(name)] = v;
  };
  for (int c = 0; c <= L::kSolveTimeUs; ++c) numeric(c, L::ColumnName(static_cast<L::Column>(c)));
  std::vector<std::string> support(n), status(n), detail(n);
  std::vector<bool> fallback(n);
  for (int k = 0; k < n; ++k) {
    support[k] = std::string(1, log.support(k));
    status[k] = log.solver_status(k);
    detail[k] = log.solver_detail(k);
    fallback[k] = log.fallback(k);
  }
  d["support"] = support;
  d["solver_status"] = status;
  d["solver_detail"] = detail;
  d["fallback"] = fallback;
  for (int c = L::kSwingX; c < L::kNumColumns; ++c)
    numeric(c, L::ColumnName(static_cast<L::Column>(c)));
  const auto& extra = log.controller_columns();
  for (int j = 0; j < static_cast<int>(extra.size()); ++j) numeric(L::kNumColumns + j, extra[j]);
  return d;
}

std::string LogCsv(const sim::RunReport& r) {
  std::ostringstream out;
  sim::WriteLogCsv(out, r.result.log);
  return out.str();
}

std::string FootstepsCsv(const sim::RunReport& r) {
  std::ostringstream out;
  sim::WriteFootstepsCsv(out, r.result.nominal, r.result.executed, r.result.landings);
  return out.str();
}

sim::SimulateOverrides MakeFlags(const std::string& controller, py::kwargs kwargs) {
  sim::SimulateOverrides f;
  f.controller = controller;
  for (const auto& item : kwargs) {
    const std::string key = py::str(item.first);
    const py::handle v = item.second;
    if (v.is_none()) continue;
    try {
      if (key == "tail") f.tail = v.cast<std::string>();
      else if (key == "solver") f.solver = v.cast<std::string>();
      else if (key == "horizon_s") f.horizon_s = v.cast<double>();
      else if (key == "preview_s") f.preview_s = v.cast<double>();
      else if (key == "formulation") f.formulation = v.cast<std::string>();
      else if (key == "timing_adaptation") f.timing_adaptation = v.cast<bool>();
      else if (key == "plant") f.plant = v.cast<std::string>();
      else if (key == "push_force_n") f.push_force_n = v.cast<double>();
      else if (key == "push_direction") f.push_direction = py::str(v).cast<std::string>();
      else if (key == "push_step") f.push_step = v.cast<int>();
      else if (key == "push_offset_s") f.push_offset_s = v.cast<double>();
      else if (key == "push_duration_s") f.push_duration_s = v.cast<double>();
      else
        throw std::invalid_argument(
            "simulate: unknown argument '" + key +
            "' (known: controller, tail, solver, horizon_s, preview_s, formulation, "
            "timing_adaptation, plant, push_force_n, push_direction, push_step, push_offset_s, "
            "push_duration_s)");
    } catch (const py::cast_error&) {
      throw py::type_error("simulate: argument '" + key + "' has the wrong type (" +
                           std::string(py::str(py::type::of(v).attr("__name__"))) + ")");
    }
  }
  return f;
}

// `steplab simulate` (simulate_command.cc: ApplyOverrides, then cli::RunSimulation)
// up to the controller, with the same checks in the same order.
std::unique_ptr<RunHandle> MakeRun(const scenario::Scenario& s, const std::string& controller,
                                   py::kwargs kwargs) {
  auto h = std::make_unique<RunHandle>();
  h->scenario = s;
  h->flags = MakeFlags(controller, std::move(kwargs));
  sim::SimulateOverrides& f = h->flags;
  sim::ApplyOverrides(f, &h->scenario);  // as `steplab simulate` does before RunSimulation
  h->scenario = cli::ScenarioForPlant(h->scenario, f);  // the robot's LIP on mujoco (as RunSimulation)
  if (f.controller.empty()) f.controller = s.default_controller;
  if (f.controller.empty()) {
    throw scenario::InputError("simulate: controller: expected a controller name (or "
                               "controller.name in " + s.file + "), got nothing");
  }
  if (!cli::HasControllerFactory(f.controller)) {
    std::string known;
    for (const auto& n : cli::RegisteredControllers()) known += (known.empty() ? "" : "|") + n;
    throw scenario::InputError("simulate: controller: expected one of " + known + ", got '" +
                               f.controller + "'");
  }
  h->nominal = cli::NominalPlan(h->scenario);
  sim::ResolvePushes(h->scenario, h->nominal, f);
  h->built = cli::BuildController(f.controller, h->scenario, h->nominal, f);
  return h;
}

struct RunResult {
  sim::RunReport report;
};

}  // namespace

void BindSimulation(py::module_& m) {
  py::class_<control::PlantState>(m, "PlantState", "The measured state of a tick (world frame).")
      .def_readonly("t_s", &control::PlantState::t_s)
      .def_property_readonly("com", [](const control::PlantState& s) { return Eigen::Vector2d(s.com); })
      .def_property_readonly("com_velocity",
                             [](const control::PlantState& s) { return Eigen::Vector2d(s.com_velocity); })
      .def_property_readonly("zmp", [](const control::PlantState& s) { return Eigen::Vector2d(s.zmp); })
      .def_property_readonly("dcm", [](const control::PlantState& s) { return Eigen::Vector2d(s.dcm); });

  py::class_<RunResult>(m, "_RunResult")
      .def_property_readonly("summary_json",
                             [](const RunResult& r) { return sim::SummaryJson(r.report).dump(2); })
      .def_property_readonly("log", [](const RunResult& r) { return LogColumns(r.report.result.log); })
      .def_property_readonly("log_csv", [](const RunResult& r) { return LogCsv(r.report); })
      .def_property_readonly("footsteps_csv", [](const RunResult& r) { return FootstepsCsv(r.report); })
      .def_property_readonly("ticks", [](const RunResult& r) { return r.report.result.ticks; })
      .def("write", [](const RunResult& r, const std::string& dir) {
             sim::WriteRunOutputs(dir, r.report);
           }, py::arg("dir"), "Writes log.csv, footsteps.csv and summary.json into dir.");

  py::class_<RunHandle>(m, "_Run")
      .def(py::init(&MakeRun), py::arg("scenario"), py::arg("controller") = "")
      .def_property_readonly("controller_name", [](const RunHandle& h) { return h.flags.controller; })
      .def_property_readonly("nominal_plan", [](const RunHandle& h) { return PlanDict(h.nominal); })
      .def_property_readonly("progress_t_s", [](const RunHandle& h) { return h.progress_t_s.load(); })
      .def_property_readonly("started", [](const RunHandle& h) { return h.started; })
      .def_property_readonly("ismpc",
                             [](RunHandle& h) {
                               return dynamic_cast<ismpc::IsmpcController*>(h.built.controller.get());
                             },
                             py::return_value_policy::reference_internal)
      .def_property_readonly("dcm",
                             [](RunHandle& h) {
                               return dynamic_cast<dcm::DcmController*>(h.built.controller.get());
                             },
                             py::return_value_policy::reference_internal)
      .def("run",
           [](RunHandle& h, std::optional<py::function> progress) {
             CheckSetUp("run");
             if (h.started) throw std::logic_error("run: this Run has run already (make a new one)");
             h.started = true;
             std::shared_ptr<py::function> callback;
             if (progress) callback = KeepCallable(std::move(*progress));
             sim::ProgressFn fn = [&h, callback](double t, double t_end) {
               h.progress_t_s.store(t);
               if (callback) CallPython("progress callback", [&] { (*callback)(t, t_end); });
             };
             RunResult r;
             {
               py::gil_scoped_release release;
               r.report = sim::RunBuiltController(h.scenario, h.nominal, h.built, h.flags, {}, {},
                                                  fn);
             }
             cli::StampVersion(&r.report);
             return r;
           },
           py::arg("progress") = py::none(),
           "Simulates the closed loop without the GIL (once per Run); progress(t_s, t_end_s) "
           "every 50 ticks.");
}

}  // namespace steplab::python
