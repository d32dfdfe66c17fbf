"""The synthetic run of make_run.py is what the figure tests assume: a
kinematically consistent walking stick figure in the documented layouts."""
import json
import math
import os

import pytest

from plots_common import log_columns, make_run, read_rows

THIGH_M = SHANK_M = 0.32
ETA = math.sqrt(9.81 / 0.75)


@pytest.fixture(scope="module")
def synthetic(tmp_path_factory):
    return make_run(tmp_path_factory.mktemp("synthetic") / "run")


def skeleton(run_dir):
    rows = read_rows(os.path.join(run_dir, "skeleton.csv"))
    head = rows[0]
    pts = {}
    for k in range(1, len(head), 3):
        name = head[k][:-2]
        pts[name] = [(float(r[k]), float(r[k + 1]), float(r[k + 2])) for r in rows[1:]]
    return head, pts


def test_skeleton_header_and_ticks(synthetic):
    head, pts = skeleton(synthetic)
    assert head[0] == "t"
    assert list(pts) == ["com", "head", "pelvis", "l_hip", "l_knee", "l_ankle", "l_sole_0",
                         "l_sole_1", "l_sole_2", "l_sole_3", "r_hip", "r_knee", "r_ankle",
                         "r_sole_0", "r_sole_1", "r_sole_2", "r_sole_3"]
    skel_t = [r[0] for r in read_rows(os.path.join(synthetic, "skeleton.csv"))[1:]]
    assert skel_t == log_columns(synthetic)["t"]


def test_legs_are_rigid(synthetic):
    _, pts = skeleton(synthetic)
    for side in "lr":
        for hip, knee, ankle in zip(pts[side + "_hip"], pts[side + "_knee"],
                                    pts[side + "_ankle"]):
            assert math.dist(hip, knee) == pytest.approx(THIGH_M, abs=1e-6)
            assert math.dist(knee, ankle) == pytest.approx(SHANK_M, abs=1e-6)


def test_stance_foot_stays_on_the_ground(synthetic):
    _, pts = skeleton(synthetic)
    support = log_columns(synthetic)["support"]
    assert set(support) == {"L", "R", "D"}
    for i, s in enumerate(support):
        stance = {"L": "l", "R": "r", "D": "lr"}[s]
        for side in stance:
            for k in range(4):
                assert pts["%s_sole_%d" % (side, k)][i][2] == pytest.approx(0.0, abs=1e-9)
            if i > 0 and support[i - 1] == s and s != "D":
                assert pts[side + "_ankle"][i] == pytest.approx(pts[side + "_ankle"][i - 1])
    swing_heights = [pts["l_sole_0"][i][2] for i, s in enumerate(support) if s == "R"]
    assert max(swing_heights) > 0.03  # the left foot lifts while standing on the right


def test_dcm_and_com_are_consistent(synthetic):
    log = log_columns(synthetic)
    for axis in "xy":
        for c, v, d in zip(log["com_" + axis], log["comdot_" + axis], log["dcm_" + axis]):
            assert float(d) == pytest.approx(float(c) + float(v) / ETA, abs=1e-8)
    _, pts = skeleton(synthetic)
    assert [p[0] for p in pts["com"]] == pytest.approx([float(v) for v in log["com_x"]])


def test_push_in_the_middle_and_the_plan_adapted(synthetic):
    log = log_columns(synthetic)
    t = [float(v) for v in log["t"]]
    pushed = [t[i] for i, v in enumerate(log["push_x"]) if float(v) != 0.0]
    assert pushed and t[-1] / 3 < pushed[0] < 2 * t[-1] / 3
    assert pushed[-1] - pushed[0] == pytest.approx(0.09, abs=1e-9)  # 10 ticks of 10 ms
    rows = read_rows(os.path.join(synthetic, "footsteps.csv"))
    head = rows[0]
    steps = [dict(zip(head, r)) for r in rows[1:]]
    nominal = [s for s in steps if s["plan"] == "nominal"]
    executed = [s for s in steps if s["plan"] == "executed"]
    assert len(nominal) == len(executed) == 7
    moved = [float(e["x"]) - float(n["x"]) for n, e in zip(nominal, executed)]
    assert moved[:4] == [0.0] * 4 and all(m == pytest.approx(0.05) for m in moved[4:])
    with open(os.path.join(synthetic, "summary.json")) as f:
        assert json.load(f)["plant"] == "mujoco"


def test_lip_plants_have_no_skeleton(tmp_path):
    d = make_run(tmp_path / "ideal", "--plant", "ideal")
    assert not os.path.exists(os.path.join(d, "skeleton.csv"))
    assert "contact_force_n" not in log_columns(d)
