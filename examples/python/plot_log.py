"""Plots a closed-loop log (matplotlib, Agg backend: no display needed).

Simulates a scenario with IS-MPC and draws CoM, ZMP and DCM over time and
the footsteps in the plane into OUT/log.png.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/plot_log.py --out /tmp/plot
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import steplab  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, "..", "scenarios", "seed_push_lateral.yaml")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument("--scenario", default=SCENARIO)
    parser.add_argument("--controller", default="ismpc")
    args = parser.parse_args()
    r = steplab.simulate(args.scenario, args.controller)
    log = r.log
    fig, axes = plt.subplots(3, 1, figsize=(8, 9))
    for ax, axis in zip(axes[:2], "xy"):
        ax.plot(log["t"], log["com_" + axis], label="CoM")
        ax.plot(log["t"], log["zmp_" + axis], label="ZMP")
        ax.plot(log["t"], log["dcm_" + axis], label="DCM", linestyle="--")
        ax.set_xlabel("t [s]")
        ax.set_ylabel(axis + " [m]")
        ax.legend()
    plan = r.footsteps_csv.strip().split("\n")
    header = plan[0].split(",")
    rows = [dict(zip(header, line.split(","))) for line in plan[1:]]
    executed = [row for row in rows if row["plan"] == "executed"]
    axes[2].plot([float(s["x"]) for s in executed], [float(s["y"]) for s in executed], "s",
                 label="footsteps (executed)")
    axes[2].plot(log["com_x"], log["com_y"], label="CoM")
    axes[2].set_xlabel("x [m]")
    axes[2].set_ylabel("y [m]")
    axes[2].set_aspect("equal")
    axes[2].legend()
    fig.suptitle("%s, %s: recovered %s" % (os.path.basename(args.scenario), args.controller,
                                          r.summary["recovered"]))
    fig.tight_layout()
    path = os.path.join(args.out, "log.png")
    fig.savefig(path, dpi=80)
    print("wrote", path)


if __name__ == "__main__":
    main()
