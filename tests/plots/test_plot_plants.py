"""plot_plants.py on synthetic runs of one scenario on three plants
(make_run.py): the overlay figure, and bad input (exit 2, the file and
column or the option named on one stderr line, nothing written)."""
import json
import os

import pytest
from PIL import Image

from plots_common import PLOT_PLANTS, copy_run, listing, make_run, read_rows, run, write_rows


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("plants")
    return {
        "ideal": make_run(root / "ideal", "--plant", "ideal", "--sway", 0.3),
        "physical": make_run(root / "physical", "--plant", "physical", "--sway", 0.33),
        "mujoco": make_run(root / "mujoco", "--fall-at", 3.0),
    }


def args_for(runs):
    return [a for label, d in (("LIP ideal", runs["ideal"]),
                               ("LIP physical", runs["physical"]),
                               ("MuJoCo", runs["mujoco"]))
            for a in ("--run", "%s=%s" % (label, d))]


def test_overlay_png_and_pdf(runs, tmp_path):
    out = tmp_path / "plants.png"
    p = run(PLOT_PLANTS, *args_for(runs), "--out", out, "--foot-size", "0.16,0.08")
    assert p.returncode == 0, p.stderr
    assert p.stdout.split("\n")[:2] == ["wrote %s" % out, "wrote %s" % (tmp_path / "plants.pdf")]
    with Image.open(out) as im:
        assert im.format == "PNG" and im.size[0] > 1000 and im.size[1] > 1000
    with open(tmp_path / "plants.pdf", "rb") as f:
        assert f.read(5) == b"%PDF-"
    assert sorted(os.listdir(tmp_path)) == ["plants.pdf", "plants.png"]


def test_one_run_and_markers(runs, tmp_path):
    p = run(PLOT_PLANTS, "--run", "only=%s" % runs["mujoco"], "--out", tmp_path / "a.png")
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "a.png").stat().st_size > 1000


def other_scenario(d):
    path = os.path.join(d, "summary.json")
    with open(path) as f:
        s = json.load(f)
    s["scenario"]["name"] = "another_walk"
    with open(path, "w") as f:
        json.dump(s, f)


def test_different_scenarios_need_the_flag(runs, tmp_path):
    d = copy_run(runs["ideal"], tmp_path / "other")
    other_scenario(d)
    base = ["--run", "a=%s" % runs["mujoco"], "--run", "b=%s" % d]
    p = run(PLOT_PLANTS, *base, "--out", tmp_path / "x.png")
    assert p.returncode == 2
    assert "scenario" in p.stderr and "another_walk" in p.stderr and "--any-scenario" in p.stderr
    assert not (tmp_path / "x.png").exists()
    p = run(PLOT_PLANTS, *base, "--out", tmp_path / "x.png", "--any-scenario")
    assert p.returncode == 0, p.stderr


def edit_log(fn):
    def edit(d):
        path = os.path.join(d, "log.csv")
        write_rows(path, fn(read_rows(path)))
    return edit


def drop(column):
    def fn(rows):
        k = rows[0].index(column)
        return [r[:k] + r[k + 1:] for r in rows]
    return edit_log(fn)


def cell(line, column, value):
    def fn(rows):
        rows[line - 1][rows[0].index(column)] = value
        return rows
    return edit_log(fn)


# (id, edit of the MuJoCo run's copy, --run/--out arguments replacing the
# default ones or None, words the error must hold)
BAD = [
    ("run_dir_missing", lambda d: os.rename(d, d + ".gone"), None, ["run directory missing"]),
    ("log_missing", lambda d: os.remove(os.path.join(d, "log.csv")), None,
     ["log.csv", "missing"]),
    ("log_no_dcm_x", drop("dcm_x"), None, ["log.csv", "'dcm_x'", "missing"]),
    ("log_no_zmp_cmd_y", drop("zmp_cmd_y"), None, ["log.csv", "'zmp_cmd_y'", "missing"]),
    ("log_header_only", edit_log(lambda r: r[:1]), None, ["log.csv", "no data rows"]),
    ("log_text_zmp_y", cell(12, "zmp_y", "x1"), None,
     ["log.csv", "line 12", "'zmp_y'", "not a number"]),
    ("footsteps_no_y", lambda d: write_rows(
        os.path.join(d, "footsteps.csv"),
        [r[:3] + r[4:] for r in read_rows(os.path.join(d, "footsteps.csv"))]), None,
     ["footsteps.csv", "'y'", "missing"]),
    ("summary_missing", lambda d: os.remove(os.path.join(d, "summary.json")), None,
     ["summary.json", "missing"]),
    ("run_without_label", None, ["--run", "{d}"], ["--run", "LABEL=DIR"]),
    ("run_empty_label", None, ["--run", "={d}"], ["--run", "LABEL=DIR"]),
    ("label_twice", None, ["--run", "a={d}", "--run", "a={d}"], ["--run", "'a'", "twice"]),
    ("no_run", None, [], ["--run", "at least one"]),
    ("out_not_png", None, ["--run", "a={d}", "--out", "{tmp}/plants.svg"],
     ["--out", "FILE.png"]),
    ("out_dir_missing", None, ["--run", "a={d}", "--out", "{tmp}/nowhere/plants.png"],
     ["--out", "missing"]),
    ("foot_size_negative", None, ["--run", "a={d}", "--foot-size", "0.2,-1"],
     ["--foot-size", "positive"]),
]


@pytest.mark.parametrize("edit,argv,words", [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_bad_input_exits_2_names_it_and_writes_nothing(runs, tmp_path, edit, argv, words):
    d = copy_run(runs["mujoco"], tmp_path / "run")
    if edit:
        edit(d)
    argv = ["--run", "MuJoCo=%s" % d, "--run", "ideal=%s" % runs["ideal"]] if argv is None \
        else [a.format(d=d, tmp=tmp_path) for a in argv]
    if "--out" not in argv:
        argv += ["--out", str(tmp_path / "plants.png")]
    before = listing(tmp_path)
    p = run(PLOT_PLANTS, *argv)
    assert p.returncode == 2, (p.stdout, p.stderr)
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    assert lines[0].startswith("plot_plants.py: error: ")
    for w in words:
        assert w in lines[0]
    assert listing(tmp_path) == before
