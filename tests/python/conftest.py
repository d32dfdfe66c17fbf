"""Shared fixtures of the steplab Python tests (run by ctest as python.pytest,
with PYTHONPATH set to the build tree's package; docs/python.md)."""
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get(
    "STEPLAB_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
SCENARIOS = os.path.join(SOURCE_DIR, "examples", "scenarios")
SAGITTAL = os.path.join(SCENARIOS, "seed_push_sagittal.yaml")
LATERAL = os.path.join(SCENARIOS, "seed_push_lateral.yaml")

# Fields of summary.json that are measured times, not results.
TIMING_KEYS = ("wall_time_s", "solve_time_us")


@pytest.fixture(scope="session")
def steplab_exe():
    import steplab
    return steplab.steplab_executable()


def cli(exe, *args):
    """Runs the steplab executable; returns the CompletedProcess."""
    return subprocess.run([exe] + [str(a) for a in args], capture_output=True, text=True,
                          stdin=subprocess.DEVNULL)


def without_timing(summary):
    out = {k: v for k, v in summary.items() if k not in TIMING_KEYS}
    if "multibody" in out:  # the humanoid's whole-body QP times
        out["multibody"] = {k: v for k, v in out["multibody"].items() if k != "wbc_time_us"}
    return out


def log_without_timing(csv_text):
    """log.csv's lines without its time columns (solve_time_us; wbc_time_us on the humanoid)."""
    lines = csv_text.strip().split("\n")
    header = lines[0].split(",")
    drop = {i for i, name in enumerate(header) if name in ("solve_time_us", "wbc_time_us")}
    return [",".join(c for i, c in enumerate(line.split(",")) if i not in drop) for line in lines]
