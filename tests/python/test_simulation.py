"""The closed loop from Python agrees with `steplab simulate` (summary.json
and log.csv, measured times aside), scenarios load from a file, text or a
dict, and bad arguments raise with the C++ message."""
import json
import os

import numpy as np
import pytest
import yaml

import steplab
from conftest import LATERAL, SAGITTAL, cli, log_without_timing, without_timing

CASES = [
    (SAGITTAL, {"controller": "ismpc"}),
    (SAGITTAL, {"controller": "dcm", "plant": "physical"}),
    (LATERAL, {"controller": "ismpc", "tail": "periodic", "solver": "dense",
               "formulation": "condensed", "plant": "physical"}),
    (SAGITTAL, {"controller": "dcm", "plant": "mujoco"}),  # the humanoid (docs/humanoid.md)
]


def cli_flags(flags):
    out = []
    for key, value in flags.items():
        out += ["--" + key.replace("_", "-"), str(value)]
    return out


@pytest.mark.parametrize("scenario,flags", CASES)
def test_simulate_agrees_with_the_cli(scenario, flags, steplab_exe, tmp_path):
    out = tmp_path / "cli"
    proc = cli(steplab_exe, "simulate", scenario, "--out", out, "-q", *cli_flags(flags))
    assert proc.returncode == 0, proc.stderr
    with open(out / "summary.json") as f:
        expected = json.load(f)
    result = steplab.simulate(scenario, **flags)
    assert without_timing(result.summary) == without_timing(expected)
    with open(out / "log.csv") as f:
        assert log_without_timing(result.log_csv) == log_without_timing(f.read())
    with open(out / "footsteps.csv") as f:
        assert result.footsteps_csv == f.read()
    # The numpy columns are the CSV's, in its order.
    header = result.log_csv.split("\n", 1)[0].split(",")
    assert list(result.log) == header
    assert result.log["t"].dtype == float and len(result.log["t"]) == result.ticks
    assert result.log["fallback"].dtype == bool
    np.testing.assert_allclose(result.log["com_x"],
                               np.genfromtxt(out / "log.csv", delimiter=",", names=True)["com_x"],
                               rtol=1e-9, atol=1e-12)


def test_write_gives_the_cli_files(tmp_path):
    result = steplab.simulate(SAGITTAL, controller="dcm")
    result.write(tmp_path)
    assert sorted(os.listdir(tmp_path)) == ["footsteps.csv", "log.csv", "summary.json"]
    with open(tmp_path / "summary.json") as f:
        assert without_timing(json.load(f)) == without_timing(result.summary)


def test_dict_and_text_scenarios_run_as_the_file():
    with open(SAGITTAL) as f:
        text = f.read()
    data = yaml.safe_load(text)
    from_file = steplab.simulate(SAGITTAL, controller="dcm")
    from_dict = steplab.simulate(steplab.load_scenario(data, name=SAGITTAL), controller="dcm")
    from_text = steplab.simulate(steplab.load_scenario(text, name=SAGITTAL), controller="dcm")
    assert log_without_timing(from_dict.log_csv) == log_without_timing(from_file.log_csv)
    assert log_without_timing(from_text.log_csv) == log_without_timing(from_file.log_csv)


def test_scenario_fields_and_nominal_plan():
    s = steplab.load_scenario(SAGITTAL)
    assert s.control_period_s == pytest.approx(0.01) and s.ticks == 800
    plan = steplab.nominal_plan(s)
    assert len(plan["x"]) == s.steps + 2 and set(plan["foot"]) == {"L", "R"}
    assert np.all(np.diff(plan["t_impact"]) >= 0)


def test_a_push_from_python_changes_the_run():
    calm = steplab.simulate(SAGITTAL, controller="ismpc", push_force_n=0.0)
    pushed = steplab.simulate(SAGITTAL, controller="ismpc", push_force_n=60.0,
                              push_direction="y")
    assert calm.summary["push"]["force_n"] == 0.0
    assert pushed.summary["push"]["direction"] == "y"
    assert np.abs(pushed.log["push_y"]).max() == pytest.approx(60.0)


@pytest.mark.parametrize("kwargs,error,message", [
    ({"controller": "nobody"}, steplab.InputError, "expected one of dcm|ismpc, got 'nobody'"),
    ({"controller": "ismpc", "plant": "no_plant"}, steplab.InputError, "--plant"),
    ({"controller": "ismpc", "solver": "nope"}, steplab.InputError, "unknown solver 'nope'"),
    ({"controller": "ismpc", "horizon_s": -1.0}, steplab.InputError, "horizon"),
    ({"controller": "ismpc", "tail": "sideways"}, steplab.InputError, "--tail"),
    ({"controller": "ismpc", "push_step": 1000}, steplab.InputError, "--push-step"),
    ({"controller": "ismpc", "push_force_n": float("nan")}, steplab.InputError, "--push-force"),
    ({"controller": "ismpc", "bogus": 1}, ValueError, "unknown argument 'bogus'"),
    ({"controller": "ismpc", "horizon_s": "long"}, TypeError, "horizon_s"),
])
def test_bad_arguments_raise_with_the_cpp_message(kwargs, error, message):
    with pytest.raises(error, match=message.replace("|", r"\|").replace("(", r"\(")):
        steplab.simulate(SAGITTAL, **kwargs)


def test_bad_scenarios_raise_with_the_cpp_message(tmp_path):
    with pytest.raises(steplab.InputError, match="cannot open the scenario file"):
        steplab.load_scenario(str(tmp_path / "missing.yaml"))
    with open(SAGITTAL) as f:
        data = yaml.safe_load(f)
    data["timing"]["control_period_s"] = -0.01
    with pytest.raises(steplab.InputError, match="control_period"):
        steplab.load_scenario(data, name="mine")
    with pytest.raises(TypeError, match="load_scenario"):
        steplab.load_scenario(42)
    assert issubclass(steplab.InputError, ValueError)


def test_a_run_runs_once():
    run = steplab.Run(SAGITTAL, "dcm")
    run.run()
    with pytest.raises(RuntimeError, match="has run already"):
        run.run()
