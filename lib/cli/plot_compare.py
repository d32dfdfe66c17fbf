#!/usr/bin/env python3
"""Figures of a `steplab compare` run, from its CSV logs.

    /usr/bin/python3 plot_compare.py RESULTS_DIR

Reads RESULTS_DIR/runs.json (written by `steplab compare`) and each run's
log.csv / footsteps.csv / summary.json; writes PNGs into RESULTS_DIR/figures/:
  fig1_plane_<plant>.png        footsteps, ZMP/VRP and DCM in the plane, one
                                panel per controller and push (seed Fig. 1)
  fig2_dcm_eos.png              the step adapter's DCM^eos over time (seed Fig. 2)
  fig3_timing_<push>.png        step-timing change of each step (seed Fig. 3)
  fig4_feasibility_<scen>.png   IS-MPC feasibility region and x_u per tail
Prints the files it wrote. Needs matplotlib (Debian: python3-matplotlib).
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = {}
    if rows:
        for k in rows[0].keys():
            vals = []
            for r in rows:
                try:
                    vals.append(float(r[k]))
                except (TypeError, ValueError):
                    vals.append(r[k])
            cols[k] = vals
    return cols, rows


def plan_kind(row):
    for key in ("plan", "kind", "source", "which"):
        if key in row:
            return row[key]
    return "executed"


def foot_polygon(x, y, yaw, lx, ly):
    c, s = math.cos(yaw), math.sin(yaw)
    pts = []
    for dx, dy in ((lx / 2, ly / 2), (-lx / 2, ly / 2), (-lx / 2, -ly / 2), (lx / 2, -ly / 2)):
        pts.append((x + c * dx - s * dy, y + s * dx + c * dy))
    return pts


def label(run):
    if run["controller"] == "ismpc":
        return "IS-MPC (%s)" % run.get("tail", "")
    return "DCM + step adapter"


def plane_panel(ax, run):
    d = run["dir"]
    log, _ = read_csv(os.path.join(d, "log.csv"))
    _, steps = read_csv(os.path.join(d, "footsteps.csv"))
    summ = run.get("summary", {})
    lx = summ.get("robot", {}).get("d_zx_m", 0.08)
    ly = summ.get("robot", {}).get("d_zy_m", 0.08)
    for r in steps:
        kind = plan_kind(r)
        poly = foot_polygon(float(r["x"]), float(r["y"]), float(r["theta"]), lx, ly)
        if kind.startswith("nom"):
            ax.add_patch(Polygon(poly, closed=True, fill=False, ls="--", ec="0.6", lw=0.8))
        else:
            ax.add_patch(Polygon(poly, closed=True, fill=True, fc=(0.2, 0.4, 0.9, 0.12),
                                 ec="tab:blue", lw=1.0))
    ax.plot(log["zmp_cmd_x"], log["zmp_cmd_y"], color="tab:orange", lw=0.8,
            label="ZMP/VRP commanded")
    ax.plot(log["zmp_x"], log["zmp_y"], color="tab:green", lw=0.8, ls=":", label="ZMP applied")
    ax.plot(log["dcm_x"], log["dcm_y"], color="tab:red", lw=1.0, label="DCM")
    ax.plot(log["com_x"], log["com_y"], color="k", lw=0.6, label="CoM")
    pushed = [i for i, (px, py) in enumerate(zip(log["push_x"], log["push_y"]))
              if abs(px) + abs(py) > 0]
    if pushed:
        i = pushed[0]
        px, py = log["push_x"][i], log["push_y"][i]
        n = math.hypot(px, py)
        ax.annotate("", xy=(log["com_x"][i], log["com_y"][i]),
                    xytext=(log["com_x"][i] - 0.15 * px / n, log["com_y"][i] - 0.15 * py / n),
                    arrowprops=dict(arrowstyle="->", color="m", lw=1.5))
    verdict = "recovered" if summ.get("recovered") else ("FELL" if summ.get("fell") else "not settled")
    ax.set_title("%s, %s\n%s" % (label(run), run["scenario"], verdict), fontsize=8)
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.tick_params(labelsize=7)


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    root = sys.argv[1]
    with open(os.path.join(root, "runs.json")) as f:
        runs = json.load(f)["runs"]
    for r in runs:
        r["dir"] = os.path.join(root, r["dir"])
        sp = os.path.join(r["dir"], "summary.json")
        r["summary"] = json.load(open(sp)) if os.path.exists(sp) else {}
    ok = [r for r in runs if r.get("exit_code", 1) == 0]
    figdir = os.path.join(root, "figures")
    os.makedirs(figdir, exist_ok=True)
    written = []

    # Fig. 1: plane view, one panel per controller (columns) and scenario (rows).
    for plant in sorted({r["plant"] for r in ok}):
        sel = [r for r in ok if r["plant"] == plant and
               (r["controller"] == "dcm" or r.get("tail") == "anticipative")]
        scen = sorted({r["scenario"] for r in sel})
        ctrl = ["dcm", "ismpc"]
        if not sel:
            continue
        fig, axes = plt.subplots(len(scen), 2, figsize=(11, 2.6 * len(scen)), squeeze=False)
        for i, s in enumerate(scen):
            for j, c in enumerate(ctrl):
                rr = [r for r in sel if r["scenario"] == s and r["controller"] == c]
                if rr:
                    plane_panel(axes[i][j], rr[0])
                else:
                    axes[i][j].axis("off")
        axes[0][0].legend(fontsize=6, loc="upper left")
        fig.suptitle("Footsteps, ZMP/VRP and DCM (%s plant)" % plant)
        fig.tight_layout()
        p = os.path.join(figdir, "fig1_plane_%s.png" % plant)
        fig.savefig(p, dpi=130)
        plt.close(fig)
        written.append(p)

    # Fig. 2: step adapter DCM^eos over time.
    sel = [r for r in ok if r["controller"] == "dcm" and r["plant"] == "ideal"
           and "push" in r["scenario"]]
    if sel:
        fig, axes = plt.subplots(len(sel), 2, figsize=(10, 2.6 * len(sel)), squeeze=False)
        for i, r in enumerate(sel):
            log, _ = read_csv(os.path.join(r["dir"], "log.csv"))
            keys = [k for k in log if "eos" in k]
            for j, axis in enumerate("xy"):
                ax = axes[i][j]
                for k in keys:
                    if k.endswith("_" + axis):
                        ax.plot(log["t"], log[k], lw=1.0, label=k)
                push = [t for t, px, py in zip(log["t"], log["push_x"], log["push_y"])
                        if abs(px) + abs(py) > 0]
                if push:
                    ax.axvspan(push[0], push[-1], color="m", alpha=0.15, label="push")
                ax.set_title("%s: DCM^eos %s [m]" % (r["scenario"], axis), fontsize=8)
                ax.set_xlabel("t [s]", fontsize=7)
                ax.grid(alpha=0.3)
                ax.legend(fontsize=6)
        fig.tight_layout()
        p = os.path.join(figdir, "fig2_dcm_eos.png")
        fig.savefig(p, dpi=130)
        plt.close(fig)
        written.append(p)

    # Fig. 3: timing change per step after the push.
    for s in sorted({r["scenario"] for r in ok if "push" in r["scenario"]}):
        sel = [r for r in ok if r["scenario"] == s and r["plant"] == "physical"]
        if not sel:
            continue
        fig, ax = plt.subplots(figsize=(7, 3))
        width = 0.8 / max(1, len(sel))
        for k, r in enumerate(sel):
            _, steps = read_csv(os.path.join(r["dir"], "footsteps.csv"))
            nom = {int(x["index"]): float(x["t_impact"]) for x in steps
                   if plan_kind(x).startswith("nom")}
            exe = {int(x["index"]): float(x["t_impact"]) for x in steps
                   if not plan_kind(x).startswith("nom")}
            idx = sorted(set(nom) & set(exe))
            ax.bar([i + k * width for i in idx], [exe[i] - nom[i] for i in idx], width,
                   label=label(r))
        ax.set_xlabel("step index")
        ax.set_ylabel("t_impact executed − nominal [s]")
        ax.set_title("Step timing change, %s (physical plant)" % s, fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        p = os.path.join(figdir, "fig3_timing_%s.png" % s)
        fig.savefig(p, dpi=130)
        plt.close(fig)
        written.append(p)

    # Fig. 4: IS-MPC feasibility region and x_u, per tail.
    for s in sorted({r["scenario"] for r in ok}):
        sel = [r for r in ok if r["scenario"] == s and r["controller"] == "ismpc"
               and r["plant"] == "physical"]
        if not sel:
            continue
        fig, axes = plt.subplots(len(sel), 2, figsize=(10, 2.4 * len(sel)), squeeze=False)
        for i, r in enumerate(sel):
            log, _ = read_csv(os.path.join(r["dir"], "log.csv"))
            for j, axis in enumerate("xy"):
                ax = axes[i][j]
                lo, hi, xu = "xu_min_" + axis, "xu_max_" + axis, "xu_" + axis
                if lo in log and hi in log:
                    ax.fill_between(log["t"], log[lo], log[hi], color="tab:green", alpha=0.25,
                                    label="feasibility region")
                if xu in log:
                    ax.plot(log["t"], log[xu], color="tab:red", lw=1.0, label="x_u")
                ax.set_title("%s, %s tail: %s [m]" % (s, r.get("tail"), axis), fontsize=8)
                ax.grid(alpha=0.3)
                ax.tick_params(labelsize=7)
        axes[0][0].legend(fontsize=6)
        fig.tight_layout()
        p = os.path.join(figdir, "fig4_feasibility_%s.png" % s)
        fig.savefig(p, dpi=130)
        plt.close(fig)
        written.append(p)

    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
