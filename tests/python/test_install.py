"""`cmake --install` gives an importable package: the module and its
files under <prefix>/lib/python3/dist-packages, the commands finding
<prefix>/bin/steplab, used with PYTHONPATH set there (no build tree)."""
import os
import subprocess
import sys

import pytest

from conftest import SAGITTAL

SCRIPT = r"""
import os, sys, steplab
prefix = sys.argv[1]
assert steplab.__file__.startswith(prefix), steplab.__file__
exe = steplab.steplab_executable()
assert exe == os.path.join(prefix, "bin", "steplab"), exe
r = steplab.simulate(sys.argv[2], "dcm")
assert r.summary["recovered"] in (True, False)
p = steplab.plan(sys.argv[2])
assert p["files"]["plan.json"]["footsteps"] > 2
print("installed steplab", steplab.__version__, "ok")
"""


def test_installed_prefix_imports_and_runs(tmp_path):
    binary_dir = os.environ.get("STEPLAB_BINARY_DIR")
    if not binary_dir:
        pytest.skip("STEPLAB_BINARY_DIR not set (ctest sets it)")
    prefix = str(tmp_path / "prefix")
    proc = subprocess.run(["cmake", "--install", binary_dir, "--prefix", prefix],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    site = os.path.join(prefix, "lib", "python3", "dist-packages")
    assert os.path.isdir(os.path.join(site, "steplab"))
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "STEPLAB_EXECUTABLE")}
    env["PYTHONPATH"] = site
    proc = subprocess.run([sys.executable, "-c", SCRIPT, prefix, SAGITTAL], capture_output=True,
                          text=True, env=env, cwd=str(tmp_path))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "ok" in proc.stdout
