"""The closed loop (the `steplab simulate` pipeline) from Python."""
import json

import numpy as np

from . import _steplab
from ._scenario import load_scenario

_STRING_COLUMNS = ("support", "solver_status", "solver_detail")


class SimulationResult:
    """What `steplab simulate` writes, in memory.

    summary: summary.json as a dict; log: log.csv's columns in order (numpy
    arrays: floats, str for support/solver_status/solver_detail, bool for
    fallback); footsteps_csv / log_csv: the files' text; write(dir) writes
    the three files as `steplab simulate` does (without the result-set
    marker of --out).
    """

    def __init__(self, native):
        self._native = native
        self.summary = json.loads(native.summary_json)
        log = native.log
        header = native.log_csv.split("\n", 1)[0].split(",")  # log.csv's order
        self.log = {}
        for name in header:
            values = log[name]
            if name in _STRING_COLUMNS:
                self.log[name] = np.array(values, dtype=str)
            elif name == "fallback":
                self.log[name] = np.array(values, dtype=bool)
            else:
                self.log[name] = np.asarray(values, dtype=float)
        self.ticks = native.ticks

    @property
    def log_csv(self):
        return self._native.log_csv

    @property
    def footsteps_csv(self):
        return self._native.footsteps_csv

    def write(self, directory):
        self._native.write(str(directory))

    def __repr__(self):
        return "<steplab.SimulationResult %d ticks, recovered=%s>" % (
            self.ticks, self.summary.get("recovered"))


class Run:
    """One closed-loop run: the controller is built when the Run is made.

    Run(scenario, controller=None, tail=None, solver=None, horizon_s=None,
        preview_s=None, formulation=None, timing_adaptation=None,
        plant=None, push_force_n=None, push_direction=None, push_step=None,
        push_offset_s=None, push_duration_s=None)

    The keywords are `steplab simulate`'s flags (None: as the scenario
    says); the plant name goes to the C++ parser as is. Before run(), add
    constraints and hooks to ``run.ismpc`` (an IsmpcController) or
    ``run.dcm`` (a DcmController); the other is None.
    """

    def __init__(self, scenario, controller=None, **flags):
        self.scenario = load_scenario(scenario)
        self._native = _steplab._Run(self.scenario.native, controller or "", **flags)

    @property
    def controller(self):
        return self._native.controller_name

    @property
    def ismpc(self):
        return self._native.ismpc

    @property
    def dcm(self):
        return self._native.dcm

    @property
    def nominal_plan(self):
        return self._native.nominal_plan

    @property
    def progress_t_s(self):
        """Simulated time [s] of the last progress report (-1 before)."""
        return self._native.progress_t_s

    def run(self, progress=None):
        """Simulates (without the GIL; once). progress(t_s, t_end_s) every 50 ticks."""
        return SimulationResult(self._native.run(progress))


def simulate(scenario, controller=None, setup=None, progress=None, **flags):
    """Runs a scenario in closed loop; returns a SimulationResult.

    setup(run), when given, is called with the Run before it simulates (to
    add constraints and hooks). The other keywords are Run's.
    """
    run = Run(scenario, controller, **flags)
    if setup is not None:
        setup(run)
    return run.run(progress)
