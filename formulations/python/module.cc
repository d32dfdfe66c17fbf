// The _steplab extension module: the C++ half of `import steplab`
// (docs/python.md). The package's __init__.py re-exports it.
#include <pybind11/pybind11.h>

#include <stdexcept>

#include "bindings.h"
#include "cli/version.h"
#include "scenario/input_error.h"

PYBIND11_MODULE(_steplab, m) {
  namespace py = pybind11;
  m.doc() = "steplab: humanoid push-recovery controllers as sparse QP/NLP formulations";
  static py::exception<steplab::scenario::InputError> input_error(m, "InputError",
                                                                  PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const steplab::scenario::InputError& e) {
      input_error(e.what());
    } catch (const std::logic_error& e) {
      // invalid_argument, domain_error, length_error and out_of_range keep
      // pybind11's own translation (ValueError, IndexError) below.
      if (dynamic_cast<const std::invalid_argument*>(&e) ||
          dynamic_cast<const std::domain_error*>(&e) ||
          dynamic_cast<const std::length_error*>(&e) ||
          dynamic_cast<const std::out_of_range*>(&e)) {
        throw;
      }
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  m.attr("__version__") = steplab::cli::SteplabVersion();
  m.attr("git_commit") = steplab::cli::SteplabGitCommit();
  steplab::python::BindModel(m);
  steplab::python::BindScenario(m);
  steplab::python::BindSimulation(m);
  steplab::python::BindIsmpc(m);
  steplab::python::BindDcm(m);
}
