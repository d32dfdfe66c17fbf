"""The file-writing commands (plan, compare, capability, sweep, export-qp,
solve-qp) run by the steplab executable, and their files read back.

They run the `steplab` executable as a child process rather than the CLI
code in this process: `compare`, `capability` and `sweep` start their runs
by re-executing the running executable (/proc/self/exe, cli/main.h), which
in a Python process is the interpreter, and the CLI's SIGINT/SIGTERM
handlers would end the interpreter. The executable is the build tree's
(next to this build of the module), the installed one (<prefix>/bin), or
$STEPLAB_EXECUTABLE.
"""
import csv
import io
import json
import os
import subprocess
import tempfile

from . import _paths
from ._scenario import load_scenario
from ._steplab import InputError


class CommandError(RuntimeError):
    """A steplab command failed (exit status 1): its stderr is the message."""

    def __init__(self, message, returncode, stderr):
        super().__init__(message)
        self.returncode = returncode
        self.stderr = stderr


def steplab_executable():
    """Path of the steplab executable the commands run."""
    path = os.environ.get("STEPLAB_EXECUTABLE")
    if not path:
        if _paths.STEPLAB_EXECUTABLE:
            path = _paths.STEPLAB_EXECUTABLE
        else:
            here = os.path.dirname(os.path.abspath(__file__))
            path = os.path.normpath(os.path.join(here, _paths.STEPLAB_EXECUTABLE_RELATIVE))
    if not os.access(path, os.X_OK):
        raise RuntimeError("steplab executable not found at '%s' (set STEPLAB_EXECUTABLE)"
                           % path)
    return path


def _flag_args(flags, comma_lists=False):
    args = []
    for key, value in flags.items():
        if value is None or value is False:
            continue
        flag = "--" + key.replace("_", "-")
        if value is True:
            args.append(flag)
        elif isinstance(value, (list, tuple)):
            if comma_lists:
                args += [flag, ",".join(str(v) for v in value)]
            else:
                args += [flag] + [str(v) for v in value]
        else:
            args += [flag, str(value)]
    return args


def run_cli(args):
    """Runs `steplab ARGS...`; returns its stderr. Exit 2 raises
    steplab.InputError, any other failure CommandError, with its stderr."""
    proc = subprocess.run([steplab_executable()] + [str(a) for a in args],
                          stdin=subprocess.DEVNULL, capture_output=True, text=True)
    if proc.returncode == 2:
        raise InputError(proc.stderr.strip())
    if proc.returncode != 0:
        raise CommandError("steplab %s: exit status %d: %s"
                           % (args[0] if args else "", proc.returncode, proc.stderr.strip()),
                           proc.returncode, proc.stderr)
    return proc.stderr


def _number(text):
    try:
        return float(text)
    except ValueError:
        return None


def _read_csv(path):
    """A CSV file as {column: values}: numpy float arrays where every value
    is a number (or empty: nan), lists of str otherwise."""
    import numpy as np
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    columns = {}
    for j, name in enumerate(header):
        values = [r[j] if j < len(r) else "" for r in body]
        numbers = [_number(v) if v != "" else float("nan") for v in values]
        if all(n is not None for n in numbers):
            columns[name] = np.array(numbers, dtype=float)
        else:
            columns[name] = values
    return columns


def read_results(directory):
    """Every JSON, CSV and Markdown file under a result directory, parsed,
    keyed by its path relative to the directory ("runs/x/summary.json")."""
    files = {}
    for root, _, names in os.walk(directory):
        for name in sorted(names):
            path = os.path.join(root, name)
            rel = os.path.relpath(path, directory)
            if name.endswith(".json"):
                with open(path, encoding="utf-8") as f:
                    files[rel] = json.load(f)
            elif name.endswith(".csv"):
                files[rel] = _read_csv(path)
            elif name.endswith(".md"):
                with open(path, encoding="utf-8") as f:
                    files[rel] = f.read()
    return files


class _Workspace:
    """The output directory (given, or a temporary one removed afterwards)
    and the scenario files the command reads (a dict or text scenario is
    written to a temporary file named after it)."""

    def __init__(self, out):
        self._tmp = tempfile.TemporaryDirectory(prefix="steplab_py_")
        self.out = os.fspath(out) if out is not None else os.path.join(self._tmp.name, "out")

    def scenario_file(self, scenario, name="scenario"):
        if isinstance(scenario, (str, os.PathLike)) and "\n" not in os.fspath(scenario):
            return os.fspath(scenario)  # a path: the C++ loader checks it
        s = load_scenario(scenario, name)
        if s.path:
            return s.path
        path = os.path.join(self._tmp.name, os.path.basename(s.file) + ".yaml")
        with open(path, "w", encoding="utf-8") as f:
            f.write(s.text)
        return path

    def finish(self, keep):
        result = {"out": self.out if keep else None, "files": read_results(self.out)}
        self._tmp.cleanup()
        return result

    def abandon(self):
        self._tmp.cleanup()


def _command(args_of, out):
    ws = _Workspace(out)
    try:
        run_cli(args_of(ws) + ["--out", ws.out, "-q"])
        return ws.finish(keep=out is not None)
    except BaseException:
        ws.abandon()
        raise


def plan(scenario, out=None, timing=None):
    """`steplab plan`: {"out": dir or None, "files": {"plan.csv": ..., "plan.json": ...}}."""
    return _command(lambda ws: ["plan", ws.scenario_file(scenario)]
                    + _flag_args({"timing": timing}), out)


def compare(scenarios=None, out=None, **flags):
    """`steplab compare` (keywords: its flags, e.g. controllers=["dcm"],
    tails=["periodic"], plants=["ideal"], no_capability=True, no_figures=True,
    jobs=2). Returns {"out", "files"}: comparison.md, runs/*/summary.json, ..."""
    def args(ws):
        files = [ws.scenario_file(s, "scenario%d" % i) for i, s in enumerate(scenarios or [])]
        return ["compare"] + files + _flag_args(flags)
    return _command(args, out)


def capability(scenario, controller, direction, out=None, **flags):
    """`steplab capability`: {"out", "files": {"capability.json": ...}}."""
    return _command(lambda ws: ["capability", ws.scenario_file(scenario), "--controller",
                                controller, "--direction", str(direction)]
                    + _flag_args(flags), out)


def sweep(scenario, out=None, **flags):
    """`steplab sweep` (lists become comma-separated: forces=[0, 50, 100]):
    {"out", "files": {"sweep.csv": ..., "capability_map.csv": ..., ...}}."""
    return _command(lambda ws: ["sweep", ws.scenario_file(scenario)]
                    + _flag_args(flags, comma_lists=True), out)


def export_qp(scenario, controller, ticks, out=None, **flags):
    """`steplab export-qp` for ticks "A:B" (or a (A, B) pair): {"out",
    "files": {"export.json", "tick_NNNNNN.solution.json", ...}}; pass out= to
    keep the .mat files."""
    if isinstance(ticks, (tuple, list)):
        ticks = "%d:%d" % tuple(ticks)
    return _command(lambda ws: ["export-qp", ws.scenario_file(scenario), "--controller",
                                controller, "--ticks", ticks] + _flag_args(flags), out)


def solve_qp(paths, solver="auto", options=None, **flags):
    """`steplab solve-qp PATHS --json` with options {key: value}: the JSON."""
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    with tempfile.TemporaryDirectory(prefix="steplab_py_") as tmp:
        out = os.path.join(tmp, "solve.json")
        args = ["solve-qp"] + [os.fspath(p) for p in paths] + ["--solver", solver, "--json", out]
        for key, value in (options or {}).items():
            args += ["--option", "%s=%s" % (key, value)]
        run_cli(args + _flag_args(flags))
        with open(out, encoding="utf-8") as f:
            return json.load(f)
