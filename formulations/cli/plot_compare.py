#!/usr/bin/env python3
"""Figures of a `steplab compare` run, from its CSV logs.

    /usr/bin/python3 plot_compare.py RESULTS_DIR

Reads RESULTS_DIR/runs.json (written by `steplab compare`) and each run's
log.csv / footsteps.csv / summary.json; writes each figure into
RESULTS_DIR/figures/ as PNG and PDF (NAME.png, NAME.pdf):
  fig1_plane_<plant>            footsteps, ZMP/VRP and DCM in the plane, one
                                panel per controller and push (seed Fig. 1)
  fig2_dcm_eos                  the step adapter's DCM^eos over time (seed Fig. 2)
  fig3_timing_<push>            each step's duration, executed − nominal (seed Fig. 3)
  fig4_feasibility_<scen>       x_u and IS-MPC's feasibility region per tail,
                                relative to the region's centre
  capability_criteria           largest recoverable force per criterion,
                                controller and direction (capability/*/)
Every panel has axis labels with units, legends sit outside the data, and a
run that fell is marked (red title "FELL at t = ... s"; an x where it stopped).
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
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch, Polygon  # noqa: E402

FELL_COLOUR = "tab:red"


def save(fig, figdir, name):
    """NAME.png and NAME.pdf in figdir; returns both paths."""
    paths = []
    for ext in ("png", "pdf"):
        p = os.path.join(figdir, name + "." + ext)
        fig.savefig(p, dpi=130, bbox_inches="tight")
        paths.append(p)
    plt.close(fig)
    return paths


def fall_time(run, log):
    """The time the run stopped at when it fell [s], else None (the
    simulation stops at the first tick that falls: the log's last row)."""
    if run.get("summary", {}).get("fell") and log.get("t"):
        return log["t"][-1]
    return None


def mark_fall(ax, t_fall, x=None, y=None):
    """Marks a fallen run on a panel: a red x at (x, y), or a vertical red
    line at t_fall on a time axis."""
    if t_fall is None:
        return
    if x is not None:
        ax.plot([x], [y], marker="x", color=FELL_COLOUR, ms=9, mew=2.2, zorder=5)
    else:
        ax.axvline(t_fall, color=FELL_COLOUR, lw=1.2, ls="-", zorder=5)


def outside_legend(fig, handles, labels, ncol=None, bottom=0.0):
    """One legend for the figure, centred below the panels (off the data)."""
    fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, bottom),
               ncol=ncol or len(labels), fontsize=7, frameon=False)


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
    t_fall = fall_time(run, log)
    for r in steps:
        kind = plan_kind(r)
        poly = foot_polygon(float(r["x"]), float(r["y"]), float(r["theta"]), lx, ly)
        if kind.startswith("nom"):
            ax.add_patch(Polygon(poly, closed=True, fill=False, ls="--", ec="0.6", lw=0.8))
        elif t_fall is not None and float(r["t_impact"]) > t_fall:
            # The final plan's footsteps after the fall: never landed.
            ax.add_patch(Polygon(poly, closed=True, fill=False, ls=":", ec="tab:blue", lw=0.8))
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
    if t_fall is not None:
        verdict = "FELL at t = %.2f s" % t_fall
        mark_fall(ax, t_fall, log["dcm_x"][-1], log["dcm_y"][-1])
    else:
        verdict = "recovered" if summ.get("recovered") else "not settled"
    ax.set_title("%s, %s\n%s%s" % (label(run), run["scenario"], verdict,
                                    criteria_text(summ)), fontsize=8,
                 color=FELL_COLOUR if t_fall is not None else "k")
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.tick_params(labelsize=7)
    ax.set_xlabel("x [m]", fontsize=7)
    ax.set_ylabel("y [m]", fontsize=7)


def plane_legend():
    """Proxies for the plane panels' legend."""
    items = [
        (Patch(fill=False, ls="--", ec="0.6"), "nominal footstep"),
        (Patch(fc=(0.2, 0.4, 0.9, 0.12), ec="tab:blue"), "executed footstep"),
        (Patch(fill=False, ls=":", ec="tab:blue"), "planned, not landed (fell)"),
        (Line2D([], [], color="tab:orange", lw=0.8), "ZMP/VRP commanded"),
        (Line2D([], [], color="tab:green", lw=0.8, ls=":"), "ZMP applied"),
        (Line2D([], [], color="tab:red", lw=1.0), "DCM"),
        (Line2D([], [], color="k", lw=0.6), "CoM"),
        (Line2D([], [], color="m", lw=1.5, marker=">", ms=4), "push (direction)"),
        (Line2D([], [], color=FELL_COLOUR, ls="", marker="x", ms=7, mew=2),
         "fell: DCM where the run stopped"),
    ]
    return [h for h, _ in items], [l for _, l in items]


CRITERIA = ("capture", "vrp_feasible", "reachable", "recovered_strict")
SHORT = {"capture": "capture", "vrp_feasible": "VRP", "reachable": "reach",
         "recovered_strict": "strict"}


# The seed report's limits for the DCM controller (§4.3.1): where its commanded
# VRP left the support polygon, i.e. limits under vrp_feasible.
SEED_DCM_VRP_N = {"x": 95, "y": 70}


def criteria_text(summ):
    """' (capture yes, VRP no, ...)' from summary.json's criteria, or ''."""
    crit = summ.get("criteria")
    if not isinstance(crit, dict):
        return ""
    return " (%s)" % ", ".join("%s %s" % (SHORT[c], "yes" if crit[c] else "NO")
                               for c in CRITERIA if c in crit)


def direction_label(d):
    return {"x": "+x", "y": "+y", "270": "−y (270°)", "180": "−x (180°)"}.get(d, d + "°")


def capability_figure(root, entries, figdir):
    """Grouped bars: largest recoverable force per criterion (groups) and
    controller (bars), one panel per direction. Hatched: no force tried
    failed (the bar is a lower bound); '†': not monotone in the force."""
    caps = []
    for e in entries:
        p = os.path.join(root, e["dir"], "capability.json")
        if e.get("exit_code", 1) == 0 and os.path.exists(p):
            with open(p) as f:
                caps.append((e, json.load(f)))
    if not caps:
        return None
    directions = []
    for e, _ in caps:
        if e["direction"] not in directions:
            directions.append(e["direction"])
    names = []
    for e, _ in caps:
        n = label(e)
        if n not in names:
            names.append(n)
    criteria = [c for c in CRITERIA if any(c in j["criteria"] for _, j in caps)]
    fig, axes = plt.subplots(1, len(directions), figsize=(4.2 * len(directions), 3.6),
                             squeeze=False, sharey=True)
    width = 0.8 / max(1, len(names))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    seed_drawn = False
    for a, d in enumerate(directions):
        ax = axes[0][a]
        for k, n in enumerate(names):
            for i, c in enumerate(criteria):
                sel = [j for e, j in caps if e["direction"] == d and label(e) == n]
                if not sel or c not in sel[0]["criteria"]:
                    continue
                r = sel[0]["criteria"][c]
                v = r["max_recoverable_force_n"]
                x = i + (k - (len(names) - 1) / 2) * width
                h = 0 if v is None else v
                ax.bar(x, h, width, color=colors[k % len(colors)],
                       hatch="//" if not r["bracketed"] else None, edgecolor="k", lw=0.5,
                       label=n if i == 0 else None)
                text = ("≥%.0f" if not r["bracketed"] else "%.0f") % h if v is not None else "0 fails"
                if not r["monotone"]:
                    text += "†"
                ax.annotate(text, (x, h), ha="center", va="bottom", fontsize=6)
        seed = SEED_DCM_VRP_N.get(d)
        if seed and "dcm" in [e["controller"] for e, _ in caps] and "vrp_feasible" in criteria:
            x = criteria.index("vrp_feasible") + (names.index(label({"controller": "dcm"})) -
                                                  (len(names) - 1) / 2) * width
            ax.plot([x - width / 2, x + width / 2], [seed, seed], color="k", ls="--", lw=1.2,
                    label="seed report, DCM VRP limit" if not seed_drawn else None)
            ax.annotate("seed ≈%d" % seed, (x, seed), ha="center", va="bottom", fontsize=6)
            seed_drawn = True
        ax.set_xticks(range(len(criteria)))
        ax.set_xticklabels([SHORT[c] for c in criteria], fontsize=8)
        ax.set_xlabel("criterion")
        ax.set_ylabel("largest recoverable force [N]")
        ax.tick_params(labelleft=True)  # shared y, labelled on every panel
        ax.set_title("push along %s" % direction_label(d), fontsize=9)
        ax.grid(alpha=0.3, axis="y")
    # One legend for all panels, below them (off the data): the controllers and
    # the seed's limit if drawn.
    handles, labels = [], []
    for ax in axes[0]:
        for h, l in zip(*ax.get_legend_handles_labels()):
            if l not in labels:
                handles.append(h)
                labels.append(l)
    fig.suptitle("Largest push with every force tried up to it recovered "
                 "(hatched: none failed; †: not monotone)", fontsize=9)
    fig.tight_layout()
    outside_legend(fig, handles, labels)
    return save(fig, figdir, "capability_criteria")


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    root = sys.argv[1]
    with open(os.path.join(root, "runs.json")) as f:
        index = json.load(f)
    runs = index["runs"]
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
        fig.suptitle("Footsteps, ZMP/VRP and DCM (%s plant)" % plant)
        fig.tight_layout()
        outside_legend(fig, *plane_legend(), ncol=4)
        written += save(fig, figdir, "fig1_plane_%s" % plant)

    # Fig. 2: step adapter DCM^eos over time.
    sel = [r for r in ok if r["controller"] == "dcm" and r["plant"] == "ideal"
           and "push" in r["scenario"]]
    if sel:
        fig, axes = plt.subplots(len(sel), 2, figsize=(10, 2.6 * len(sel)), squeeze=False)
        any_fell = False
        for i, r in enumerate(sel):
            log, _ = read_csv(os.path.join(r["dir"], "log.csv"))
            t_fall = fall_time(r, log)
            any_fell = any_fell or t_fall is not None
            for j, axis in enumerate("xy"):
                ax = axes[i][j]
                key = "dcm_eos_" + axis
                if key in log:
                    ax.plot(log["t"], log[key], lw=1.0, color="tab:blue")
                push = [t for t, px, py in zip(log["t"], log["push_x"], log["push_y"])
                        if abs(px) + abs(py) > 0]
                if push:
                    ax.axvspan(push[0], push[-1], color="m", alpha=0.15)
                mark_fall(ax, t_fall)
                title = "%s, ideal plant: DCM^eos, %s" % (r["scenario"], axis)
                if t_fall is not None:
                    title += " (FELL at t = %.2f s)" % t_fall
                ax.set_title(title, fontsize=8, color=FELL_COLOUR if t_fall is not None else "k")
                ax.set_xlabel("t [s]", fontsize=7)
                ax.set_ylabel("DCM^eos %s [m]" % axis, fontsize=7)
                ax.grid(alpha=0.3)
                ax.tick_params(labelsize=7)
        fig.tight_layout()
        handles = [Line2D([], [], color="tab:blue", lw=1.0), Patch(fc="m", alpha=0.15)]
        labels = ["the adapter's DCM^eos (the plan's when not solved)", "push"]
        if any_fell:
            handles.append(Line2D([], [], color=FELL_COLOUR, lw=1.2))
            labels.append("fell (run stopped)")
        outside_legend(fig, handles, labels)
        written += save(fig, figdir, "fig2_dcm_eos")

    # Fig. 3: each step's duration change (not the cumulative shift of the
    # impacts): step j lasts from impact j-1 to impact j.
    for s in sorted({r["scenario"] for r in ok if "push" in r["scenario"]}):
        sel = [r for r in ok if r["scenario"] == s and r["plant"] == "physical"]
        if not sel:
            continue
        fig, ax = plt.subplots(figsize=(8, 3.4))
        width = 0.8 / max(1, len(sel))
        colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        handles, labels, all_idx = [], [], set()
        for k, r in enumerate(sel):
            _, steps = read_csv(os.path.join(r["dir"], "footsteps.csv"))
            log, _ = read_csv(os.path.join(r["dir"], "log.csv"))
            t_fall = fall_time(r, log)
            nom = {int(x["index"]): float(x["t_impact"]) for x in steps
                   if plan_kind(x).startswith("nom")}
            exe = {int(x["index"]): float(x["t_impact"]) for x in steps
                   if not plan_kind(x).startswith("nom")}
            # Steps that ended (landed) before the run stopped.
            t_end = t_fall if t_fall is not None else float("inf")
            idx = [j for j in sorted(set(nom) & set(exe))
                   if j - 1 in nom and j - 1 in exe and exe[j] <= t_end]
            change = [(exe[j] - exe[j - 1]) - (nom[j] - nom[j - 1]) for j in idx]
            all_idx.update(idx)
            name = label(r)
            if t_fall is not None:
                name += " (FELL at t = %.2f s: steps landed before)" % t_fall
            xs = [j + (k - (len(sel) - 1) / 2) * width for j in idx]
            colour = colors[k % len(colors)]
            bars = ax.bar(xs, change, width, color=colour, edgecolor="k", lw=0.3,
                          hatch="xx" if t_fall is not None else None)
            ax.plot(xs, change, ls="", marker="o", ms=2.5, color=colour)  # zeros show too
            handles.append(bars)
            labels.append(name)
        ax.axhline(0, color="k", lw=0.6)
        ax.set_xlabel("step j (from impact j−1 to impact j)")
        ax.set_ylabel("duration, executed − nominal [s]")
        ax.set_title("Step duration change per step, %s (physical plant)" % s, fontsize=9)
        ax.set_xticks(sorted(all_idx))
        ax.grid(alpha=0.3)
        fig.tight_layout()
        outside_legend(fig, handles, labels, ncol=2)
        written += save(fig, figdir, "fig3_timing_%s" % s)

    # Fig. 4: IS-MPC feasibility region and x_u, per tail.
    for s in sorted({r["scenario"] for r in ok}):
        sel = [r for r in ok if r["scenario"] == s and r["controller"] == "ismpc"
               and r["plant"] == "physical"]
        if not sel:
            continue
        fig, axes = plt.subplots(len(sel), 2, figsize=(10, 2.4 * len(sel)), squeeze=False)
        any_fell = False
        for i, r in enumerate(sel):
            log, _ = read_csv(os.path.join(r["dir"], "log.csv"))
            t_fall = fall_time(r, log)
            any_fell = any_fell or t_fall is not None
            for j, axis in enumerate("xy"):
                ax = axes[i][j]
                lo, hi, xu = "xu_min_" + axis, "xu_max_" + axis, "xu_" + axis
                if lo in log and hi in log:
                    # Relative to the region's centre: the band is ± its
                    # half-width and x_u's distance to either edge reads
                    # directly (the absolute values drift with the walk).
                    c = [(a + b) / 2 for a, b in zip(log[lo], log[hi])]
                    ax.fill_between(log["t"], [a - m for a, m in zip(log[lo], c)],
                                    [b - m for b, m in zip(log[hi], c)],
                                    color="tab:green", alpha=0.25, lw=0)
                    if xu in log:
                        ax.plot(log["t"], [u - m for u, m in zip(log[xu], c)],
                                color="tab:blue", lw=1.0)
                ax.axhline(0, color="0.5", lw=0.5)
                mark_fall(ax, t_fall)
                title = "%s, %s tail, %s" % (s, r.get("tail"), axis)
                if t_fall is not None:
                    title += " (FELL at t = %.2f s)" % t_fall
                ax.set_title(title, fontsize=8, color=FELL_COLOUR if t_fall is not None else "k")
                ax.set_xlabel("t [s]", fontsize=7)
                ax.set_ylabel("%s − region centre [m]" % axis, fontsize=7)
                ax.grid(alpha=0.3)
                ax.tick_params(labelsize=7)
        fig.suptitle("IS-MPC: x_u and the feasibility region relative to the region's centre "
                     "(physical plant)", fontsize=9)
        fig.tight_layout()
        handles = [Patch(fc="tab:green", alpha=0.25), Line2D([], [], color="tab:blue", lw=1.0)]
        labels = ["feasibility region", "x_u (DCM of the LIP)"]
        if any_fell:
            handles.append(Line2D([], [], color=FELL_COLOUR, lw=1.2))
            labels.append("fell (run stopped)")
        outside_legend(fig, handles, labels)
        written += save(fig, figdir, "fig4_feasibility_%s" % s)

    written += capability_figure(root, index.get("capability", []), figdir) or []

    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
