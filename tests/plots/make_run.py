#!/usr/bin/env python3
"""A synthetic run directory for testing the figure scripts (not a robot run).

    /usr/bin/python3 make_run.py --out DIR [--plant mujoco|ideal|physical]
        [--steps N] [--push-x N] [--push-y N] [--sway FRACTION] [--fall-at T]

Writes DIR/log.csv, footsteps.csv, summary.json and, for --plant mujoco,
skeleton.csv, in the layouts of docs/file-formats.md and
docs/visualization.md. The walk is kinematic, HRP-4-sized (seed preset:
CoM height 0.75 m, steps of 0.174 m every 0.58 s, 40 % double support,
feet 0.2 m apart, soles 0.16 x 0.08 m), with rigid legs of constant segment
lengths: the stance foot stays on the ground, the swing foot moves on a
sine arc, the knees bend forward (two-link inverse kinematics), the CoM is a
smooth curve through the midpoints of the feet at each impact and sways
towards the stance foot. The logged ZMP is the LIP's, c - (c'' - F/m)/eta^2,
of that curve; the push (the middle step's single support, 0.1 s) lengthens
the step after it by 0.05 m in the executed plan. The data is deterministic.
"""
import argparse
import json
import math
import os

import numpy as np

PERIOD_S = 0.01
GRAVITY = 9.81
COM_HEIGHT_M = 0.75
MASS_KG = 39.0
STEP_LENGTH_M = 0.174
STEP_DURATION_S = 0.58
DS_FRACTION = 0.2          # of a step on either side of an impact
FOOT_Y_M = 0.1             # feet at +-0.1 m (ell = 0.2 m)
SOLE_LENGTH_M, SOLE_WIDTH_M = 0.16, 0.08
ANKLE_HEIGHT_M = 0.08
THIGH_M = SHANK_M = 0.32
HIP_Y_M, HIP_DROP_M = 0.08, 0.06   # hips from the pelvis
PELVIS_BELOW_COM_M = 0.05
HEAD_ABOVE_PELVIS_M = 0.70
SWING_HEIGHT_M = 0.05
T_WALK_S = 0.5             # standing before the first step
T_END_STAND_S = 0.8        # standing after the last impact
PUSH_DURATION_S = 0.1
PUSH_STEP_CHANGE_M = 0.05

POINTS = ("com", "head", "pelvis", "l_hip", "l_knee", "l_ankle", "l_sole_0", "l_sole_1",
          "l_sole_2", "l_sole_3", "r_hip", "r_knee", "r_ankle", "r_sole_0", "r_sole_1",
          "r_sole_2", "r_sole_3")
MULTIBODY_COLUMNS = ("contact_force_n", "torso_tilt_deg", "torque_ratio_max", "foot_slip_m",
                     "wbc_time_us", "wbc_failures")


def plan(steps):
    """Nominal footsteps: [(foot, x, y, t_impact)]; 0 and 1 the initial feet."""
    out = [("L", 0.0, FOOT_Y_M, 0.0), ("R", 0.0, -FOOT_Y_M, T_WALK_S)]
    for j in range(2, steps + 2):
        foot = "L" if j % 2 == 0 else "R"
        x = (j - 1) * STEP_LENGTH_M if j < steps + 1 else (j - 2) * STEP_LENGTH_M
        out.append((foot, x, FOOT_Y_M if foot == "L" else -FOOT_Y_M,
                    T_WALK_S + (j - 1) * STEP_DURATION_S))
    return out


def hermite(t, knots_t, knots_v):
    """C1 curve through the knots (Catmull-Rom slopes, zero at both ends)."""
    kt, kv = np.asarray(knots_t), np.asarray(knots_v)
    slope = np.zeros_like(kv)
    slope[1:-1] = (kv[2:] - kv[:-2]) / (kt[2:] - kt[:-2])
    k = np.clip(np.searchsorted(kt, t, side="right") - 1, 0, len(kt) - 2)
    h = kt[k + 1] - kt[k]
    s = np.clip((t - kt[k]) / h, 0.0, 1.0)
    h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
    h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
    return h00 * kv[k] + h10 * h * slope[k] + h01 * kv[k + 1] + h11 * h * slope[k + 1]


def knee(hip, ankle):
    """Two-link inverse kinematics, the knee bent towards +x."""
    d = ankle - hip
    n = np.linalg.norm(d)
    if n > THIGH_M + SHANK_M:
        raise ValueError("leg over-stretched: %.3f m" % n)
    u = d / n
    forward = np.array([1.0, 0.0, 0.0])
    perp = forward - u * forward.dot(u)
    perp /= np.linalg.norm(perp)
    return hip + u * n / 2 + perp * math.sqrt(THIGH_M**2 - (n / 2) ** 2)


def sole(centre):
    x, y, z = centre
    return [np.array([x + dx, y + dy, z]) for dx, dy in
            ((SOLE_LENGTH_M / 2, SOLE_WIDTH_M / 2), (-SOLE_LENGTH_M / 2, SOLE_WIDTH_M / 2),
             (-SOLE_LENGTH_M / 2, -SOLE_WIDTH_M / 2), (SOLE_LENGTH_M / 2, -SOLE_WIDTH_M / 2))]


def build(args):
    nominal = plan(args.steps)
    t_final = nominal[-1][3] + T_END_STAND_S
    t = np.round(np.arange(0.0, t_final, PERIOD_S), 10)
    # The push: during the single support of the middle step.
    mid = 2 + args.steps // 2
    t_push = nominal[mid - 1][3] + DS_FRACTION * STEP_DURATION_S + 0.1
    pushed = (args.push_x != 0 or args.push_y != 0)
    executed = list(nominal)
    if pushed:  # the step after the push's lands further, the rest follow
        for j in range(mid, len(executed)):
            f, x, y, ti = executed[j]
            executed[j] = (f, x + PUSH_STEP_CHANGE_M, y, ti)
    push = np.zeros((len(t), 2))
    if pushed:
        on = (t >= t_push - 1e-9) & (t < t_push + PUSH_DURATION_S - 1e-9)
        push[on] = (args.push_x, args.push_y)

    # The CoM through the feet's midpoints at each impact, swaying in single support.
    kt, kx, ky = [0.0], [0.0], [0.0]
    for j in range(1, len(executed)):
        prev, cur = executed[j - 1], executed[j]
        if j >= 2:
            t_mid = (prev[3] + cur[3]) / 2
            kt.append(t_mid)
            kx.append(prev[1])  # over the stance foot
            ky.append(args.sway * prev[2])
        kt.append(cur[3])
        kx.append((prev[1] + cur[1]) / 2)
        ky.append((prev[2] + cur[2]) / 2)
    kt.append(t_final)
    kx.append(kx[-1])
    ky.append(ky[-1])
    com = np.stack([hermite(t, kt, kx), hermite(t, kt, ky),
                    COM_HEIGHT_M + 0.004 * np.cos(2 * math.pi * t / STEP_DURATION_S * 2)],
                   axis=1)
    comdot = np.gradient(com[:, :2], PERIOD_S, axis=0)
    comddot = np.gradient(comdot, PERIOD_S, axis=0)
    eta2 = GRAVITY / COM_HEIGHT_M
    dcm = com[:, :2] + comdot / math.sqrt(eta2)
    zmp = com[:, :2] - (comddot - push / MASS_KG) / eta2

    # Feet, support and the commanded ZMP.
    feet = {"L": np.zeros((len(t), 3)), "R": np.zeros((len(t), 3))}
    support = np.full(len(t), "D")
    zmp_cmd = np.zeros((len(t), 2))
    ds = DS_FRACTION * STEP_DURATION_S
    last = {"L": executed[0], "R": executed[1]}
    for i, ti in enumerate(t):
        where = {f: (s[1], s[2]) for f, s in last.items()}
        for j in range(2, len(executed)):
            f, x, y, t_imp = executed[j]
            prev = executed[j - 2]
            t_lift, t_land = t_imp - STEP_DURATION_S + ds, t_imp - ds
            if ti >= t_imp:
                where[f] = (x, y)
            elif t_lift <= ti < t_land:
                s = (ti - t_lift) / (t_land - t_lift)
                s = 3 * s**2 - 2 * s**3
                where[f] = (prev[1] + s * (x - prev[1]), prev[2] + s * (y - prev[2]),
                            SWING_HEIGHT_M * math.sin(math.pi * s))
                support[i] = "R" if f == "L" else "L"
            elif t_land <= ti < t_imp:
                where[f] = (x, y)
        for f, p in where.items():
            feet[f][i] = (p[0], p[1], p[2] if len(p) > 2 else 0.0)
        zmp_cmd[i] = ((feet["L"][i, :2] + feet["R"][i, :2]) / 2 if support[i] == "D"
                      else feet[support[i]][i, :2])
    return dict(t=t, com=com, comdot=comdot, dcm=dcm, zmp=zmp, zmp_cmd=zmp_cmd, push=push,
                support=support, feet=feet, nominal=nominal, executed=executed,
                t_push=t_push if pushed else None)


def skeleton_rows(run):
    rows = []
    for i in range(len(run["t"])):
        c = run["com"][i]
        pelvis = c - np.array([0.0, 0.0, PELVIS_BELOW_COM_M])
        p = {"com": c, "pelvis": pelvis, "head": pelvis + [0.0, 0.0, HEAD_ABOVE_PELVIS_M]}
        for side, sign in (("l", 1.0), ("r", -1.0)):
            foot = run["feet"][side.upper()][i]
            hip = pelvis + [0.0, sign * HIP_Y_M, -HIP_DROP_M]
            ankle = foot + [0.0, 0.0, ANKLE_HEIGHT_M]
            p.update({side + "_hip": hip, side + "_knee": knee(hip, ankle),
                      side + "_ankle": ankle})
            for k, corner in enumerate(sole(foot)):
                p["%s_sole_%d" % (side, k)] = corner
        rows.append([run["t"][i]] + [v for name in POINTS for v in p[name]])
    return rows


def fmt(v):
    return "%.10g" % v


def write(args, run):
    os.makedirs(args.out, exist_ok=True)
    n = len(run["t"])
    if args.fall_at is not None:
        n = int(np.searchsorted(run["t"], args.fall_at)) + 1
    multibody = args.plant == "mujoco"
    cols = ("t,com_x,com_y,comdot_x,comdot_y,dcm_x,dcm_y,zmp_cmd_x,zmp_cmd_y,zmp_x,zmp_y,"
            "support,zmp_violation_m,push_x,push_y,solve_time_us,solver_status,solver_detail,"
            "fallback,swing_x,swing_y,swing_vx,swing_vy")
    if multibody:
        cols += "," + ",".join(MULTIBODY_COLUMNS)
    with open(os.path.join(args.out, "log.csv"), "w") as f:
        f.write(cols + "\n")
        for i in range(n):
            s = run["support"][i]
            if s == "D":
                swing = ["nan"] * 4
            else:
                other = "L" if s == "R" else "R"
                v = (run["feet"][other][min(i + 1, n - 1), :2] -
                     run["feet"][other][max(i - 1, 0), :2]) / (2 * PERIOD_S)
                swing = [fmt(x) for x in list(run["feet"][other][i, :2]) + list(v)]
            row = [fmt(run["t"][i])] + [fmt(x) for x in (
                *run["com"][i, :2], *run["comdot"][i], *run["dcm"][i], *run["zmp_cmd"][i],
                *run["zmp"][i])] + [s, "0", fmt(run["push"][i, 0]), fmt(run["push"][i, 1]),
                                    "120", "solved", "", "0"] + swing
            if multibody:
                row += [fmt(MASS_KG * GRAVITY), "1.5", "0.4", "0", "35", "0"]
            f.write(",".join(row) + "\n")
    if multibody:
        with open(os.path.join(args.out, "skeleton.csv"), "w") as f:
            f.write(",".join(["t"] + ["%s_%s" % (p, a) for p in POINTS for a in "xyz"]) + "\n")
            for row in skeleton_rows(run)[:n]:
                f.write(",".join(fmt(v) for v in row) + "\n")
    with open(os.path.join(args.out, "footsteps.csv"), "w") as f:
        f.write("index,foot,x,y,theta,t_impact,plan,commanded_x,commanded_y,reached,"
                "swing_duration_s,needed_swing_speed_mps\n")
        for kind, steps in (("nominal", run["nominal"]), ("executed", run["executed"])):
            for j, (foot, x, y, ti) in enumerate(steps):
                extra = ",,,,"
                if kind == "executed" and j >= 2 and ti <= run["t"][n - 1]:
                    extra = "%s,%s,1,%s,1.0" % (fmt(x), fmt(y),
                                                fmt(STEP_DURATION_S * (1 - 2 * DS_FRACTION)))
                f.write("%d,%s,%s,%s,0,%s,%s,%s\n" % (j, foot, fmt(x), fmt(y), fmt(ti), kind,
                                                      extra))
    force = math.hypot(args.push_x, args.push_y)
    summary = {
        "scenario": {"file": "synthetic", "name": "synthetic_walk"},
        "controller": "synthetic", "tail": None, "formulation": None, "solver": None,
        "solver_backends": [], "plant": args.plant,
        "push": {"force_n": force, "direction": "x" if args.push_y == 0 else "y",
                 "step": None, "offset_s": None,
                 "duration_s": PUSH_DURATION_S if force else 0.0,
                 "t_start_s": run["t_push"]},
        "recovered": args.fall_at is None, "fell": args.fall_at is not None,
        "ticks": n,
    }
    with open(os.path.join(args.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
        f.write("\n")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", required=True)
    p.add_argument("--plant", choices=("mujoco", "ideal", "physical"), default="mujoco")
    p.add_argument("--steps", type=int, default=5, help="footsteps after the initial two")
    p.add_argument("--push-x", type=float, default=60.0, help="push force along x [N]")
    p.add_argument("--push-y", type=float, default=0.0, help="push force along y [N]")
    p.add_argument("--sway", type=float, default=0.35,
                   help="lateral CoM sway towards the stance foot, fraction of its y")
    p.add_argument("--fall-at", type=float, help="end the log here and mark the run fell")
    args = p.parse_args()
    write(args, build(args))


if __name__ == "__main__":
    main()
