"""Per-tick cost of a Python IS-MPC tick hook against the same constraint
kept in C++ (docs/python.md, "Overhead of Python hooks").

The constraint: |lateral CoM velocity| <= v at horizon samples 10, 20, ...,
C, v a parameter (examples/ismpc_custom_constraint), v = 1 m/s (not
binding). Configurations, on
the same scenario and solver (the runs are identical tick for tick:
tests/python/test_hooks.py):
  cpp_constraint        v set once; C++ re-syncs the constraint every tick
  python_hook_param     a Python hook sets v (to the same value) every tick
  python_hook_state     the hook also reads the tick's state (numpy copies)
  python_hook_empty     a hook that does nothing, no constraint change
  no_hook               no hook, same constraint (= cpp_constraint; a check
                        of the run-to-run spread)
Each is run --repeats times, interleaved; the figure is the closed loop's
wall time per tick (summary wall_time_s / ticks), median over repeats, and
the overhead is each hook configuration's median minus cpp_constraint's.

    PYTHONPATH=build/python /usr/bin/python3 bench/python/hook_overhead.py \
        --out bench/python/hook_overhead.json  [--solver pdas --repeats 15]
"""
import argparse
import datetime
import json
import os
import platform
import statistics

import steplab

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, "..", "..", "examples", "scenarios", "seed_push_sagittal.yaml")
# Not binding in this scenario (its peak is 0.150 m/s): the QPs cost what
# plain IS-MPC's do, so the loop's spread is small against the hook's cost.
V_COM_MPS = 1.0


def setup(kind):
    def apply(run):
        c = run.ismpc
        v = c.add_parameter("v_com", V_COM_MPS)
        rows = [steplab.com_velocity_at(i, "y") for i in range(10, c.control_samples + 1, 10)]
        c.add_linear_constraint("com_velocity_limit", rows, lower=(v, -1.0), upper=(v, 1.0))
        if kind == "python_hook_param":
            c.set_tick_hook(lambda ctrl, problem: v.set(V_COM_MPS))
        elif kind == "python_hook_state":
            def hook(ctrl, problem):
                s = ctrl.state
                v.set(V_COM_MPS if s.com_velocity[1] < 10.0 else V_COM_MPS)
            c.set_tick_hook(hook)
        elif kind == "python_hook_empty":
            c.set_tick_hook(lambda ctrl, problem: None)
    return apply


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", required=True, help="JSON file to write")
    parser.add_argument("--repeats", type=int, default=15)
    parser.add_argument("--solver", default="pdas")
    parser.add_argument("--scenario", default=SCENARIO)
    args = parser.parse_args()
    if args.repeats < 1:
        parser.error("--repeats must be >= 1")
    kinds = ["cpp_constraint", "python_hook_param", "python_hook_state", "python_hook_empty",
             "no_hook"]
    per_tick_us = {k: [] for k in kinds}
    ticks = {}
    for _ in range(args.repeats):
        for kind in kinds:
            r = steplab.simulate(args.scenario, "ismpc", solver=args.solver, setup=setup(kind))
            ticks[kind] = r.ticks
            per_tick_us[kind].append(1e6 * r.summary["wall_time_s"] / r.ticks)
    median = {k: statistics.median(v) for k, v in per_tick_us.items()}
    report = {
        "benchmark": "python tick hook overhead per tick",
        "command": "PYTHONPATH=build/python /usr/bin/python3 bench/python/hook_overhead.py "
                   "--out %s --repeats %d --solver %s" % (args.out, args.repeats, args.solver),
        "date": datetime.datetime.now().isoformat(timespec="seconds"),
        "machine": {"platform": platform.platform(), "processor": platform.processor(),
                    "cpus": os.cpu_count(), "python": platform.python_version()},
        "steplab": {"version": steplab.__version__, "git_commit": steplab.git_commit},
        "scenario": os.path.relpath(args.scenario, os.path.join(HERE, "..", "..")),
        "solver": args.solver,
        "ticks": ticks,
        "wall_time_per_tick_us": {"median": median, "runs": per_tick_us},
        "overhead_per_tick_us_vs_cpp_constraint": {
            k: median[k] - median["cpp_constraint"] for k in kinds if k != "cpp_constraint"},
    }
    with open(args.out, "w") as f:
        json.dump(report, f, indent=2)
    for k in kinds:
        print("%-18s %9.2f us/tick (median of %d)  overhead %+8.2f us"
              % (k, median[k], args.repeats, median[k] - median["cpp_constraint"]))


if __name__ == "__main__":
    main()
