// One closed-loop run as the Python module holds it (bind_simulation.cc):
// the scenario, the flags, the nominal plan and the controller built by the
// registered factory, so that a user can add constraints and hooks to the
// controller (bind_ismpc.cc, bind_dcm.cc) before run() simulates.
#ifndef STEPLAB_PYTHON_RUN_HANDLE_H_
#define STEPLAB_PYTHON_RUN_HANDLE_H_

#include <pybind11/pybind11.h>

#include <atomic>
#include <memory>
#include <stdexcept>
#include <string>

#include "control/built_controller.h"
#include "scenario/scenario.h"
#include "sim/run.h"
#include "sim/simulate_overrides.h"
#include "walk/footstep_plan.h"

namespace steplab::python {

namespace py = pybind11;

// Whether the calling thread is inside a Python tick hook right now: the
// structure calls (add_linear_constraint, add_parameter, set_tick_hook, ...)
// refuse to run there (they are set-up only, and replacing the hook that is
// running would destroy it mid-call).
bool InTickHook();
class TickHookScope {
 public:
  TickHookScope();
  ~TickHookScope();
};
// Throws std::logic_error naming `what` when called from a tick hook.
void CheckSetUp(const char* what);

// A Python callable kept by C++ code that may destroy it without the GIL.
std::shared_ptr<py::function> KeepCallable(py::function f);

struct RunHandle {
  scenario::Scenario scenario;
  sim::SimulateOverrides flags;
  walk::FootstepPlan nominal;
  control::BuiltController built;
  bool started = false;
  // The simulated time [s] of the last progress report (every 50 ticks),
  // readable from any thread during run().
  std::atomic<double> progress_t_s{-1.0};
};

}  // namespace steplab::python

#endif  // STEPLAB_PYTHON_RUN_HANDLE_H_
