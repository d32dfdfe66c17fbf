#!/usr/bin/env python3
"""Overlay of runs of one scenario on different plants (e.g. the LIP ideal,
the LIP physical, MuJoCo).

    /usr/bin/python3 plot_plants.py --run LABEL=DIR [--run LABEL=DIR ...]
                                    --out FILE.png [--foot-size LENGTH,WIDTH]

Each DIR is a `steplab simulate --out DIR` run directory (log.csv,
footsteps.csv, summary.json; docs/file-formats.md). Writes FILE.png and
FILE.pdf beside it: one colour per run; rows CoM, DCM and ZMP vs t [s]
(the ZMP the plant applied: the LIP's, or the multibody plant's measured
centre of pressure, solid; the commanded ZMP/VRP dotted), sagittal (x [m])
left and lateral (y [m]) right; below, the top view: each run's executed
footsteps and CoM path. The time spans with a push are shaded; a run that
fell ends in an x and says so in the legend. Prints "wrote PATH" per file.

The runs must be of the same scenario (summary.json's scenario.name) unless
--any-scenario. Bad input (a missing directory, file or column, an empty
log, a value that is not a number, a malformed --run or --out) is one line
on stderr naming the file and column (or the option), exit status 2, no
output written (both files are written to temporary names, then renamed).
Needs matplotlib (Debian: python3-matplotlib).
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch, Polygon  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_robot import (InputError, Parser, check_run_dir, foot_rectangle,  # noqa: E402
                        parse_list, push_intervals, read_footsteps, read_log,
                        read_summary)

PROG = "plot_plants.py"
LOG_NUMERIC = ("t", "com_x", "com_y", "dcm_x", "dcm_y", "zmp_x", "zmp_y", "zmp_cmd_x",
               "zmp_cmd_y", "push_x", "push_y")
LOG_FINITE = ("t", "push_x", "push_y")
PUSH_SHADE = dict(color="m", alpha=0.12, lw=0)
FELL_COLOUR = "tab:red"
ROWS = (("com", "CoM"), ("dcm", "DCM"), ("zmp", "ZMP applied / CoP measured"))


class Run:
    def __init__(self, label, run_dir):
        check_run_dir(run_dir)
        self.label, self.dir = label, run_dir
        self.summary = read_summary(run_dir)
        self.log = read_log(run_dir, LOG_NUMERIC, LOG_FINITE)
        self.steps = [s for s in read_footsteps(run_dir) if s["plan"] == "executed"]
        self.fell = bool(self.summary.get("fell"))
        scen = self.summary.get("scenario")
        self.scenario = scen.get("name") if isinstance(scen, dict) else None

    def legend(self):
        text = "%s (plant %s)" % (self.label, self.summary["plant"])
        if self.fell:
            text += ", FELL at t = %.2f s" % self.log["t"][-1]
        return text


def parse_runs(specs, any_scenario):
    if not specs:
        raise InputError("--run: at least one LABEL=DIR expected")
    runs, labels = [], set()
    for spec in specs:
        label, sep, d = spec.partition("=")
        if not sep or not label.strip() or not d:
            raise InputError("--run: '%s', expected LABEL=DIR" % spec)
        if label in labels:
            raise InputError("--run: label '%s' given twice" % label)
        labels.add(label)
        runs.append(Run(label, d))
    names = {r.scenario for r in runs}
    if len(names) > 1 and not any_scenario:
        raise InputError("--run: the runs are of different scenarios (%s; summary.json key "
                         "'scenario.name'); pass --any-scenario to overlay them anyway"
                         % ", ".join("%s: %s" % (r.label, r.scenario) for r in runs))
    return runs


def check_out(out):
    if not out.endswith(".png"):
        raise InputError("--out: '%s', expected a FILE.png (FILE.pdf is written beside it)"
                         % out)
    parent = os.path.dirname(out) or "."
    if not os.path.isdir(parent):
        raise InputError("--out: '%s': the directory '%s' is missing" % (out, parent))
    for p in (out, out[:-4] + ".pdf"):
        if os.path.isdir(p):
            raise InputError("--out: '%s' is a directory" % p)


def shade_pushes(ax, runs):
    """One shaded span per distinct push interval of the runs [s]."""
    seen = set()
    for r in runs:
        t = r.log["t"]
        period = t[1] - t[0] if len(t) > 1 else 0.0
        for a, b in push_intervals(t, r.log["push_x"], r.log["push_y"]):
            span = (round(t[a], 6), round(t[b] + period, 6))
            if span not in seen:
                seen.add(span)
                ax.axvspan(*span, **PUSH_SHADE)


def time_panels(axes, runs, colours):
    for row, (key, name) in enumerate(ROWS):
        for col, axis in enumerate("xy"):
            ax = axes[row][col]
            shade_pushes(ax, runs)
            for r, c in zip(runs, colours):
                t, v = r.log["t"], r.log["%s_%s" % (key, axis)]
                ax.plot(t, v, color=c, lw=1.0)
                if key == "zmp":
                    ax.plot(t, r.log["zmp_cmd_%s" % axis], color=c, lw=0.8, ls=":")
                if r.fell:
                    ax.plot([t[-1]], [v[-1]], marker="x", color=FELL_COLOUR, ms=8, mew=2)
            ax.set_ylabel("%s %s [m]" % (name.split(" ")[0] if key != "zmp" else "ZMP/CoP",
                                         axis), fontsize=8)
            ax.set_title("%s, %s" % (name, "sagittal (x)" if axis == "x" else "lateral (y)"),
                         fontsize=9)
            ax.grid(alpha=0.3)
            ax.tick_params(labelsize=7)
            if row == len(ROWS) - 1:
                ax.set_xlabel("t [s]", fontsize=8)


def top_panel(ax, runs, colours, foot_size):
    for r, c in zip(runs, colours):
        for s in r.steps:
            if foot_size:
                ax.add_patch(Polygon(foot_rectangle(s["x"], s["y"], s["theta"], *foot_size),
                                     closed=True, fill=False, ec=c, lw=1.0))
            else:
                ax.plot([s["x"]], [s["y"]], ls="", marker="s" if s["foot"] == "L" else "D",
                        mfc="none", mec=c, ms=6)
        ax.plot(r.log["com_x"], r.log["com_y"], color=c, lw=1.0)
        pushed = [i for i, (a, b) in enumerate(zip(r.log["push_x"], r.log["push_y"]))
                  if a or b]
        if pushed:
            ax.plot([r.log["com_x"][i] for i in pushed], [r.log["com_y"][i] for i in pushed],
                    color="m", lw=3, alpha=0.5, solid_capstyle="butt")
        if r.fell:
            ax.plot([r.log["com_x"][-1]], [r.log["com_y"][-1]], marker="x",
                    color=FELL_COLOUR, ms=9, mew=2)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]", fontsize=8)
    ax.set_ylabel("y [m]", fontsize=8)
    ax.set_title("top view: executed footsteps (%s) and CoM paths (magenta: pushed)"
                 % ("outlines" if foot_size else "L square, R diamond"), fontsize=9)
    ax.grid(alpha=0.3)
    ax.tick_params(labelsize=7)


def figure(runs, foot_size):
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    colours = [colours[k % len(colours)] for k in range(len(runs))]
    fig = plt.figure(figsize=(11, 12))
    grid = fig.add_gridspec(4, 2, height_ratios=[1, 1, 1, 1.3], hspace=0.45, wspace=0.2,
                            top=0.94, bottom=0.12, left=0.08, right=0.98)
    axes = [[fig.add_subplot(grid[r, c]) for c in range(2)] for r in range(3)]
    for col in range(2):
        for row in range(1, 3):
            axes[row][col].sharex(axes[0][col])
    time_panels(axes, runs, colours)
    top_panel(fig.add_subplot(grid[3, :]), runs, colours, foot_size)
    handles = [Line2D([], [], color=c, lw=1.5) for c in colours]
    labels = [r.legend() for r in runs]
    handles += [Line2D([], [], color="0.3", lw=1.0), Line2D([], [], color="0.3", lw=0.8, ls=":"),
                Patch(**PUSH_SHADE)]
    labels += ["ZMP row: applied (LIP) / measured CoP (multibody)",
               "ZMP row: commanded ZMP/VRP", "push"]
    if any(r.fell for r in runs):
        handles.append(Line2D([], [], color=FELL_COLOUR, marker="x", ls="", mew=2))
        labels.append("fell: where the run stopped")
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=8, frameon=False)
    names = sorted({str(r.scenario) for r in runs})
    fig.suptitle("One scenario on different plants: %s" % ", ".join(names), fontsize=11)
    return fig


def main(argv=None):
    p = Parser(prog=PROG, description=__doc__,
               formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--run", action="append", metavar="LABEL=DIR", default=[],
                   help="a run directory and its legend label (repeat per plant)")
    p.add_argument("--out", required=True, metavar="FILE.png",
                   help="the figure; FILE.pdf is written beside it")
    p.add_argument("--foot-size", metavar="LENGTH,WIDTH",
                   help="draw the footsteps as rectangles of this size [m] "
                        "(default: markers)")
    p.add_argument("--any-scenario", action="store_true",
                   help="overlay runs of different scenarios")
    args = p.parse_args(argv)
    try:
        check_out(args.out)
        foot_size = None
        if args.foot_size is not None:
            foot_size = tuple(parse_list("--foot-size", args.foot_size, 2))
            if not all(v > 0 for v in foot_size):
                raise InputError("--foot-size: '%s', expected two positive lengths [m]"
                                 % args.foot_size)
        runs = parse_runs(args.run, args.any_scenario)
    except InputError as e:
        print("%s: error: %s" % (PROG, e), file=sys.stderr)
        return 2
    fig = figure(runs, foot_size)
    finals = [args.out, args.out[:-4] + ".pdf"]
    stem = os.path.join(os.path.dirname(args.out) or ".",
                        ".%s.tmp-%d" % (os.path.basename(args.out)[:-4], os.getpid()))
    temps = [stem + ".png", stem + ".pdf"]
    try:
        for tmp, fmt in zip(temps, ("png", "pdf")):
            fig.savefig(tmp, format=fmt, dpi=130)
        for tmp, final in zip(temps, finals):
            os.replace(tmp, final)
    finally:
        for tmp in temps:
            if os.path.exists(tmp):
                os.remove(tmp)
        plt.close(fig)
    for f in finals:
        print("wrote %s" % f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
