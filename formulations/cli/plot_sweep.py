#!/usr/bin/env python3
"""Figures of a `steplab sweep` (docs/sweeps.md) from DIR/capability_map.csv
and DIR/grid.json, written to DIR/figures/ as PNG and PDF:

  polar[__SET].{png,pdf}        per plant (and --set combination): one polar panel
                                per criterion, one curve per controller: the largest
                                force recoverable at every grid offset, per direction
  heatmap__CONFIG[__SET].{png,pdf}  per controller configuration and plant: one
                                direction x offset panel per criterion, colour = the
                                largest force up to which every grid force passed

Markers: an open circle (polar) or a "+" (heat map) where no grid force failed
(the value is a lower bound: the largest grid force); an "x" where a force
above the first failure passed again (non-monotone).

Usage: /usr/bin/python3 plot_sweep.py DIR
"""
import csv
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

CRITERIA = ["capture", "vrp_feasible", "reachable", "recovered_strict"]
TITLES = {
    "capture": "capture (DCM settles in the final feet)",
    "vrp_feasible": "VRP feasible (commanded VRP in the support)",
    "reachable": "reachable (every landed step reached by the swing foot)",
    "recovered_strict": "recovered, strict (all three)",
}


def safe(text):
    return re.sub(r"[^A-Za-z0-9_.=-]+", "_", text)


def config_name(row):
    if row["tail"] == "-":
        return row["controller"]
    return "%s/%s/%s" % (row["controller"], row["tail"], row["formulation"])


def load(out_dir):
    with open(os.path.join(out_dir, "grid.json")) as f:
        grid = json.load(f)["grid"]
    with open(os.path.join(out_dir, "capability_map.csv")) as f:
        rows = list(csv.DictReader(f))
    return grid, rows


def value(row):
    """Largest passing force [N] (0 when even the smallest grid force fails)."""
    return float(row["max_passing_force_n"]) if row["max_passing_force_n"] else 0.0


def set_label(grid, row):
    keys = [s["key"] for s in grid["sets"]]
    return " ".join("%s=%s" % (k, row[k]) for k in keys)


def group(rows, key):
    out = {}
    for r in rows:
        out.setdefault(key(r), []).append(r)
    return out


def polar_figure(grid, rows, plant, sets, out_dir):
    """One panel per criterion; per controller the minimum over offsets."""
    fig, axes = plt.subplots(1, len(CRITERIA), subplot_kw={"projection": "polar"},
                             figsize=(4.2 * len(CRITERIA), 4.8))
    fmax = max(grid["forces_n"])
    for ax, crit in zip(axes, CRITERIA):
        mine = [r for r in rows if r["criterion"] == crit]
        for cfg, cr in group(mine, config_name).items():
            by_dir = group(cr, lambda r: float(r["direction_deg"]))
            dirs = sorted(by_dir)
            vals = [min(value(r) for r in by_dir[d]) for d in dirs]
            open_ = [all(r["first_failing_force_n"] == "" for r in by_dir[d]) for d in dirs]
            th = [math.radians(d) for d in dirs]
            (line,) = ax.plot(th + th[:1], vals + vals[:1], label=cfg)
            th_open = [t for t, o in zip(th, open_) if o]
            if th_open:
                ax.plot(th_open, [fmax] * len(th_open), "o", mfc="none", color=line.get_color())
        ax.set_title(TITLES[crit], fontsize=9)
        ax.set_ylim(0, fmax * 1.05)
        ax.set_rlabel_position(135)
        ax.set_xlabel("push direction from +x [deg]; radius: force [N]", fontsize=8)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=max(1, len(labels)), fontsize=9,
               frameon=False)
    title = "Largest force recoverable at every push offset [N], plant %s" % plant
    if sets:
        title += ", " + sets
    fig.suptitle(title)
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    return save(fig, out_dir, "polar__%s%s" % (plant, "__" + safe(sets) if sets else ""))


def heatmap_figure(grid, rows, cfg, plant, sets, out_dir):
    dirs = sorted({float(r["direction_deg"]) for r in rows})
    offs = sorted({float(r["offset_s"]) for r in rows})
    fmax = max(grid["forces_n"])
    fig, axes = plt.subplots(len(CRITERIA), 1, figsize=(max(6, 0.28 * len(dirs) + 2),
                                                         1.6 + 1.5 * len(CRITERIA) *
                                                         max(1.0, 0.35 * len(offs))),
                             constrained_layout=True)
    image = None
    for ax, crit in zip(axes, CRITERIA):
        cells = {(float(r["direction_deg"]), float(r["offset_s"])): r
                 for r in rows if r["criterion"] == crit}
        z = [[value(cells[(d, o)]) if (d, o) in cells else float("nan") for d in dirs]
             for o in offs]
        image = ax.imshow(z, origin="lower", aspect="auto", vmin=0, vmax=fmax, cmap="viridis",
                          extent=(-0.5, len(dirs) - 0.5, -0.5, len(offs) - 0.5))
        for i, o in enumerate(offs):
            for j, d in enumerate(dirs):
                r = cells.get((d, o))
                if r is None:
                    continue
                if r["first_failing_force_n"] == "":
                    ax.plot(j, i, "+", color="white", ms=4)
                if r["non_monotone"] == "1":
                    ax.plot(j, i, "x", color="red", ms=4)
        step = max(1, len(dirs) // 12)
        ax.set_xticks(range(0, len(dirs), step))
        ax.set_xticklabels(["%g" % dirs[k] for k in range(0, len(dirs), step)], fontsize=7)
        ax.set_yticks(range(len(offs)))
        ax.set_yticklabels(["%g" % o for o in offs], fontsize=7)
        ax.set_title(TITLES[crit], fontsize=9)
        ax.set_ylabel("push start [s]", fontsize=8)
        ax.set_xlabel("push direction from +x [deg]", fontsize=8)
    cbar = fig.colorbar(image, ax=list(axes), shrink=0.8)
    cbar.set_label("largest force with every grid force up to it passing [N]")
    title = "%s, plant %s%s (+: none failed up to %g N; x: non-monotone)" % (
        cfg, plant, ", " + sets if sets else "", fmax)
    fig.suptitle(title, fontsize=10)
    name = "heatmap__%s__%s%s" % (safe(cfg), plant, "__" + safe(sets) if sets else "")
    return save(fig, out_dir, name)


def save(fig, out_dir, name):
    paths = []
    for ext in ("png", "pdf"):
        p = os.path.join(out_dir, "figures", name + "." + ext)
        fig.savefig(p, dpi=120, bbox_inches="tight")
        paths.append(p)
    plt.close(fig)
    return paths


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out_dir = sys.argv[1]
    grid, rows = load(out_dir)
    os.makedirs(os.path.join(out_dir, "figures"), exist_ok=True)
    written = []
    by_case = group(rows, lambda r: (r["plant"], set_label(grid, r)))
    for (plant, sets), case in sorted(by_case.items()):
        written += polar_figure(grid, case, plant, sets, out_dir)
        for cfg, cr in sorted(group(case, config_name).items()):
            written += heatmap_figure(grid, cr, cfg, plant, sets, out_dir)
    for p in written:
        print(p)


if __name__ == "__main__":
    main()
