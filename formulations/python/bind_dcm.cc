// The DCM controller's step-adapter hook from Python (dcm_controller.h):
// hook(controller, problem) every tick the adapter QP is solved, with the
// GIL, to update terms the user added over the adapter's blocks.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <string>

#include "bindings.h"
#include "dcm/dcm_controller.h"
#include "dcm/step_adapter.h"
#include "run_handle.h"

namespace steplab::python {

void BindDcm(py::module_& m) {
  py::class_<dcm::DcmController, std::unique_ptr<dcm::DcmController, py::nodelete>>(
      m, "DcmController", "The DCM controller of a Run (dcm/dcm_controller.h).")
      .def_property_readonly("has_step_adapter",
                             [](const dcm::DcmController& c) { return c.step_adapter() != nullptr; })
      .def_property_readonly(
          "problem",
          [](dcm::DcmController& c) -> model::Problem& {
            if (!c.step_adapter())
              throw std::logic_error("DcmController.problem: the step adapter is disabled");
            return c.step_adapter()->problem();
          },
          py::return_value_policy::reference_internal, "The step adapter's QP.")
      .def_property_readonly("blocks",
                             [](const dcm::DcmController& c) {
                               if (!c.step_adapter())
                                 throw std::logic_error(
                                     "DcmController.blocks: the step adapter is disabled");
                               const dcm::StepAdapter& a = *c.step_adapter();
                               py::dict d;
                               d["step"] = a.step_block();
                               d["offset"] = a.offset_block();
                               d["sigma"] = a.sigma_block();
                               return d;
                             })
      .def_property_readonly("adapter_tick",
                             [](const dcm::DcmController& c) {
                               const dcm::StepAdapterTick& t = c.adapter_tick();
                               py::dict d;
                               d["t_s"] = t.t_s;
                               d["stance_step"] = t.stance_step;
                               d["landing_step"] = t.landing_step;
                               d["stance_position"] = Eigen::Vector2d(t.stance.position);
                               d["stance_yaw_rad"] = t.stance.yaw_rad;
                               d["landing_foot"] = t.landing_foot == walk::Foot::kLeft ? "L" : "R";
                               return d;
                             })
      .def_property_readonly("plan", [](const dcm::DcmController& c) { return PlanDict(c.plan()); })
      .def("set_tick_hook",
           [](dcm::DcmController& c, std::optional<py::function> hook) {
             CheckSetUp("set_tick_hook");
             if (!hook) {
               c.SetTickHook({});
               return;
             }
             std::shared_ptr<py::function> fn = KeepCallable(std::move(*hook));
             c.SetTickHook([fn](const dcm::DcmController& self, model::Problem& problem) {
               CallPython("DCM step-adapter tick hook", [&] {
                 TickHookScope scope;
                 (*fn)(py::cast(&self, py::return_value_policy::reference),
                       py::cast(&problem, py::return_value_policy::reference));
               });
             });
           },
           py::arg("hook"));
}

}  // namespace steplab::python
