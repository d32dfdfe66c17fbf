#!/usr/bin/env python3
"""Stick-figure animation and key-frame strip of a multibody steplab run.

Reads a run directory written by `steplab simulate --plant mujoco --out DIR`:
  log.csv         one row per control tick (docs/file-formats.md)
  skeleton.csv    the same ticks: t, then P_x, P_y, P_z [m, world, z up] per
                  body point P (docs/visualization.md)
  footsteps.csv   the nominal and executed footstep plans
  summary.json    plant, controller, scenario, verdict
and writes, into --out (default DIR/figures):
  robot.gif       the animation: side view (x-z) and top view (x-y); torso
                  head-pelvis, legs hip-knee-ankle (left blue, right red),
                  the soles, the CoM with its ground projection, the measured
                  centre of pressure, the footsteps (nominal dashed grey,
                  executed blue), the push as an arrow into the CoM while it
                  acts (length proportional to the force; the scale is in the
                  legend); time and support phase in the title
  keyframes.png   side views at key instants, left to right, each labelled
  keyframes.pdf   with t [s]: the start, each push's onset and end, each
                  touch-down after the first push onset (a change of the
                  support letter of log.csv away from L or R), and the end,
                  at most --max-frames in all; or the instants of --at
Prints one line per output with what it holds, then "wrote PATH" per file.

Bad input (a missing directory, file or column, an empty log, a value that
is not a number, a malformed option) is one line on stderr naming the file
and column (or the option) and exits 2 with no output written. Outputs are
written to temporary names and renamed into place at the end.

Usage: /usr/bin/python3 plot_robot.py RUN_DIR [--out DIR] [--fps N]
       [--stride K] [--only gif|keyframes] [--at T1,T2,...] [--max-frames N]
       [--foot-size LENGTH,WIDTH] [--push-scale M_PER_N]
Needs matplotlib and Pillow (Debian: python3-matplotlib, python3-pil).
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.animation import PillowWriter  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import FancyArrowPatch, Patch, Polygon  # noqa: E402

PROG = "plot_robot.py"

# Body points every skeleton.csv must hold; sole points are optional.
REQUIRED_POINTS = ("com", "head", "pelvis", "l_hip", "l_knee", "l_ankle",
                   "r_hip", "r_knee", "r_ankle")
LEG_COLOUR = {"l": "tab:blue", "r": "tab:red"}
PUSH_COLOUR = "m"
COP_COLOUR = "tab:green"
COM_COLOUR = "k"
NOMINAL_STYLE = dict(fill=False, ls="--", ec="0.55", lw=0.8)
EXECUTED_STYLE = dict(fill=False, ls="-", ec="tab:blue", lw=1.0)
# Columns of log.csv this script reads; log.csv's other columns are ignored.
LOG_NUMERIC = ("t", "com_x", "com_y", "zmp_x", "zmp_y", "push_x", "push_y")
LOG_FINITE = ("t", "push_x", "push_y")
SUPPORT_LETTERS = ("L", "R", "D")
T_MATCH_TOL_S = 1e-6  # skeleton.csv's t against log.csv's t


class InputError(Exception):
    """Bad input: the message names the file (or option) and the column."""


# ---------------------------------------------------------------- reading


def read_csv_columns(path, numeric=(), text=None, finite=(), allow_empty=False):
    """Reads the named columns of a CSV file with a header.

    numeric: columns whose every value must parse as a float ('nan' is
    accepted: "not applicable" in steplab's files); finite: of those, the
    ones that must be finite; text: {column: allowed values}. Returns
    (header, {column: list}, rows). Raises InputError naming the file, the
    line and the column."""
    text = text or {}
    if not os.path.isfile(path):
        raise InputError("%s: file missing" % path)
    try:
        with open(path, newline="") as f:
            lines = list(csv.reader(f))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise InputError("%s: cannot be read (%s)" % (path, e))
    if not lines or not any(h.strip() for h in lines[0]):
        raise InputError("%s: empty (no header line)" % path)
    header = [h.strip() for h in lines[0]]
    body = [r for r in lines[1:] if r]
    for c in list(numeric) + list(text):
        if c not in header:
            raise InputError("%s: column '%s' missing" % (path, c))
    if not body and not allow_empty:
        raise InputError("%s: no data rows (column '%s' is empty)" % (path, header[0]))
    cols = {c: [] for c in list(numeric) + list(text)}
    index = {c: header.index(c) for c in cols}
    for n, row in enumerate(body):
        line = n + 2
        if len(row) != len(header):
            raise InputError("%s: line %d has %d fields, the header %d (column '%s')"
                             % (path, line, len(row), len(header),
                                header[min(len(row), len(header) - 1)]))
        for c in numeric:
            s = row[index[c]].strip()
            try:
                v = float(s)
            except ValueError:
                raise InputError("%s: line %d, column '%s': '%s' is not a number"
                                 % (path, line, c, s))
            if c in finite and not math.isfinite(v):
                raise InputError("%s: line %d, column '%s': %s, expected a finite number"
                                 % (path, line, c, s))
            cols[c].append(v)
        for c, allowed in text.items():
            s = row[index[c]].strip()
            if s not in allowed:
                raise InputError("%s: line %d, column '%s': '%s', expected one of %s"
                                 % (path, line, c, s, "/".join(allowed)))
            cols[c].append(s)
    return header, cols, len(body)


def check_increasing(path, t):
    for i in range(1, len(t)):
        if not t[i] > t[i - 1]:
            raise InputError("%s: line %d, column 't': %g after %g, expected increasing times"
                             % (path, i + 2, t[i], t[i - 1]))


def check_run_dir(run_dir):
    if not os.path.isdir(run_dir):
        raise InputError("%s: run directory missing (or not a directory)" % run_dir)


def read_log(run_dir, numeric=LOG_NUMERIC, finite=LOG_FINITE):
    """log.csv's columns: numeric ones as floats, 'support' as L/R/D."""
    path = os.path.join(run_dir, "log.csv")
    _, cols, _ = read_csv_columns(path, numeric, {"support": SUPPORT_LETTERS}, finite)
    check_increasing(path, cols["t"])
    return cols


def read_footsteps(run_dir):
    """footsteps.csv as a list of dicts (foot, x, y, theta, t_impact, plan)."""
    path = os.path.join(run_dir, "footsteps.csv")
    _, cols, n = read_csv_columns(
        path, ("x", "y", "theta", "t_impact"),
        {"foot": ("L", "R"), "plan": ("nominal", "executed")},
        finite=("x", "y", "theta"), allow_empty=True)
    return [{k: cols[k][i] for k in cols} for i in range(n)]


def read_summary(run_dir):
    """summary.json as a dict; 'plant' must be a string."""
    path = os.path.join(run_dir, "summary.json")
    if not os.path.isfile(path):
        raise InputError("%s: file missing" % path)
    try:
        with open(path) as f:
            summary = json.load(f)
    except (OSError, UnicodeDecodeError, ValueError) as e:
        raise InputError("%s: not valid JSON (%s)" % (path, str(e).splitlines()[0]))
    if not isinstance(summary, dict):
        raise InputError("%s: expected a JSON object" % path)
    if not isinstance(summary.get("plant"), str):
        raise InputError("%s: key 'plant' missing or not a string" % path)
    return summary


def read_skeleton(run_dir, log_t, plant):
    """skeleton.csv as {point: (xs, ys, zs)}, checked against log.csv's ticks."""
    path = os.path.join(run_dir, "skeleton.csv")
    if not os.path.isfile(path):
        raise InputError("%s: file missing (multibody runs write it; summary.json: plant '%s')"
                         % (path, plant))
    with open(path, newline="") as f:
        try:
            header = [h.strip() for h in next(csv.reader(f))]
        except StopIteration:
            raise InputError("%s: empty (no header line)" % path)
        except (UnicodeDecodeError, csv.Error) as e:
            raise InputError("%s: cannot be read (%s)" % (path, e))
    if not header or header[0] != "t":
        raise InputError("%s: column 't' missing (expected as the first column)" % path)
    points = []
    for c in header[1:]:
        name, _, axis = c.rpartition("_")
        if not name or axis not in ("x", "y", "z"):
            raise InputError("%s: column '%s': expected POINT_x, POINT_y or POINT_z" % (path, c))
        if name not in points:
            points.append(name)
    for p in REQUIRED_POINTS:
        if p not in points:
            raise InputError("%s: column '%s_x' missing (point '%s' is required)" % (path, p, p))
    for p in points:
        for a in "xyz":
            if "%s_%s" % (p, a) not in header:
                raise InputError("%s: column '%s_%s' missing" % (path, p, a))
    numeric = ["t"] + ["%s_%s" % (p, a) for p in points for a in "xyz"]
    _, cols, n = read_csv_columns(path, numeric, finite=("t",))
    if n != len(log_t):
        raise InputError("%s: column 't': %d rows, log.csv has %d (expected the same ticks)"
                         % (path, n, len(log_t)))
    for i, (a, b) in enumerate(zip(cols["t"], log_t)):
        if abs(a - b) > T_MATCH_TOL_S:
            raise InputError("%s: line %d, column 't': %.10g, log.csv has %.10g"
                             % (path, i + 2, a, b))
    return {p: tuple(cols["%s_%s" % (p, a)] for a in "xyz") for p in points}


def sole_points(skeleton, side):
    """The names side_sole_0, side_sole_1, ... present, in order."""
    names = []
    while "%s_sole_%d" % (side, len(names)) in skeleton:
        names.append("%s_sole_%d" % (side, len(names)))
    return names


# ---------------------------------------------------------------- geometry


def push_intervals(t, px, py):
    """[(first, last)] tick indices of each run of non-zero push."""
    out, start = [], None
    for i in range(len(t)):
        on = px[i] != 0.0 or py[i] != 0.0
        if on and start is None:
            start = i
        if not on and start is not None:
            out.append((start, i - 1))
            start = None
    if start is not None:
        out.append((start, len(t) - 1))
    return out


def foot_rectangle(x, y, yaw, length, width):
    c, s = math.cos(yaw), math.sin(yaw)
    return [(x + c * dx - s * dy, y + s * dx + c * dy)
            for dx, dy in ((length / 2, width / 2), (-length / 2, width / 2),
                           (-length / 2, -width / 2), (length / 2, -width / 2))]


def foot_size_from_soles(skeleton):
    """(length, width) [m] of the left sole at the first tick when it has four
    corners, else None."""
    names = sole_points(skeleton, "l")
    if len(names) != 4:
        return None
    pts = [tuple(skeleton[n][a][0] for a in range(3)) for n in names]
    edges = [math.dist(pts[k], pts[(k + 1) % 4]) for k in range(4)]
    if not all(math.isfinite(e) and e > 0 for e in edges):
        return None
    a, b = (edges[0] + edges[2]) / 2, (edges[1] + edges[3]) / 2
    return max(a, b), min(a, b)


def nice_push_scale(max_force_n, length_m):
    """m/N so that max_force_n is drawn at most length_m long, with the
    legend's round force (1, 2 or 5 x 10^k N) drawn 0.1 m long."""
    if max_force_n <= 0:
        return None
    raw = max_force_n * 0.1 / length_m  # N per 0.1 m
    k = 10 ** math.floor(math.log10(raw))
    step = next(m * k for m in (1, 2, 2.5, 5, 10) if m * k >= raw)
    return 0.1 / step


def finite(values):
    return [v for v in values if math.isfinite(v)]


# ---------------------------------------------------------------- the figure


class Run:
    """Everything read from a run directory."""

    def __init__(self, run_dir):
        check_run_dir(run_dir)
        self.dir = run_dir
        self.summary = read_summary(run_dir)
        self.log = read_log(run_dir)
        self.skeleton = read_skeleton(run_dir, self.log["t"], self.summary["plant"])
        self.steps = read_footsteps(run_dir)
        self.t = self.log["t"]
        self.n = len(self.t)
        self.pushes = push_intervals(self.t, self.log["push_x"], self.log["push_y"])

    def describe(self):
        s = self.summary
        scen = s.get("scenario", {})
        name = scen.get("name") if isinstance(scen, dict) else None
        parts = [p for p in (name, s.get("controller"), "plant " + s["plant"]) if p]
        return ", ".join(str(p) for p in parts)

    def point(self, name, i):
        return tuple(self.skeleton[name][a][i] for a in range(3))


class StickFigure:
    """The artists of one view of the robot, updated per tick.

    view: 'side' (x-z) or 'top' (x-y)."""

    def __init__(self, ax, run, view, push_scale, foot_size, lw=2.0):
        self.ax, self.run, self.view = ax, run, view
        self.push_scale = push_scale
        self.k = 2 if view == "side" else 1  # the vertical axis's coordinate
        draw_footsteps(ax, run.steps, view, foot_size)
        if view == "side":
            ax.axhline(0.0, color="0.3", lw=0.8, zorder=0)
        self.torso, = ax.plot([], [], color="0.15", lw=lw * 1.6, solid_capstyle="round")
        self.head, = ax.plot([], [], "o", color="0.15", ms=7 if lw > 1.5 else 5)
        self.hips, = ax.plot([], [], color="0.15", lw=lw)
        self.legs, self.ankle_links, self.soles = {}, {}, {}
        for side in "lr":
            c = LEG_COLOUR[side]
            self.legs[side], = ax.plot([], [], color=c, lw=lw, marker="o", ms=2.5)
            self.ankle_links[side], = ax.plot([], [], color=c, lw=lw * 0.6)
            if len(sole_points(run.skeleton, side)) >= 2:
                self.soles[side] = Polygon([[0, 0]], closed=True, fc=c, ec=c, alpha=0.45,
                                           lw=1.2)
                ax.add_patch(self.soles[side])
        self.com, = ax.plot([], [], "o", color=COM_COLOUR, ms=6, mfc="orange", zorder=6)
        self.com_drop, = ax.plot([], [], color="orange", lw=0.8, ls="--")
        self.com_ground, = ax.plot([], [], "x", color="orange", ms=6, mew=1.5)
        self.cop, = ax.plot([], [], "^", color=COP_COLOUR, ms=5, zorder=5)
        self.arrow = FancyArrowPatch((0, 0), (0, 0), arrowstyle="-|>", mutation_scale=12,
                                     color=PUSH_COLOUR, lw=1.8, zorder=7)
        self.arrow.set_visible(False)
        ax.add_patch(self.arrow)

    def xy(self, name, i):
        p = self.run.point(name, i)
        return p[0], p[self.k]

    def update(self, i):
        r = self.run
        chain = lambda names: tuple(zip(*[self.xy(n, i) for n in names]))  # noqa: E731
        self.torso.set_data(*chain(("head", "pelvis")))
        self.head.set_data(*chain(("head",)))
        self.hips.set_data(*chain(("l_hip", "pelvis", "r_hip")))
        for side in "lr":
            self.legs[side].set_data(*chain(["%s_%s" % (side, j)
                                            for j in ("hip", "knee", "ankle")]))
            soles = sole_points(r.skeleton, side)
            if soles:
                cx = sum(self.xy(n, i)[0] for n in soles) / len(soles)
                cy = sum(self.xy(n, i)[1] for n in soles) / len(soles)
                ax_, ay_ = self.xy("%s_ankle" % side, i)
                self.ankle_links[side].set_data([ax_, cx], [ay_, cy])
            if side in self.soles:
                self.soles[side].set_xy([self.xy(n, i) for n in soles])
        cx, cy = self.xy("com", i)
        self.com.set_data([cx], [cy])
        if self.view == "side":
            self.com_drop.set_data([cx, cx], [0.0, cy])
            self.com_ground.set_data([cx], [0.0])
            self.cop.set_data([r.log["zmp_x"][i]], [0.0])
            fx, fv = r.log["push_x"][i], 0.0
        else:
            self.cop.set_data([r.log["zmp_x"][i]], [r.log["zmp_y"][i]])
            fx, fv = r.log["push_x"][i], r.log["push_y"][i]
        # The side view shows the push's x component (none for a purely
        # lateral push: the top view shows it).
        on = self.push_scale is not None and (fx != 0.0 or fv != 0.0)
        self.arrow.set_visible(on)
        if on:
            s = self.push_scale
            self.arrow.set_positions((cx - s * fx, cy - s * fv), (cx, cy))

    def centre_x(self, i):
        return self.xy("com", i)[0]


def draw_footsteps(ax, steps, view, foot_size):
    """The nominal and executed footsteps: outlined rectangles of foot_size
    (top view) or ground segments (side view); markers without a size."""
    for s in steps:
        style = NOMINAL_STYLE if s["plan"] == "nominal" else EXECUTED_STYLE
        if foot_size is None:
            ax.plot([s["x"]], [s["y"] if view == "top" else 0.0],
                    marker="s" if s["foot"] == "L" else "D", ms=4, mfc="none",
                    mec=style["ec"], ls="", zorder=1)
            continue
        length, width = foot_size
        if view == "top":
            ax.add_patch(Polygon(foot_rectangle(s["x"], s["y"], s["theta"], length, width),
                                 closed=True, zorder=1, **style))
        else:
            half = abs(math.cos(s["theta"])) * length / 2 + abs(math.sin(s["theta"])) * width / 2
            z = -0.01 if s["plan"] == "nominal" else -0.022
            ax.plot([s["x"] - half, s["x"] + half], [z, z], color=style["ec"],
                    ls=style["ls"], lw=1.3, zorder=1)


def legend_items(push_scale, foot_size):
    items = [
        (Line2D([], [], color="0.15", lw=3), "torso (head-pelvis)"),
        (Line2D([], [], color=LEG_COLOUR["l"], lw=2), "left leg, sole"),
        (Line2D([], [], color=LEG_COLOUR["r"], lw=2), "right leg, sole"),
        (Line2D([], [], marker="o", color=COM_COLOUR, mfc="orange", ls=""), "CoM"),
        (Line2D([], [], marker="x", color="orange", ls="--"), "CoM ground projection"),
        (Line2D([], [], marker="^", color=COP_COLOUR, ls=""), "measured CoP (log zmp)"),
    ]
    if foot_size:
        items += [(Patch(**NOMINAL_STYLE), "nominal footstep"),
                  (Patch(**EXECUTED_STYLE), "executed footstep")]
    else:
        items += [(Line2D([], [], marker="s", mfc="none", mec="0.55", ls=""),
                   "nominal footstep (L square, R diamond)"),
                  (Line2D([], [], marker="s", mfc="none", mec="tab:blue", ls=""),
                   "executed footstep")]
    if push_scale is not None:
        items.append((Line2D([], [], color=PUSH_COLOUR, lw=1.8, marker=">", ms=4),
                      "push: 0.1 m = %g N" % (0.1 / push_scale)))
    return [h for h, _ in items], [l for _, l in items]


def view_limits(run, foot_size):
    """Fixed limits: (x_lo, x_hi), (y_lo, y_hi), (z_lo, z_hi) [m]."""
    xs, ys, zs = [], [], [0.0]
    for p in run.skeleton.values():
        xs += finite(p[0])
        ys += finite(p[1])
        zs += finite(p[2])
    pad = max(foot_size) / 2 if foot_size else 0.05
    xs += [s["x"] + d for s in run.steps for d in (-pad, pad)]
    ys += [s["y"] + d for s in run.steps for d in (-pad, pad)]
    if not xs:
        raise InputError("%s: no finite body point (columns 'com_x' ...)"
                         % os.path.join(run.dir, "skeleton.csv"))
    m = 0.08
    return ((min(xs) - m, max(xs) + m), (min(ys) - m, max(ys) + m),
            (min(min(zs), 0.0) - 0.04, max(zs) + m))


def support_word(letter):
    return {"L": "single support, left foot", "R": "single support, right foot",
            "D": "double support"}[letter]


# ---------------------------------------------------------------- outputs


class Outputs:
    """Files written under temporary names, renamed into place by commit()."""

    def __init__(self, out_dir):
        self.out_dir = out_dir
        self.made_dir = False
        self.pending = []  # (temporary, final)

    def temp(self, name):
        if not self.made_dir and not os.path.isdir(self.out_dir):
            os.makedirs(self.out_dir)
            self.made_dir = True
        stem, ext = os.path.splitext(name)
        tmp = os.path.join(self.out_dir, ".%s.tmp-%d%s" % (stem, os.getpid(), ext))
        self.pending.append((tmp, os.path.join(self.out_dir, name)))
        return tmp

    def commit(self):
        for tmp, final in self.pending:
            os.replace(tmp, final)
        done = [final for _, final in self.pending]
        self.pending = []
        return done

    def abandon(self):
        for tmp, _ in self.pending:
            if os.path.exists(tmp):
                os.remove(tmp)
        if self.made_dir:
            try:
                os.rmdir(self.out_dir)
            except OSError:
                pass


def write_gif(run, path, fps, stride, push_scale, foot_size):
    """The animation; returns its frame count. The top view shows the whole
    walk; the side view a window that follows the CoM when the walk is
    longer than it. Both at the same scale [in/m]."""
    (x0, x1), (y0, y1), (z0, z1) = view_limits(run, foot_size)
    window = max(1.0, 0.8 * z1)  # side view width [m]
    follow = x1 - x0 > window
    side_w = window if follow else x1 - x0
    scale = min(3.2, 8.5 / (side_w + x1 - x0))  # in/m
    fig = plt.figure(figsize=(scale * (side_w + x1 - x0) + 1.6,
                              scale * max(z1 - z0, y1 - y0) + 1.9))
    grid = fig.add_gridspec(1, 2, width_ratios=[side_w, x1 - x0], left=0.07, right=0.98,
                            top=1 - 0.85 / fig.get_figheight(),
                            bottom=1.05 / fig.get_figheight(), wspace=0.2)
    side, top = fig.add_subplot(grid[0]), fig.add_subplot(grid[1])
    views = [StickFigure(side, run, "side", push_scale, foot_size),
             StickFigure(top, run, "top", push_scale, foot_size)]
    side.set_xlim(x0, x0 + side_w)
    side.set_ylim(z0, z1)
    top.set_xlim(x0, x1)
    top.set_ylim(y0, y1)
    for ax, name, v in ((side, "side view", "z [m]"), (top, "top view", "y [m]")):
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel("x [m]")
        ax.set_ylabel(v)
        ax.set_title(name, fontsize=9)
        ax.grid(alpha=0.3)
    fig.legend(*legend_items(push_scale, foot_size), loc="lower center", ncol=5,
               fontsize=7, frameon=False)
    title = fig.suptitle("", fontsize=10)
    frames = list(range(0, run.n, stride))
    writer = PillowWriter(fps=fps)
    with writer.saving(fig, path, dpi=80):
        for i in frames:
            for v in views:
                v.update(i)
            if follow:
                lo = min(max(views[0].centre_x(i) - side_w / 2, x0), x1 - side_w)
                side.set_xlim(lo, lo + side_w)
            force = math.hypot(run.log["push_x"][i], run.log["push_y"][i])
            title.set_text("t = %.2f s   %s%s\n%s" % (
                run.t[i], support_word(run.log["support"][i]),
                "   PUSH %.0f N" % force if force else "", run.describe()))
            writer.grab_frame()
    plt.close(fig)
    return len(frames)


def key_frames(run, at, max_frames):
    """[(tick, label)] in time order."""
    t, support = run.t, run.log["support"]
    if at:
        return [(min(range(run.n), key=lambda i: abs(t[i] - a)), "") for a in at]
    fell = bool(run.summary.get("fell"))
    must = {0: "start", run.n - 1: "end (fell)" if fell else "end"}
    for first, last in run.pushes:
        must.setdefault(first, "push onset")
        must.setdefault(min(last + 1, run.n - 1), "push end")
    after = run.pushes[0][0] if run.pushes else 0
    touch = []
    for i in range(max(after, 1), run.n):
        if support[i - 1] in ("L", "R") and support[i] != support[i - 1]:
            # Standing on L means the right foot swung: it touched down.
            touch.append((i, "touch-down %s" % ("R" if support[i - 1] == "L" else "L")))
    chosen = dict(must)
    for i, label in touch:
        if len(chosen) >= max_frames:
            break
        chosen.setdefault(i, label)
    ordered = sorted(chosen.items())
    if len(ordered) > max_frames:  # more pushes than frames: keep start and end
        inner = ordered[1:-1][:max_frames - 2]
        ordered = [ordered[0]] + inner + [ordered[-1]]
    return ordered


def write_keyframes(run, paths, frames, push_scale, foot_size):
    (x0, x1), _, (z0, z1) = view_limits(run, foot_size)
    width = max(0.6, 0.6 * z1)  # each panel's x span [m], the same for all
    k = len(frames)
    panel_in = 1.6
    fig, axes = plt.subplots(1, k, figsize=(panel_in * k + 0.8,
                                            panel_in * (z1 - z0) / width + 2.2),
                             sharey=True, squeeze=False)
    for ax, (i, label) in zip(axes[0], frames):
        v = StickFigure(ax, run, "side", push_scale, foot_size, lw=1.6)
        v.update(i)
        c = v.centre_x(i)
        ax.set_xlim(c - width / 2, c + width / 2)
        ax.set_ylim(z0, z1)
        ax.set_aspect("equal", adjustable="box")
        ax.set_title("t = %.2f s\n%s" % (run.t[i], label or support_word(
            run.log["support"][i])), fontsize=8)
        ax.tick_params(labelsize=6)
        ax.set_xlabel("x [m]", fontsize=7)
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("z [m]", fontsize=7)
    fig.suptitle("Key frames (side view): %s" % run.describe(), fontsize=9)
    fig.legend(*legend_items(push_scale, foot_size), loc="lower center",
               ncol=min(5, max(3, k)), fontsize=6, frameon=False)
    h = fig.get_figheight()
    fig.subplots_adjust(left=0.6 / fig.get_figwidth(), right=0.99, top=1 - 0.85 / h,
                        bottom=1.05 / h, wspace=0.08)
    for p, fmt in zip(paths, ("png", "pdf")):
        fig.savefig(p, format=fmt, dpi=130)
    plt.close(fig)


# ---------------------------------------------------------------- command line


class Parser(argparse.ArgumentParser):
    """argparse with a one-line error and exit status 2."""

    def error(self, message):
        print("%s: error: %s" % (self.prog, message), file=sys.stderr)
        sys.exit(2)


def parse_list(flag, text, count=None):
    try:
        vals = [float(v) for v in text.split(",")]
    except ValueError:
        raise InputError("%s: '%s' is not a comma-separated list of numbers" % (flag, text))
    if count is not None and len(vals) != count:
        raise InputError("%s: '%s', expected %d numbers" % (flag, text, count))
    if not all(math.isfinite(v) for v in vals):
        raise InputError("%s: '%s', expected finite numbers" % (flag, text))
    return vals


def build_parser():
    p = Parser(prog=PROG, description=__doc__.split("\nUsage:")[0],
               epilog="Units: positions in m, times in s, forces in N. See "
                      "docs/visualization.md.",
               formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run_dir", metavar="RUN_DIR",
                   help="a run directory of `steplab simulate --plant mujoco`")
    p.add_argument("--out", metavar="DIR",
                   help="where robot.gif, keyframes.png and keyframes.pdf go "
                        "(default RUN_DIR/figures; created if missing)")
    p.add_argument("--fps", type=int, default=20,
                   help="GIF frames per second, 1..100 (default 20)")
    p.add_argument("--stride", type=int,
                   help="draw every K-th control tick, K >= 1 (default: real time at "
                        "--fps, K = round(1 / (fps * tick period)))")
    p.add_argument("--only", choices=("gif", "keyframes"),
                   help="write only the animation or only the key-frame strip")
    p.add_argument("--at", metavar="T1,T2,...",
                   help="key-frame instants [s] within the run (nearest tick) instead "
                        "of the default events")
    p.add_argument("--max-frames", type=int, default=8,
                   help="most key frames of the default events, 2..30 (default 8)")
    p.add_argument("--foot-size", metavar="LENGTH,WIDTH",
                   help="foot rectangle [m] for the footsteps (default: from the sole "
                        "corners of skeleton.csv; markers when there are none)")
    p.add_argument("--push-scale", type=float, metavar="M_PER_N",
                   help="push arrow length per force [m/N] (default: the largest push "
                        "drawn at most 0.25 m, rounded to a legend-friendly scale)")
    return p


def check_options(args, run):
    if not 1 <= args.fps <= 100:
        raise InputError("--fps: %d, expected 1..100" % args.fps)
    if args.stride is not None and args.stride < 1:
        raise InputError("--stride: %d, expected >= 1" % args.stride)
    if not 2 <= args.max_frames <= 30:
        raise InputError("--max-frames: %d, expected 2..30" % args.max_frames)
    if args.push_scale is not None and not (math.isfinite(args.push_scale) and
                                            args.push_scale > 0):
        raise InputError("--push-scale: %g, expected a positive number [m/N]"
                         % args.push_scale)
    if args.at is not None:
        at = parse_list("--at", args.at)
        for a in at:
            if not run.t[0] <= a <= run.t[-1]:
                raise InputError("--at: %g s is outside the run [%g, %g] s"
                                 % (a, run.t[0], run.t[-1]))
        if len(at) > 30:
            raise InputError("--at: %d instants, expected at most 30" % len(at))
        args.at = at
    if args.foot_size is not None:
        size = parse_list("--foot-size", args.foot_size, 2)
        if not all(v > 0 for v in size):
            raise InputError("--foot-size: '%s', expected two positive lengths [m]"
                             % args.foot_size)
        args.foot_size = tuple(size)
    out = args.out or os.path.join(args.run_dir, "figures")
    if os.path.exists(out) and not os.path.isdir(out):
        raise InputError("--out: '%s' exists and is not a directory" % out)
    args.out = out


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        run = Run(args.run_dir)
        check_options(args, run)
    except InputError as e:
        print("%s: error: %s" % (PROG, e), file=sys.stderr)
        return 2
    period = (run.t[-1] - run.t[0]) / (run.n - 1) if run.n > 1 else 0.01
    stride = args.stride or max(1, round(1.0 / (args.fps * period)))
    foot_size = args.foot_size or foot_size_from_soles(run.skeleton)
    max_push = max([math.hypot(a, b) for a, b in zip(run.log["push_x"], run.log["push_y"])])
    push_scale = args.push_scale or nice_push_scale(max_push, 0.25)
    outputs = Outputs(args.out)
    lines = []
    try:
        if args.only != "keyframes":
            frames = write_gif(run, outputs.temp("robot.gif"), args.fps, stride, push_scale,
                               foot_size)
            lines.append("robot.gif: %d frames (stride %d ticks, %d fps)"
                         % (frames, stride, args.fps))
        if args.only != "gif":
            keys = key_frames(run, args.at, args.max_frames)
            write_keyframes(run, [outputs.temp("keyframes.png"), outputs.temp("keyframes.pdf")],
                            keys, push_scale, foot_size)
            lines.append("keyframes.png: %d key frames at t = %s s"
                         % (len(keys), ", ".join("%.2f" % run.t[i] for i, _ in keys)))
        written = outputs.commit()
    except BaseException:
        outputs.abandon()
        raise
    for line in lines:
        print(line)
    for p in written:
        print("wrote %s" % p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
