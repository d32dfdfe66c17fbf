"""Helpers of the figure-script tests: the scripts' paths, running them, and
the synthetic run directories of make_run.py."""
import csv
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
CLI = os.path.join(HERE, "..", "..", "formulations", "cli")
PLOT_ROBOT = os.path.join(CLI, "plot_robot.py")
PLOT_PLANTS = os.path.join(CLI, "plot_plants.py")
MAKE_RUN = os.path.join(HERE, "make_run.py")


def run(script, *args):
    """Runs a script under this interpreter; returns the CompletedProcess."""
    return subprocess.run([sys.executable, script, *map(str, args)], capture_output=True,
                          text=True, timeout=900)


def make_run(out, *args):
    """A synthetic run directory at out (make_run.py's options in args)."""
    p = run(MAKE_RUN, "--out", out, *args)
    assert p.returncode == 0, p.stderr
    return str(out)


def copy_run(src, dst):
    shutil.copytree(src, dst)
    return str(dst)


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def write_rows(path, rows):
    with open(path, "w", newline="") as f:
        csv.writer(f, lineterminator="\n").writerows(rows)


def log_columns(run_dir):
    """log.csv as {column: [str]}."""
    rows = read_rows(os.path.join(run_dir, "log.csv"))
    return {c: [r[k] for r in rows[1:]] for k, c in enumerate(rows[0])}


def listing(d):
    """Every path under d, relative, sorted (to check that nothing was written)."""
    out = []
    for root, dirs, files in os.walk(d):
        for n in dirs + files:
            out.append(os.path.relpath(os.path.join(root, n), d))
    return sorted(out)
