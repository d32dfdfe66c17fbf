"""The experiment commands from Python (run by the steplab executable) give
the CLI's files, a QP exported from a closed loop and solved from Python
agrees with `steplab solve-qp`, and bad input raises InputError with the
CLI's message."""
import json

import numpy as np
import pytest
import scipy.io
import scipy.sparse as sp

import steplab
from conftest import SAGITTAL, cli


def test_plan_gives_the_cli_files(steplab_exe, tmp_path):
    proc = cli(steplab_exe, "plan", SAGITTAL, "--out", tmp_path / "cli", "-q")
    assert proc.returncode == 0, proc.stderr
    got = steplab.plan(SAGITTAL)
    assert got["out"] is None
    with open(tmp_path / "cli" / "plan.json") as f:
        want = json.load(f)
    drop = ("solve_time_s",)
    assert {k: v for k, v in got["files"]["plan.json"].items() if k not in drop} == \
        {k: v for k, v in want.items() if k not in drop}
    plan = steplab.nominal_plan(SAGITTAL)
    np.testing.assert_allclose(got["files"]["plan.csv"]["x"], plan["x"], atol=1e-9)


def test_exported_qp_solved_from_python_agrees_with_solve_qp(steplab_exe, tmp_path):
    out = tmp_path / "qp"
    exported = steplab.export_qp(SAGITTAL, "ismpc", (100, 100), out=out)
    assert exported["out"] == str(out)
    solution = exported["files"]["tick_000100.solution.json"]
    report = steplab.solve_qp(out / "tick_000100.mat", solver="dense")
    want = report["problems"][0]
    assert want["solved"]
    mat = scipy.io.loadmat(out / "tick_000100.mat")
    n = int(mat["n"][0, 0])
    p = steplab.Problem()
    x = p.add_variables("x", n)
    p.add_quadratic_cost("qp", [x], sp.triu(mat["P"], format="csc"), mat["q"].ravel(),
                         float(mat["r"][0, 0]))
    p.add_linear_constraint("rows", [x], sp.csc_matrix(mat["A"]), mat["l"].ravel(),
                            mat["u"].ravel())
    for name in ("dense", "sparse", "pdas"):
        sol = steplab.make_solver(name, {"tolerance": 1e-8}).solve(p)
        assert sol.success, (name, sol.message)
        assert sol.objective == pytest.approx(want["objective"], rel=1e-6, abs=1e-7)
        assert sol.objective == pytest.approx(solution["objective"], rel=1e-6, abs=1e-7)


def test_compare_capability_and_sweep(tmp_path):
    cmp = steplab.compare([SAGITTAL], controllers=["dcm"], plants=["ideal"],
                          no_capability=True, no_figures=True, jobs=2)
    run = cmp["files"]["runs/seed_push_sagittal__dcm__ideal/summary.json"]
    assert run["controller"] == "dcm" and "comparison.md" in cmp["files"]
    alone = steplab.simulate(SAGITTAL, "dcm", plant="ideal")
    assert run["recovered"] == alone.summary["recovered"]
    cap = steplab.capability(SAGITTAL, "dcm", "x", max_force=60, coarse_step=30,
                             resolution=30, jobs=2)
    assert cap["files"]["capability.json"]["controller"] == "dcm"
    swp = steplab.sweep(SAGITTAL, out=tmp_path / "sweep", controllers=["dcm"],
                        directions=[0, 90], offsets=[0.2], forces=[0, 50], no_figures=True,
                        jobs=2)
    rows = swp["files"]["sweep.csv"]
    assert len(rows["force_n" if "force_n" in rows else next(iter(rows))]) == 4
    assert (tmp_path / "sweep" / "sweep.csv").exists()


def test_a_dict_scenario_goes_to_the_cli_as_a_file():
    import yaml
    with open(SAGITTAL) as f:
        data = yaml.safe_load(f)
    got = steplab.plan(data)
    want = steplab.plan(SAGITTAL)
    assert got["files"]["plan.csv"]["x"].tolist() == want["files"]["plan.csv"]["x"].tolist()


def test_bad_command_input_raises_the_cli_message():
    with pytest.raises(steplab.InputError, match="--direction"):
        steplab.capability(SAGITTAL, "dcm", "sideways")
    with pytest.raises(steplab.InputError, match="--ticks"):
        steplab.export_qp(SAGITTAL, "ismpc", "b:a")
    with pytest.raises(steplab.InputError, match="cannot open|missing"):
        steplab.plan("/nonexistent/scenario.yaml")
