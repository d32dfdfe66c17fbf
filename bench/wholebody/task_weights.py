#!/usr/bin/python3
"""The whole-body QP's task weights against tracking on the seed's nominal walk.

Runs `steplab simulate examples/scenarios/seed_nominal.yaml --plant mujoco` for
both controllers over com_weight x swing_weight x torso_weight (the scenario's
`mujoco.wbc` keys, docs/humanoid.md) and prints a markdown table of what the
defaults were chosen by: the CoM acceleration error (|c_ddot - c_ddot*| per
physics step, p90 [m/s^2]) and the largest landing error (position [mm], time
[ms]) against the controller's command at touch-down; plus whether the walk
recovered, the largest torso tilt [deg] and |tau|/tau_max.

    /usr/bin/python3 bench/wholebody/task_weights.py [--steplab build/formulations/cli/steplab]
"""
import argparse
import itertools
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steplab", default=os.path.join(ROOT, "build/formulations/cli/steplab"))
    ap.add_argument("--com", default="10,100", help="com_weight values (comma-separated)")
    ap.add_argument("--swing", default="10,100", help="swing_weight values")
    ap.add_argument("--torso", default="1,10,100", help="torso_weight values")
    a = ap.parse_args()
    if not os.access(a.steplab, os.X_OK):
        sys.exit(f"task_weights.py: --steplab: no executable at {a.steplab} (build first)")
    base = open(os.path.join(ROOT, "examples/scenarios/seed_nominal.yaml")).read()
    grid = itertools.product(*(v.split(",") for v in (a.com, a.swing, a.torso)))
    print("| com | swing | torso | controller | recovered | CoM acc. error p90 [m/s²] "
          "| landing [mm] | landing [ms] | tilt [deg] | max τ/τ_max |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for cw, sw, tw in grid:
            scen = os.path.join(tmp, "seed_nominal.yaml")
            with open(scen, "w") as f:
                f.write(base + f"\nmujoco:\n  wbc: {{com_weight: {cw}, swing_weight: {sw}, "
                               f"torso_weight: {tw}}}\n")
            for c in ("ismpc", "dcm"):
                out = os.path.join(tmp, f"run_{c}")
                subprocess.run([a.steplab, "simulate", scen, "--controller", c, "--plant", "mujoco",
                                "--out", out, "--quiet"], check=True)
                j = json.load(open(os.path.join(out, "summary.json")))
                m = j["multibody"]
                print(f"| {cw} | {sw} | {tw} | {c} | {'yes' if j['recovered'] else 'no'} "
                      f"| {m['com_acceleration_error_mps2']['p90']:.3f} "
                      f"| {1e3 * m['max_touchdown_position_error_m']:.1f} "
                      f"| {1e3 * m['max_touchdown_time_error_s']:.0f} "
                      f"| {m['max_torso_tilt_deg']:.2f} | {m['max_torque_ratio']:.2f} |",
                      flush=True)


if __name__ == "__main__":
    main()
