"""plot_robot.py on synthetic run directories (make_run.py): the GIF and the
key-frame strip, and every kind of bad input (exit 2, the file and column
named on one stderr line, nothing written)."""
import json
import math
import os
import re

import pytest
from PIL import Image

from plots_common import (PLOT_ROBOT, copy_run, listing, log_columns, make_run, read_rows,
                          run, write_rows)


@pytest.fixture(scope="module")
def synthetic(tmp_path_factory):
    return make_run(tmp_path_factory.mktemp("synthetic") / "run")


def ticks(run_dir):
    return len(log_columns(run_dir)["t"])


def reported_key_times(stdout):
    m = re.search(r"^keyframes\.png: (\d+) key frames at t = ([0-9., ]+) s$", stdout, re.M)
    assert m, stdout
    times = [float(v) for v in m.group(2).split(",")]
    assert int(m.group(1)) == len(times)
    return times


def expected_default_times(run_dir):
    """Start, push onset, push end (the first tick after it), each touch-down
    after the onset (support leaves L or R), the end: from log.csv itself."""
    log = log_columns(run_dir)
    t = [round(float(v), 2) for v in log["t"]]
    pushed = [i for i, v in enumerate(log["push_x"]) if float(v) != 0.0]
    s = log["support"]
    touch = [t[i] for i in range(pushed[0], len(t)) if s[i - 1] in "LR" and s[i] != s[i - 1]]
    return sorted({t[0], t[pushed[0]], t[pushed[-1] + 1], t[-1], *touch})


def test_gif_and_key_frames(synthetic, tmp_path):
    out = tmp_path / "fig"
    p = run(PLOT_ROBOT, synthetic, "--out", out, "--stride", 20)
    assert p.returncode == 0, p.stderr
    frames = math.ceil(ticks(synthetic) / 20)
    assert "robot.gif: %d frames (stride 20 ticks, 20 fps)" % frames in p.stdout
    with Image.open(out / "robot.gif") as im:
        assert im.format == "GIF"
        assert im.n_frames == frames
        assert im.info["duration"] == 50  # ms, 20 fps
    expected = expected_default_times(synthetic)
    assert 6 <= len(expected) <= 8  # the synthetic walk: 3 touch-downs after the push
    assert reported_key_times(p.stdout) == pytest.approx(expected)
    for name in ("keyframes.png", "keyframes.pdf"):
        assert (out / name).stat().st_size > 1000
        assert "wrote %s" % (out / name) in p.stdout
    with Image.open(out / "keyframes.png") as im:
        assert im.format == "PNG" and im.size[0] > im.size[1] > 100
    assert sorted(os.listdir(out)) == ["keyframes.pdf", "keyframes.png", "robot.gif"]


def test_default_stride_is_real_time_and_default_out(synthetic, tmp_path):
    d = copy_run(synthetic, tmp_path / "run")
    p = run(PLOT_ROBOT, d, "--only", "gif", "--fps", 10)
    assert p.returncode == 0, p.stderr
    # 10 ms ticks at 10 fps: every 10th tick.
    frames = math.ceil(ticks(d) / 10)
    assert "robot.gif: %d frames (stride 10 ticks, 10 fps)" % frames in p.stdout
    with Image.open(os.path.join(d, "figures", "robot.gif")) as im:
        assert im.n_frames == frames
    assert os.listdir(os.path.join(d, "figures")) == ["robot.gif"]


def test_max_frames_keeps_start_push_and_end(synthetic, tmp_path):
    p = run(PLOT_ROBOT, synthetic, "--out", tmp_path, "--only", "keyframes",
            "--max-frames", 4)
    assert p.returncode == 0, p.stderr
    all_times = expected_default_times(synthetic)
    times = reported_key_times(p.stdout)
    log = log_columns(synthetic)
    pushed = [round(float(t), 2) for t, f in zip(log["t"], log["push_x"]) if float(f)]
    assert len(times) == 4
    assert times[0] == all_times[0] and times[-1] == all_times[-1]
    assert times[1] == pytest.approx(pushed[0])
    assert not os.path.exists(tmp_path / "robot.gif")


def test_key_frames_at_chosen_instants(synthetic, tmp_path):
    p = run(PLOT_ROBOT, synthetic, "--out", tmp_path, "--only", "keyframes",
            "--at", "0.5,1.234,3")
    assert p.returncode == 0, p.stderr
    assert reported_key_times(p.stdout) == pytest.approx([0.5, 1.23, 3.0])


def test_lateral_push_fallen_run_without_soles(tmp_path):
    """A lateral push, a run that fell, and a skeleton without sole points
    (footsteps drawn as markers): drawn, not refused."""
    d = make_run(tmp_path / "run", "--push-x", 0, "--push-y", 80, "--fall-at", 2.5)
    rows = read_rows(os.path.join(d, "skeleton.csv"))
    keep = [k for k, c in enumerate(rows[0]) if "_sole_" not in c]
    write_rows(os.path.join(d, "skeleton.csv"), [[r[k] for k in keep] for r in rows])
    p = run(PLOT_ROBOT, d, "--out", tmp_path / "fig", "--stride", 25)
    assert p.returncode == 0, p.stderr
    with Image.open(tmp_path / "fig" / "robot.gif") as im:
        assert im.n_frames == math.ceil(ticks(d) / 25)
    times = reported_key_times(p.stdout)
    assert times[-1] == pytest.approx(2.5)


def test_without_a_push_key_frames_are_touch_downs(tmp_path):
    d = make_run(tmp_path / "run", "--push-x", 0, "--steps", 9)
    p = run(PLOT_ROBOT, d, "--out", tmp_path / "fig", "--only", "keyframes")
    assert p.returncode == 0, p.stderr
    log = log_columns(d)
    t = [round(float(v), 2) for v in log["t"]]
    s = log["support"]
    touch = [t[i] for i in range(1, len(t)) if s[i - 1] in "LR" and s[i] != s[i - 1]]
    assert len(touch) > 6
    assert reported_key_times(p.stdout) == pytest.approx([t[0]] + touch[:6] + [t[-1]])


def test_help_explains_units_and_outputs():
    p = run(PLOT_ROBOT, "--help")
    assert p.returncode == 0
    for w in ("robot.gif", "keyframes.png", "keyframes.pdf", "[m", "[s]", "N"):
        assert w in p.stdout


# ------------------------------------------------------------------ bad input


def edit_csv(name, fn):
    def edit(d):
        path = os.path.join(d, name)
        write_rows(path, fn(read_rows(path)))
    return edit


def drop_column(name, column):
    def fn(rows):
        k = rows[0].index(column)
        return [r[:k] + r[k + 1:] for r in rows]
    return edit_csv(name, fn)


def drop_point(name, point):
    def fn(rows):
        keep = [k for k, c in enumerate(rows[0]) if not c.startswith(point + "_")]
        return [[r[k] for k in keep] for r in rows]
    return edit_csv(name, fn)


def set_cell(name, line, column, value):
    def fn(rows):
        rows[line - 1][rows[0].index(column)] = value
        return rows
    return edit_csv(name, fn)


def rename_column(name, old, new):
    def fn(rows):
        rows[0][rows[0].index(old)] = new
        return rows
    return edit_csv(name, fn)


def remove(name):
    return lambda d: os.remove(os.path.join(d, name))


def write_text(name, text):
    def edit(d):
        with open(os.path.join(d, name), "w") as f:
            f.write(text)
    return edit


def summary_without_plant(d):
    path = os.path.join(d, "summary.json")
    with open(path) as f:
        s = json.load(f)
    del s["plant"]
    with open(path, "w") as f:
        json.dump(s, f)


# (id, edit of the run directory, extra options, words the error must hold)
BAD = [
    ("no_run_dir", lambda d: os.rename(d, d + ".gone"), [], ["run", "missing"]),
    ("no_log", remove("log.csv"), [], ["log.csv", "missing"]),
    ("no_skeleton", remove("skeleton.csv"), [], ["skeleton.csv", "missing"]),
    ("no_footsteps", remove("footsteps.csv"), [], ["footsteps.csv", "missing"]),
    ("no_summary", remove("summary.json"), [], ["summary.json", "missing"]),
    ("empty_log_file", write_text("log.csv", ""), [], ["log.csv", "empty"]),
    ("log_header_only", edit_csv("log.csv", lambda r: r[:1]), [],
     ["log.csv", "no data rows", "'t'"]),
    ("log_no_com_x", drop_column("log.csv", "com_x"), [], ["log.csv", "'com_x'", "missing"]),
    ("log_no_support", drop_column("log.csv", "support"), [], ["log.csv", "'support'"]),
    ("log_text_in_com_x", set_cell("log.csv", 5, "com_x", "abc"), [],
     ["log.csv", "line 5", "'com_x'", "not a number"]),
    ("log_empty_push_y", set_cell("log.csv", 9, "push_y", ""), [],
     ["log.csv", "line 9", "'push_y'", "not a number"]),
    ("log_nan_t", set_cell("log.csv", 4, "t", "nan"), [], ["log.csv", "line 4", "'t'"]),
    ("log_support_letter", set_cell("log.csv", 6, "support", "X"), [],
     ["log.csv", "line 6", "'support'", "L/R/D"]),
    ("log_t_not_increasing", set_cell("log.csv", 7, "t", "0"), [],
     ["log.csv", "line 7", "'t'", "increasing"]),
    ("log_short_row", edit_csv("log.csv", lambda r: r[:3] + [r[3][:5]] + r[4:]), [],
     ["log.csv", "line 4", "fields"]),
    ("skeleton_no_head", drop_point("skeleton.csv", "head"), [],
     ["skeleton.csv", "'head_x'", "missing"]),
    ("skeleton_no_knee_z", drop_column("skeleton.csv", "l_knee_z"), [],
     ["skeleton.csv", "'l_knee_z'", "missing"]),
    ("skeleton_bad_column", rename_column("skeleton.csv", "com_x", "com_w"), [],
     ["skeleton.csv", "'com_w'", "POINT_x"]),
    ("skeleton_text", set_cell("skeleton.csv", 3, "pelvis_z", "high"), [],
     ["skeleton.csv", "line 3", "'pelvis_z'", "not a number"]),
    ("skeleton_fewer_ticks", edit_csv("skeleton.csv", lambda r: r[:-1]), [],
     ["skeleton.csv", "'t'", "rows"]),
    ("skeleton_other_ticks", set_cell("skeleton.csv", 10, "t", "0.0855"), [],
     ["skeleton.csv", "line 10", "'t'"]),
    ("footsteps_no_plan", drop_column("footsteps.csv", "plan"), [],
     ["footsteps.csv", "'plan'", "missing"]),
    ("footsteps_text_x", set_cell("footsteps.csv", 4, "x", "far"), [],
     ["footsteps.csv", "line 4", "'x'"]),
    ("summary_not_json", write_text("summary.json", "{plant: mujoco"), [],
     ["summary.json", "JSON"]),
    ("summary_no_plant", summary_without_plant, [], ["summary.json", "'plant'"]),
    ("fps_zero", None, ["--fps", "0"], ["--fps", "1..100"]),
    ("stride_zero", None, ["--stride", "0"], ["--stride", ">= 1"]),
    ("max_frames_one", None, ["--max-frames", "1"], ["--max-frames", "2..30"]),
    ("at_outside", None, ["--at", "0.5,99"], ["--at", "99", "outside"]),
    ("at_text", None, ["--at", "soon"], ["--at", "soon"]),
    ("foot_size_one_number", None, ["--foot-size", "0.2"], ["--foot-size", "2 numbers"]),
    ("push_scale_negative", None, ["--push-scale", "-1"], ["--push-scale", "positive"]),
    ("unknown_option", None, ["--colour", "red"], ["--colour"]),
]


@pytest.mark.parametrize("edit,options,words", [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_bad_input_exits_2_names_it_and_writes_nothing(synthetic, tmp_path, edit, options,
                                                       words):
    d = copy_run(synthetic, tmp_path / "run")
    if edit:
        edit(d)
    before = listing(tmp_path)
    out = tmp_path / "fig"
    p = run(PLOT_ROBOT, d, "--out", out, "--stride", 50, *options)
    assert p.returncode == 2, (p.stdout, p.stderr)
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    assert lines[0].startswith("plot_robot.py: error: ")
    for w in words:
        assert w in lines[0]
    assert p.stdout == ""
    assert listing(tmp_path) == before  # no output, no temporary file, no figures/


def test_out_is_a_file(synthetic, tmp_path):
    f = tmp_path / "taken"
    f.write_text("x")
    p = run(PLOT_ROBOT, synthetic, "--out", f)
    assert p.returncode == 2
    assert "--out" in p.stderr and "not a directory" in p.stderr
    assert f.read_text() == "x"
