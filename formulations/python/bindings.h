// The parts of the _steplab module (module.cc calls each Bind*), and what
// they share. Every function taking Python values converts and checks them
// here; C++ exceptions become Python ones (module.cc): std::invalid_argument
// -> ValueError, scenario::InputError -> steplab.InputError (a ValueError),
// std::logic_error / std::runtime_error -> RuntimeError, each with the C++
// message.
#ifndef STEPLAB_PYTHON_BINDINGS_H_
#define STEPLAB_PYTHON_BINDINGS_H_

#include <pybind11/pybind11.h>

#include <string>

#include "model/solver_options.h"
#include "walk/footstep_plan.h"

namespace steplab::python {

namespace py = pybind11;

void BindModel(py::module_& m);
void BindScenario(py::module_& m);
void BindSimulation(py::module_& m);
void BindIsmpc(py::module_& m);
void BindDcm(py::module_& m);

// A dict {name: int | float | str} as solver options (bool counts as int);
// TypeError naming the option for anything else.
model::SolverOptions OptionsFromDict(const py::dict& options);

// A footstep plan as {"foot": [...], "x", "y", "theta", "t_impact": arrays}.
py::dict PlanDict(const walk::FootstepPlan& plan);

// Calls a Python callable from C++ code that runs without the GIL (a tick
// hook, a nonlinear term): takes the GIL, and turns a Python exception into
// std::runtime_error("<what>: <Python exception>") so that no Python object
// crosses the C++ stack.
template <typename F>
auto CallPython(const char* what, F&& call) -> decltype(call()) {
  py::gil_scoped_acquire gil;
  try {
    return call();
  } catch (py::error_already_set& e) {
    throw std::runtime_error(std::string(what) + ": " + e.what());
  }
}

}  // namespace steplab::python

#endif  // STEPLAB_PYTHON_BINDINGS_H_
