// IS-MPC extension from Python (ismpc_controller.h, user_constraint.h,
// quantity.h, parameter.h): constraints over the formulation-independent
// quantities with parameters (synced in C++ every tick, no Python per tick),
// a ZMP margin, and the tick hook as a Python callable
// hook(controller, problem), called with the GIL every tick between the
// IS-MPC values and the solve.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.h"
#include "ismpc/ismpc_controller.h"
#include "ismpc/ismpc_settings.h"
#include "ismpc/parameter.h"
#include "ismpc/quantity.h"
#include "ismpc/user_constraint.h"
#include "run_handle.h"

namespace steplab::python {

namespace {

using ismpc::Axis;
using ismpc::Quantity;

Axis ParseAxis(const py::handle& a) {
  if (py::isinstance<py::str>(a)) {
    const std::string s = a.cast<std::string>();
    if (s == "x") return Axis::kX;
    if (s == "y") return Axis::kY;
    throw std::invalid_argument("axis: expected 'x' or 'y', got '" + s + "'");
  }
  if (py::isinstance<py::int_>(a)) {
    const int i = a.cast<int>();
    if (i == 0) return Axis::kX;
    if (i == 1) return Axis::kY;
    throw std::invalid_argument("axis: expected 0 (x) or 1 (y), got " + std::to_string(i));
  }
  throw py::type_error("axis: expected 'x', 'y', 0 or 1");
}

// A row: a Quantity, or a list of (coefficient, Quantity) pairs.
ismpc::Row ParseRow(const py::handle& r, size_t index) {
  if (py::isinstance<Quantity>(r)) return ismpc::Row(r.cast<Quantity>());
  const auto bad = [index] {
    return py::type_error("rows[" + std::to_string(index) +
                          "]: expected a Quantity or a list of (coefficient, Quantity) pairs");
  };
  if (!py::isinstance<py::sequence>(r) || py::isinstance<py::str>(r)) throw bad();
  std::vector<ismpc::QuantityTerm> terms;
  try {
    for (const py::handle t : r) {
      const py::tuple pair = py::reinterpret_borrow<py::object>(t).cast<py::tuple>();
      if (pair.size() != 2) throw py::cast_error();
      terms.push_back({pair[0].cast<double>(), pair[1].cast<Quantity>()});
    }
  } catch (const py::cast_error&) {
    throw bad();
  } catch (const py::error_already_set&) {
    throw bad();
  }
  if (terms.empty())
    throw std::invalid_argument("rows[" + std::to_string(index) + "]: empty row");
  return ismpc::Row(std::move(terms));
}

// None: unbounded; a number or an array: fixed; (Parameter, scale): scaled.
ismpc::Bound ParseBound(const py::handle& b, int rows, double sign, const char* what) {
  if (b.is_none()) return ismpc::Bound::Unbounded(rows, sign);
  if (py::isinstance<py::tuple>(b)) {
    const py::tuple t = b.cast<py::tuple>();
    if (t.size() != 2 || !py::isinstance<ismpc::Parameter>(t[0])) {
      throw py::type_error(std::string(what) + ": expected (Parameter, scale)");
    }
    const ismpc::Parameter& p = t[0].cast<const ismpc::Parameter&>();
    Eigen::VectorXd scale;
    if (py::isinstance<py::float_>(t[1]) || py::isinstance<py::int_>(t[1])) {
      scale = Eigen::VectorXd::Constant(rows, t[1].cast<double>());
    } else {
      scale = t[1].cast<Eigen::VectorXd>();
    }
    return ismpc::Bound::Scaled(p, scale);
  }
  if (py::isinstance<py::float_>(b) || py::isinstance<py::int_>(b)) {
    return ismpc::Bound::Fixed(Eigen::VectorXd::Constant(rows, b.cast<double>()));
  }
  return ismpc::Bound::Fixed(b.cast<Eigen::VectorXd>());
}

}  // namespace

void BindIsmpc(py::module_& m) {
  py::class_<Quantity>(m, "Quantity",
                       "A formulation-independent IS-MPC quantity (ismpc/quantity.h), in the "
                       "tick's support frame: m, m/s.")
      .def_property_readonly("kind", [](const Quantity& q) { return ismpc::ToString(q.kind); })
      .def_readonly("index", &Quantity::index)
      .def_property_readonly("axis", [](const Quantity& q) { return q.axis == Axis::kX ? "x" : "y"; })
      .def("__eq__", [](const Quantity& a, const Quantity& b) { return a == b; })
      .def("__repr__", [](const Quantity& q) {
        return std::string("<steplab.Quantity ") + ismpc::ToString(q.kind) + "(" +
               std::to_string(q.index) + ", " + (q.axis == Axis::kX ? "x" : "y") + ")>";
      });
  const char* axis_doc = "axis: 'x' or 'y' (or 0, 1)";
  m.def("zmp_at", [](int i, py::handle a) { return ismpc::ZmpAt(i, ParseAxis(a)); },
        py::arg("sample"), py::arg("axis"), axis_doc);
  m.def("zmp_velocity_at",
        [](int i, py::handle a) { return ismpc::ZmpVelocityAt(i, ParseAxis(a)); },
        py::arg("sample"), py::arg("axis"), axis_doc);
  m.def("com_at", [](int i, py::handle a) { return ismpc::ComAt(i, ParseAxis(a)); },
        py::arg("sample"), py::arg("axis"), axis_doc);
  m.def("com_velocity_at",
        [](int i, py::handle a) { return ismpc::ComVelocityAt(i, ParseAxis(a)); },
        py::arg("sample"), py::arg("axis"), axis_doc);
  m.def("dcm_at", [](int i, py::handle a) { return ismpc::DcmAt(i, ParseAxis(a)); },
        py::arg("sample"), py::arg("axis"), axis_doc);
  m.def("footstep", [](int s, py::handle a) { return ismpc::Footstep(s, ParseAxis(a)); },
        py::arg("slot"), py::arg("axis"), axis_doc);

  py::class_<ismpc::Parameter, std::unique_ptr<ismpc::Parameter, py::nodelete>>(
      m, "Parameter", "A named scalar read by every tick's update (ismpc/parameter.h).")
      .def_property_readonly("name", &ismpc::Parameter::name)
      .def_property("value", &ismpc::Parameter::value, &ismpc::Parameter::Set)
      .def("set", &ismpc::Parameter::Set, py::arg("value"));

  py::class_<ismpc::UserConstraint, std::unique_ptr<ismpc::UserConstraint, py::nodelete>>(
      m, "UserConstraint", "lower <= sum a_t q_t <= upper over IS-MPC quantities.")
      .def_property_readonly("name", &ismpc::UserConstraint::name)
      .def_property_readonly("rows", &ismpc::UserConstraint::rows)
      .def("lower", &ismpc::UserConstraint::lower, py::arg("row"))
      .def("upper", &ismpc::UserConstraint::upper, py::arg("row"))
      .def("row_value",
           [](const ismpc::UserConstraint& c, int r, const Eigen::VectorXd& x) {
             if (r < 0 || r >= c.rows()) throw py::index_error("row out of range");
             return c.RowValue(r, x);
           },
           py::arg("row"), py::arg("x"));

  py::class_<ismpc::IsmpcController, std::unique_ptr<ismpc::IsmpcController, py::nodelete>>(
      m, "IsmpcController", "The IS-MPC controller of a Run (ismpc/ismpc_controller.h).")
      .def_property_readonly("control_samples",
                             [](const ismpc::IsmpcController& c) {
                               return c.settings().control_samples();
                             })
      .def_property_readonly("sampling_s",
                             [](const ismpc::IsmpcController& c) { return c.settings().sampling_s; })
      .def_property_readonly("formulation",
                             [](const ismpc::IsmpcController& c) {
                               return ismpc::ToString(c.settings().formulation);
                             })
      .def_property_readonly("tail", [](const ismpc::IsmpcController& c) {
        return ismpc::ToString(c.settings().tail);
      })
      .def_property_readonly("state", [](const ismpc::IsmpcController& c) { return c.state(); },
                             "The tick's measured state (world frame).")
      .def_property_readonly("local_state",
                             [](const ismpc::IsmpcController& c) { return c.local_state(); },
                             "The same in the tick's support frame (the QP's frame).")
      .def_property_readonly("solution",
                             [](const ismpc::IsmpcController& c) { return c.solution(); })
      .def_property_readonly("plan", [](const ismpc::IsmpcController& c) { return PlanDict(c.plan()); })
      .def_property_readonly("zmp_box", &ismpc::IsmpcController::zmp_box)
      .def_property_readonly("num_solves", &ismpc::IsmpcController::num_solves)
      .def_property_readonly("num_failures", &ismpc::IsmpcController::num_failures)
      .def_property_readonly("num_fallbacks", &ismpc::IsmpcController::num_fallbacks)
      .def_property_readonly(
          "problem",
          [](ismpc::IsmpcController& c) -> model::Problem& { return c.qp().problem(); },
          py::return_value_policy::reference_internal,
          "The QP (terms added here are the user's; IS-MPC's own are sealed).")
      .def_property_readonly("blocks",
                             [](const ismpc::IsmpcController& c) {
                               const ismpc::IsmpcBlocks& b = c.qp().blocks();
                               py::dict d;
                               d["zmp_velocity_x"] = b.zmp_velocity_x;
                               d["zmp_velocity_y"] = b.zmp_velocity_y;
                               d["footstep_x"] = b.footstep_x;
                               d["footstep_y"] = b.footstep_y;
                               d["zmp_x"] = b.zmp_x;
                               d["zmp_y"] = b.zmp_y;
                               d["zmp_offset_x"] = b.zmp_offset_x;
                               d["zmp_offset_y"] = b.zmp_offset_y;
                               return d;
                             },
                             "The formulation's block ids (-1: not in this formulation).")
      .def("add_parameter",
           [](ismpc::IsmpcController& c, const std::string& name,
              double value) -> ismpc::Parameter& {
             CheckSetUp("add_parameter");
             return c.AddParameter(name, value);
           },
           py::return_value_policy::reference_internal, py::arg("name"), py::arg("value"))
      .def("add_linear_constraint",
           [](ismpc::IsmpcController& c, const std::string& name, const py::list& rows,
              py::handle lower, py::handle upper,
              bool outside_stability_theory) -> ismpc::UserConstraint& {
             CheckSetUp("add_linear_constraint");
             std::vector<ismpc::Row> r;
             for (size_t i = 0; i < rows.size(); ++i) r.push_back(ParseRow(rows[i], i));
             const int n = static_cast<int>(r.size());
             ismpc::UserConstraintOptions options;
             options.outside_stability_theory = outside_stability_theory;
             return c.AddLinearConstraint(name, r, ParseBound(lower, n, -1, "lower"),
                                          ParseBound(upper, n, +1, "upper"), options);
           },
           py::return_value_policy::reference_internal, py::arg("name"), py::arg("rows"),
           py::arg("lower") = py::none(), py::arg("upper") = py::none(),
           py::arg("outside_stability_theory") = false,
           "rows: Quantity or [(coefficient, Quantity), ...] each; lower/upper: None "
           "(unbounded), a number or an array (fixed), or (Parameter, scale) "
           "(parameter.value * scale). Synced in C++ every tick.")
      .def("restrict_zmp_region",
           [](ismpc::IsmpcController& c, double mx, double my) { c.RestrictZmpRegion(mx, my); },
           py::arg("margin_x_m"), py::arg("margin_y_m"))
      .def("set_tick_hook",
           [](ismpc::IsmpcController& c, std::optional<py::function> hook) {
             CheckSetUp("set_tick_hook");
             if (!hook) {
               c.SetTickHook({});
               return;
             }
             std::shared_ptr<py::function> fn = KeepCallable(std::move(*hook));
             c.SetTickHook([fn](const ismpc::IsmpcController& self, model::Problem& problem) {
               CallPython("IS-MPC tick hook", [&] {
                 TickHookScope scope;
                 (*fn)(py::cast(&self, py::return_value_policy::reference),
                       py::cast(&problem, py::return_value_policy::reference));
               });
             });
           },
           py::arg("hook"),
           "hook(controller, problem) every tick before the solve (with the GIL: slow "
           "compared with C++, docs/python.md); None removes it.");
}

}  // namespace steplab::python
