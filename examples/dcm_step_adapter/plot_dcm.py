#!/usr/bin/env python3
"""Figures of docs/dcm-controller.md from the runs of dcm_step_adapter.

  dcm_step_adapter --solver dense --out RUNS
  python3 plot_dcm.py RUNS FIGDIR

Each figure as PNG and PDF (NAME.png, NAME.pdf):
fig1_walks     footsteps (nominal dashed, executed solid), DCM and commanded VRP
               for the sagittal and lateral pushes (seed Fig. 1)
fig2_dcm_eos   the step adapter's DCM^eos during the pushed step (seed Fig. 2)
fig3_timing    each step's duration change, executed - nominal (seed Fig. 3)
fig4_vrp       how far the commanded VRP lies outside the support polygon
A run that fell is marked "(FELL at t = ... s)" in its legend or title.
"""
import csv
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

FOOT = 0.08  # d_z,x = d_z,y of hrp4_seed [m]


def save(fig, out, name):
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(out, name + "." + ext), dpi=110, bbox_inches="tight")
    plt.close(fig)


def fell_text(cols, run_dir):
    """' (FELL at t = ... s)' when the run fell (the log stops at the fall)."""
    summary = os.path.join(run_dir, "summary.json")
    if os.path.exists(summary) and json.load(open(summary)).get("fell"):
        return " (FELL at t = %.2f s)" % cols["t"][-1]
    return ""


def load(run_dir):
    log = list(csv.DictReader(open(os.path.join(run_dir, "log.csv"))))
    steps = list(csv.DictReader(open(os.path.join(run_dir, "footsteps.csv"))))
    cols = {k: [float(r[k]) for r in log] for k in log[0]
            if k not in ("support", "solver_status", "solver_detail", "fallback")}
    nominal = [s for s in steps if s["plan"] == "nominal"]
    executed = [s for s in steps if s["plan"] == "executed"]
    cols["fell"] = fell_text(cols, run_dir)
    return cols, nominal, executed


def feet(ax, steps, style, colour):
    for s in steps:
        x, y = float(s["x"]), float(s["y"])
        ax.add_patch(Rectangle((x - FOOT / 2, y - FOOT / 2), FOOT, FOOT, fill=False,
                               linestyle=style, edgecolor=colour, linewidth=1.0))


def fig1(runs, out):
    fig, axes = plt.subplots(2, 1, figsize=(9, 6.5))
    for ax, (name, title) in zip(axes, [("sagittal_ideal", "94 N sagittal push"),
                                        ("lateral_ideal", "78 N lateral push")]):
        cols, nominal, executed = runs[name]
        feet(ax, nominal, "--", "0.6")
        feet(ax, executed, "-", "k")
        ax.plot(cols["dcm_x"], cols["dcm_y"], "b", lw=1, label="DCM")
        ax.plot(cols["dcm_ref_x"], cols["dcm_ref_y"], "c:", lw=1, label="DCM reference")
        ax.plot(cols["zmp_cmd_x"], cols["zmp_cmd_y"], "r", lw=0.7, label="commanded VRP")
        ax.set_aspect("equal")
        ax.set_ylim(-0.35, 0.35)
        ax.set_title(f"DCM controller, {title} (ideal plant){cols['fell']}")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, frameon=False)
    fig.tight_layout()
    save(fig, out, "fig1_walks")


def fig2(runs, out):
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for name, marker in [("sagittal_ideal", "o"), ("lateral_ideal", "s")]:
        cols, nominal, executed = runs[name]
        t, solved = cols["t"], cols["adapter_solved"]
        stance = cols["stance"]
        idx = [i for i in range(len(t)) if solved[i] > 0 and stance[i] == 5]
        sc = ax.scatter([cols["dcm_eos_x"][i] for i in idx], [cols["dcm_eos_y"][i] for i in idx],
                        c=[t[i] for i in idx], cmap="viridis", marker=marker, s=12,
                        label=name.replace("_ideal", "") + cols["fell"])
        first = idx[0]
        ax.plot(cols["dcm_eos_x"][first], cols["dcm_eos_y"][first], "kx", ms=9)
    fig.colorbar(sc, label="t [s]")
    ax.set_xlabel("DCM$^{eos}$ x [m]")
    ax.set_ylabel("DCM$^{eos}$ y [m]")
    ax.set_title("Step adapter's DCM$^{eos}$ while foot 5 stands (x: first solution)")
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=2, frameon=False)
    fig.tight_layout()
    save(fig, out, "fig2_dcm_eos")


def fig3(runs, out):
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for name in ["sagittal_ideal", "lateral_ideal", "sagittal_physical"]:
        cols, nominal, executed = runs[name]
        n = min(len(nominal), len(executed))
        t_end = cols["t"][-1] if cols["fell"] else float("inf")  # landed before the fall
        te = [float(executed[j]["t_impact"]) for j in range(n)]
        tn = [float(nominal[j]["t_impact"]) for j in range(n)]
        js = [j for j in range(1, n) if te[j] <= t_end]
        # Step j lasts from impact j-1 to impact j: its own change, not the
        # cumulative shift of the impacts.
        ax.plot(js, [(te[j] - te[j - 1]) - (tn[j] - tn[j - 1]) for j in js], "o-", ms=4,
                label=name + cols["fell"])
    ax.axhline(0, color="0.7", lw=0.8)
    ax.set_xlabel("step j (from impact j-1 to impact j)")
    ax.set_ylabel("duration, executed - nominal [s]")
    ax.set_title("Step duration change (DCM controller)")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    fig.tight_layout()
    save(fig, out, "fig3_timing")


def fig4(runs, out):
    fig, ax = plt.subplots(figsize=(7, 3.5))
    for name in ["nominal_ideal", "sagittal_ideal", "lateral_ideal", "lateral_physical"]:
        cols = runs[name][0]
        ax.plot(cols["t"], cols["vrp_outside_m"], lw=0.8, label=name + cols["fell"])
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("VRP signed distance [m]\n(> 0: outside)")
    ax.set_title("Commanded VRP vs the support polygon")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    fig.tight_layout()
    save(fig, out, "fig4_vrp")


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    runs_dir, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    runs = {d: load(os.path.join(runs_dir, d)) for d in os.listdir(runs_dir)
            if os.path.exists(os.path.join(runs_dir, d, "log.csv"))}
    fig1(runs, out)
    fig2(runs, out)
    fig3(runs, out)
    fig4(runs, out)


if __name__ == "__main__":
    main()
