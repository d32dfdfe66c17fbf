"""A custom IS-MPC constraint in closed loop, from Python (the Python twin
of examples/ismpc_custom_constraint/main.cc).

"com_velocity_limit": |lateral CoM velocity| <= V_COM [m/s] at horizon
samples 10, 20, ..., C (a quantity constraint: synced in C++ every tick);
"zmp_velocity_limit": |ZMP velocity| <= v_zmp(t), a parameter the Python
tick hook sets every tick: 2 V_ZMP for the first second, then V_ZMP.
Runs the seed sagittal push on the physical plant, plain and constrained,
and writes OUT/summary_plain.json, OUT/summary_constrained.json.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/ismpc_custom_constraint.py --out /tmp/c
"""
import argparse
import json
import os

import numpy as np

import steplab

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, "..", "scenarios", "seed_push_sagittal.yaml")


def add_constraints(run, v_com_mps, v_zmp_mps):
    c = run.ismpc
    C = c.control_samples
    com = [steplab.com_velocity_at(i, "y") for i in range(10, C + 1, 10)]
    c.add_linear_constraint("com_velocity_limit", com, lower=-v_com_mps, upper=v_com_mps)
    v = c.add_parameter("v_zmp", 2 * v_zmp_mps)
    zmp = [steplab.zmp_velocity_at(i, axis) for i in range(C) for axis in ("x", "y")]
    c.add_linear_constraint("zmp_velocity_limit", zmp, lower=(v, -1.0), upper=(v, 1.0))
    t0_s = run.nominal_plan["t_impact"][0]

    def hook(controller, problem):
        v.set(2 * v_zmp_mps if controller.state.t_s < t0_s + 1.0 else v_zmp_mps)

    c.set_tick_hook(hook)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument("--v-com", type=float, default=0.15, help="[m/s], > 0")
    parser.add_argument("--v-zmp", type=float, default=1.5, help="[m/s], > 0")
    parser.add_argument("--scenario", default=SCENARIO)
    args = parser.parse_args()
    if not (args.v_com > 0 and args.v_zmp > 0):
        parser.error("--v-com and --v-zmp must be > 0")
    plain = steplab.simulate(args.scenario, "ismpc", plant="physical")
    constrained = steplab.simulate(args.scenario, "ismpc", plant="physical",
                                   setup=lambda run: add_constraints(run, args.v_com, args.v_zmp))
    for name, r in (("plain", plain), ("constrained", constrained)):
        print("%-11s recovered %-5s peak |lateral CoM velocity| %.4f m/s, %d failed QPs"
              % (name, r.summary["recovered"], np.abs(r.log["comdot_y"]).max(),
                 r.summary["qp_failures"]))
        with open(os.path.join(args.out, "summary_%s.json" % name), "w") as f:
            json.dump(r.summary, f, indent=2)
    if not constrained.summary["recovered"]:
        raise SystemExit("ismpc_custom_constraint: the constrained run did not recover")


if __name__ == "__main__":
    main()
