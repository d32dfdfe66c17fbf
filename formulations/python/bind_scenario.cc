// Scenarios (lib/scenario): loaded from a file or from YAML text (the
// package turns a dict into YAML text with PyYAML), and the nominal
// footstep plan the `steplab simulate` pipeline starts from.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.h"
#include "cli/plan_provider.h"
#include "scenario/scenario.h"
#include "walk/footstep_plan.h"

namespace steplab::python {

py::dict PlanDict(const walk::FootstepPlan& plan) {
  const int n = plan.size();
  Eigen::VectorXd x(n), y(n), theta(n), t(n);
  std::vector<std::string> foot(n);
  for (int i = 0; i < n; ++i) {
    const walk::Footstep& s = plan.steps[i];
    x[i] = s.position.x();
    y[i] = s.position.y();
    theta[i] = s.yaw_rad;
    t[i] = s.t_impact_s;
    foot[i] = s.foot == walk::Foot::kLeft ? "L" : "R";
  }
  py::dict d;
  d["foot"] = foot;
  d["x"] = x;
  d["y"] = y;
  d["theta"] = theta;
  d["t_impact"] = t;
  d["double_support_fraction"] = plan.double_support_fraction;
  return d;
}

void BindScenario(py::module_& m) {
  py::class_<scenario::Scenario>(m, "_Scenario",
                                 "A loaded, validated scenario (scenario/scenario.h).")
      .def_readonly("file", &scenario::Scenario::file)
      .def_readonly("description", &scenario::Scenario::description)
      .def_readonly("default_controller", &scenario::Scenario::default_controller)
      .def_property_readonly("plant",
                             [](const scenario::Scenario& s) { return scenario::ToString(s.plant); })
      .def_property_readonly("control_period_s",
                             [](const scenario::Scenario& s) { return s.timing.control_period_s; })
      .def_property_readonly("duration_s",
                             [](const scenario::Scenario& s) { return s.timing.duration_s; })
      .def_property_readonly("ticks", [](const scenario::Scenario& s) { return s.timing.ticks(); })
      .def_property_readonly("steps", [](const scenario::Scenario& s) { return s.walk.steps; })
      .def_property_readonly("num_pushes",
                             [](const scenario::Scenario& s) { return s.pushes.size(); })
      .def_property_readonly("controller_sections", [](const scenario::Scenario& s) {
        std::vector<std::string> names;
        for (const auto& [name, node] : s.controller) names.push_back(name);
        return names;
      });

  m.def("_load_scenario", &scenario::LoadScenario, py::arg("path"),
        "Loads and validates a scenario file (InputError naming the file and key).");
  m.def("_parse_scenario", &scenario::ParseScenario, py::arg("yaml_text"), py::arg("file_name"),
        "Parses scenario YAML text; `file_name` names it in error messages.");
  m.def("_nominal_plan",
        [](const scenario::Scenario& s) { return PlanDict(cli::NominalPlan(s)); },
        py::arg("scenario"),
        "The nominal footstep plan `steplab simulate` starts from (the registered planner).");
}

}  // namespace steplab::python
