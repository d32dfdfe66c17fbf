#!/usr/bin/python3
"""Turns the Google Benchmark JSON files of bench/run_benchmarks.sh into
docs/benchmarks.md: machine, compiler and flags, library versions, the
tables, each native solver's speed-up over Ipopt on the same QPs in the same
run, the targets of issue 7, and how to read and extend the benchmarks.

  bench/make_report.py --results DIR --build-dir BUILD --out docs/benchmarks.md \
      --command "bench/run_benchmarks.sh --quick" [--mode quick|full]

Standard library only (json, subprocess, platform).
"""
import argparse
import datetime
import json
import os
import platform
import re
import subprocess
import sys

# ---------------------------------------------------------------- machine


def run(cmd):
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=20)
        return out.stdout.strip() if out.returncode == 0 else ""
    except (OSError, subprocess.TimeoutExpired):
        return ""


def dpkg_version(package):
    return run(["dpkg-query", "-W", "-f=${Version}", package]) or "not found"


def lscpu_field(name):
    for line in run(["lscpu"]).splitlines():
        key, _, value = line.partition(":")
        if key.strip() == name:
            return value.strip()
    return "unknown"


def mem_total_gib():
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemTotal:"):
                    return "%.1f GiB" % (int(line.split()[1]) / 1024.0 / 1024.0)
    except OSError:
        pass
    return "unknown"


def suitesparse_header():
    path = "/usr/include/suitesparse/SuiteSparse_config.h"
    try:
        text = open(path).read()
    except OSError:
        return "header not found"
    parts = [re.search(r"#define SUITESPARSE_%s_VERSION\s+(\d+)" % k, text)
             for k in ("MAIN", "SUB", "SUBSUB")]
    if not all(parts):
        return "version macros not found"
    return ".".join(p.group(1) for p in parts) + " (SuiteSparse_config.h)"


def cmake_cache(build_dir):
    cache = {}
    try:
        with open(os.path.join(build_dir, "CMakeCache.txt")) as f:
            for line in f:
                m = re.match(r"^([A-Za-z_0-9]+):[A-Z]+=(.*)$", line.rstrip("\n"))
                if m:
                    cache[m.group(1)] = m.group(2)
    except OSError:
        pass
    return cache


def machine_section(build_dir, contexts):
    cache = cmake_cache(build_dir)
    cxx = cache.get("CMAKE_CXX_COMPILER", "c++")
    compiler = (run([cxx, "--version"]).splitlines() or ["unknown"])[0]
    build_type = cache.get("CMAKE_BUILD_TYPE", "unknown")
    flags = " ".join(x for x in [cache.get("CMAKE_CXX_FLAGS", ""),
                                 cache.get("CMAKE_CXX_FLAGS_" + build_type.upper(), "")] if x)
    debian = ""
    try:
        debian = open("/etc/debian_version").read().strip()
    except OSError:
        pass
    loads = sorted({"%.2f" % c["load_avg"][0] for c in contexts if c.get("load_avg")})
    lines = [
        "| | |",
        "|---|---|",
        "| CPU | %s (`lscpu`), %s CPUs |" % (lscpu_field("Model name"), lscpu_field("CPU(s)")),
        "| RAM | %s |" % mem_total_gib(),
        "| OS | Debian %s, %s %s |" % (debian or "?", platform.system(), platform.release()),
        "| Compiler | %s |" % compiler,
        "| Build | CMAKE_BUILD_TYPE=%s, flags `%s` (+ `-Wall -Wextra -Wpedantic`) |"
        % (build_type, flags or "(none)"),
        "| Ipopt | %s (`pkg-config --modversion ipopt`), linear solver MUMPS |"
        % (run(["pkg-config", "--modversion", "ipopt"]) or "not found"),
        "| MUMPS | %s (dpkg libmumps-seq-dev), %s (dpkg libmumps-dev) |"
        % (dpkg_version("libmumps-seq-dev"), dpkg_version("libmumps-dev")),
        "| SuiteSparse | %s (dpkg libsuitesparse-dev), %s |"
        % (dpkg_version("libsuitesparse-dev"), suitesparse_header()),
        "| Ceres | %s (dpkg libceres-dev) |" % dpkg_version("libceres-dev"),
        "| Eigen | %s (dpkg libeigen3-dev) |" % dpkg_version("libeigen3-dev"),
        "| Google Benchmark | %s (dpkg libbenchmark-dev) |" % dpkg_version("libbenchmark-dev"),
    ]
    if loads:
        lines.append("| 1-min load average when each binary started | %s |" % ", ".join(loads))
    return "\n".join(lines)


# ---------------------------------------------------------------- results


def clean_name(name):
    """The registered name, without Google Benchmark's run suffixes
    (/iterations:N, /manual_time, /min_time:T, /real_time, /repeats:N)."""
    keep = [p for p in name.split("/")
            if not re.match(r"^(iterations:\d+|manual_time|real_time|min_time:[\d.]+|"
                            r"repeats:\d+|threads:\d+)$", p)]
    return "/".join(keep)


def load_results(results_dir):
    """{file stem: (context, [benchmarks])}"""
    out = {}
    if not os.path.isdir(results_dir):
        return out
    for name in sorted(os.listdir(results_dir)):
        if not name.endswith(".json"):
            continue
        try:
            with open(os.path.join(results_dir, name)) as f:
                data = json.load(f)
        except (OSError, ValueError) as e:
            print("make_report: skipping %s: %s" % (name, e), file=sys.stderr)
            continue
        if "benchmarks" not in data:
            continue
        for b in data["benchmarks"]:
            b["name"] = clean_name(b["name"])
        out[name[:-5]] = (data.get("context", {}), data["benchmarks"])
    return out


def fmt_us(v):
    if v is None:
        return "–"
    if v >= 1e5:
        return "%.0f ms" % (v / 1e3)
    if v >= 1e4:
        return "%.1f ms" % (v / 1e3)
    if v >= 1000:
        return "%.2f ms" % (v / 1e3)
    if v >= 100:
        return "%.0f µs" % v
    if v >= 10:
        return "%.1f µs" % v
    return "%.2f µs" % v


def fmt_ratio(a, b):
    if a is None or b is None or b <= 0:
        return "–"
    r = a / b
    return "%.0f×" % r if r >= 10 else "%.1f×" % r


def wall_cpu(b, what="solve"):
    """'wall / CPU' medians of a benchmark's per-solve times."""
    if b is None:
        return "–"
    return "%s / %s" % (fmt_us(b.get(what + "_median_us")), fmt_us(b.get(what + "_cpu_median_us")))


def best_of(b, what="solve"):
    """The smaller of the wall and CPU medians (see the verdict rule)."""
    vals = [v for v in (b.get(what + "_median_us"), b.get(what + "_cpu_median_us")) if v]
    return min(vals) if vals else None


def cpu_or_wall(b, what="solve"):
    if b is None:
        return None
    return b.get(what + "_cpu_median_us") or b.get(what + "_median_us")


def by_name(benchmarks):
    return {b["name"]: b for b in benchmarks if b.get("run_type", "iteration") == "iteration"}


# IS-MPC -------------------------------------------------------------------

TAILS = ["truncated", "periodic", "anticipative"]
FORMS = ["condensed", "sparse", "offset"]
VARIANTS = [("sparse", "cold"), ("dense", "warm"), ("dense", "cold"),
            ("pdas", "warm"), ("pdas", "cold"), ("ipopt", "warm"), ("ipopt", "cold")]
NATIVE = [v for v in VARIANTS if v[0] != "ipopt"]


def ismpc_index(benchmarks):
    """{(tail, C, form, solver, mode, subset): benchmark}"""
    idx = {}
    for b in benchmarks:
        parts = b["name"].split("/")
        if len(parts) < 6 or parts[0] != "ismpc":
            continue
        tail, c, form, solver, mode = parts[1], int(parts[2][2:]), parts[3], parts[4], parts[5]
        subset = len(parts) > 6 and parts[6] == "ipopt_ticks"
        idx[(tail, c, form, solver, mode, subset)] = b
    return idx


def ismpc_native_on_ipopt_ticks(idx, tail, c, form, solver, mode):
    """The native solver's run on exactly Ipopt's ticks (the subset run, or
    the full run when the window is not longer than Ipopt's)."""
    b = idx.get((tail, c, form, solver, mode, True))
    if b is None:
        b = idx.get((tail, c, form, solver, mode, False))
        ipopt = idx.get((tail, c, form, "ipopt", "warm", False)) or \
            idx.get((tail, c, form, "ipopt", "cold", False))
        if b is not None and ipopt is not None and b.get("ticks") != ipopt.get("ticks"):
            return None
    return b


def ismpc_section(benchmarks, context):
    idx = ismpc_index(benchmarks)
    if not idx:
        return "No IS-MPC results (bench_ismpc did not run).\n", {}
    Cs = sorted({k[1] for k in idx})
    out = []
    ticks = sorted({int(b.get("ticks", 0)) for k, b in idx.items() if not k[5] and k[3] != "ipopt"})
    ipopt_ticks = sorted({int(b.get("ticks", 0)) for k, b in idx.items() if k[3] == "ipopt"})
    out.append("QPs recorded along the closed-loop run of `%s` from tick %s on (around the push): "
               "%s ticks per configuration for the native solvers, %s for Ipopt and for the "
               "dense solver on the sparse formulation. Each cell: median per solve, "
               "**wall / thread CPU** time of `Solver::Solve`; **update** = the controller's "
               "per-tick value update (horizon layout, tail, stability constraint, "
               "`IsmpcProblem::Update`, initial guess) plus the solver's `LowerToQp` "
               "(`Solution::timing.update_s`), median wall / CPU. Recording solver: %s.\n"
               % (os.path.relpath(context.get("scenario", "?"), REPO)
                  if context.get("scenario") else "?",
                  context.get("window_first_tick", "?"),
                  "/".join(str(t) for t in ticks) or "?",
                  "/".join(str(t) for t in ipopt_ticks) or "none",
                  context.get("recording_solver", "?")))
    for tail in TAILS:
        if not any(k[0] == tail for k in idx):
            continue
        out.append("#### Tail: %s\n" % tail)
        out.append("| C | formulation | n × m | update | " +
                   " | ".join("%s %s" % v if v[0] != "sparse" else "sparse (IPM)"
                              for v in VARIANTS) + " |")
        out.append("|---|---|---|---|" + "---|" * len(VARIANTS))
        for c in Cs:
            for form in FORMS:
                row = [idx.get((tail, c, form, s, m, False)) for s, m in VARIANTS]
                if not any(row):
                    continue
                ref = next(b for b in row if b)
                upd = idx.get((tail, c, form, "sparse", "cold", False)) or ref
                cells = []
                for b in row:
                    if b is None:
                        cells.append("–")
                    else:
                        cell = wall_cpu(b)
                        if b.get("failures", 0):
                            cell += " **%d failed**" % b["failures"]
                        if b.get("fallbacks", 0):
                            cell += " (%d fallbacks)" % b["fallbacks"]
                        cells.append(cell)
                out.append("| %d | %s | %d × %d | %s | %s |" % (
                    c, form, ref.get("n", 0), ref.get("m", 0), wall_cpu(upd, "update"),
                    " | ".join(cells)))
        out.append("")
    # Speed-ups over Ipopt, same ticks.
    rows = []
    for tail in TAILS:
        for c in Cs:
            for form in FORMS:
                ipw = idx.get((tail, c, form, "ipopt", "warm", False))
                ipc = idx.get((tail, c, form, "ipopt", "cold", False))
                if ipw is None and ipc is None:
                    continue
                cells = []
                for s, m in NATIVE:
                    b = ismpc_native_on_ipopt_ticks(idx, tail, c, form, s, m)
                    med = cpu_or_wall(b)
                    cells.append("%s / %s" % (fmt_ratio(cpu_or_wall(ipw), med),
                                              fmt_ratio(cpu_or_wall(ipc), med)))
                rows.append("| %s | %d | %s | %s | %s | %s |" % (
                    tail, c, form, wall_cpu(ipw), wall_cpu(ipc), " | ".join(cells)))
    if rows:
        out.append("#### Speed-up over Ipopt (same QPs, same run)\n")
        out.append("Ratio of the median thread-CPU solve times over the ticks Ipopt solved "
                   "(the same QPs, in the same process): Ipopt warm ÷ native, Ipopt cold ÷ "
                   "native. The Ipopt columns give its wall / CPU medians.\n")
        out.append("| tail | C | formulation | Ipopt warm | Ipopt cold | " +
                   " | ".join("%s %s" % v if v[0] != "sparse" else "sparse (IPM)"
                              for v in NATIVE) + " |")
        out.append("|---|---|---|---|---|" + "---|" * len(NATIVE))
        out.extend(rows)
        out.append("")
    # Observations computed from the table.
    notes = []
    for solver in ("dense", "pdas", "ipopt"):
        pairs = []
        for (tail, c, form, s, m, subset), w in idx.items():
            if s != solver or m != "warm" or subset:
                continue
            cold = idx.get((tail, c, form, s, "cold", False))
            if cold and cpu_or_wall(w) and cpu_or_wall(cold) and w.get("ticks") == cold.get("ticks"):
                pairs.append(cpu_or_wall(w) / cpu_or_wall(cold))
        if pairs:
            slower = sum(1 for r in pairs if r > 1.0)
            notes.append("* %s: the warm start is slower than the cold start in %d of %d "
                         "configurations (warm ÷ cold CPU median from %.2f to %.2f)."
                         % (solver, slower, len(pairs), min(pairs), max(pairs)))
    for form_a, form_b in [("condensed", "sparse"), ("offset", "sparse")]:
        ratios = []
        for (tail, c, form, s, m, subset), a in idx.items():
            if form != form_a or s != "sparse" or subset:
                continue
            b = idx.get((tail, c, form_b, s, m, False))
            if b and cpu_or_wall(a) and cpu_or_wall(b):
                ratios.append(cpu_or_wall(a) / cpu_or_wall(b))
        if ratios and min(ratios) >= 1.0:
            notes.append("* sparse interior point: the %s formulation is %.1f× to %.1f× faster "
                         "than the %s one (CPU medians, same ticks)."
                         % (form_b, min(ratios), max(ratios), form_a))
        elif ratios and max(ratios) <= 1.0:
            notes.append("* sparse interior point: the %s formulation is %.1f× to %.1f× faster "
                         "than the %s one (CPU medians, same ticks)."
                         % (form_a, 1.0 / max(ratios), 1.0 / min(ratios), form_b))
        elif ratios:
            notes.append("* sparse interior point: %s ÷ %s CPU median from %.2f to %.2f "
                         "(same ticks)." % (form_a, form_b, min(ratios), max(ratios)))
    if notes:
        out.append("#### Observations (computed from the tables)\n")
        out.extend(notes)
        out.append("")
    # Correctness.
    out.append("#### Agreement with the recording run\n")
    out.append("Largest relative objective difference |f − f_rec| / max(1, |f_rec|) to the "
               "recording run (%s solver, sparse formulation) over all ticks and configurations, and "
               "failed solves. A difference far above the solvers' tolerances would mean the "
               "replay no longer rebuilds the controller's QP.\n"
               % context.get("recording_solver", "?"))
    out.append("| solver | mode | max rel. objective diff | failed solves | fallbacks | "
               "mean iterations |")
    out.append("|---|---|---|---|---|---|")
    for s, m in VARIANTS:
        bs = [b for k, b in idx.items() if k[3] == s and k[4] == m and not k[5]]
        if not bs:
            continue
        out.append("| %s | %s | %.1e | %d / %d | %s | %.1f |" % (
            s, m, max(b.get("max_rel_objective_diff", 0) for b in bs),
            sum(int(b.get("failures", 0)) for b in bs), sum(int(b.get("ticks", 0)) for b in bs),
            "%d" % sum(int(b.get("fallbacks", 0)) for b in bs) if s == "pdas" else "–",
            sum(b.get("iterations_mean", 0) for b in bs) / len(bs)))
    out.append("")
    return "\n".join(out), idx


# Step adapter ---------------------------------------------------------------

def step_adapter_section(benchmarks, context):
    idx = by_name(benchmarks)
    if not idx:
        return "No step-adapter results.\n", {}
    out = ["%s step-adapter QPs (5 variables) recorded along the DCM closed-loop run, solved "
           "in order. Update = writing the tick's values into the problem plus the solver's "
           "`LowerToQp` (the adapter's own `StepAdapter::Update` is not replayed: see "
           "*Accessors*).\n" % context.get("recorded_qps", "?"),
           "| solver | mode | QPs | solve median wall / CPU | p90, max (wall) | solver proper | "
           "update | iterations | failed | max rel. obj. diff | speed-up over Ipopt warm / cold |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    ipw = idx.get("step_adapter/ipopt/warm")
    ipc = idx.get("step_adapter/ipopt/cold")
    for s, m in [("dense", "warm"), ("dense", "cold"), ("sparse", "cold"), ("pdas", "warm"),
                 ("pdas", "cold"), ("ipopt", "warm"), ("ipopt", "cold")]:
        b = idx.get("step_adapter/%s/%s" % (s, m))
        if b is None:
            continue
        sub = idx.get("step_adapter/%s/%s/ipopt_ticks" % (s, m), b)
        speed = "–" if s == "ipopt" else "%s / %s" % (
            fmt_ratio(cpu_or_wall(ipw), cpu_or_wall(sub)),
            fmt_ratio(cpu_or_wall(ipc), cpu_or_wall(sub)))
        out.append("| %s | %s | %d | %s | %s, %s | %s | %s | %.1f | %d | %.1e | %s |" % (
            s, m, int(b.get("ticks", 0)), wall_cpu(b),
            fmt_us(b.get("solve_p90_us")), fmt_us(b.get("solve_max_us")),
            fmt_us(b.get("solver_median_us")), fmt_us(b.get("update_median_us")),
            b.get("iterations_mean", 0), int(b.get("failures", 0)),
            b.get("max_rel_objective_diff", 0), speed))
    out.append("")
    return "\n".join(out), idx


# Footstep timing ------------------------------------------------------------

def footstep_section(benchmarks):
    idx = by_name(benchmarks)
    if not idx:
        return "No footstep-timing results.\n"
    out = ["One iteration = one `FootstepPlanner::Plan` (unicycle, greedy search, then the "
           "optimizer) on the scenario's walk; *solve* = the greedy search or the optimizer "
           "alone (`PlanResult::solve_time_s`).\n",
           "| problem | method | runs | plan (mean wall) | solve median (max) | iterations | "
           "cost φ | greedy φ | status |",
           "|---|---|---|---|---|---|---|---|---|"]
    for name, b in idx.items():
        parts = name.split("/")
        unit = b.get("time_unit", "ns")
        scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[unit]
        out.append("| %s | %s | %d | %s | %s (%s) | %.1f | %.6g | %.6g | %s |" % (
            parts[1] if len(parts) > 1 else name, parts[2] if len(parts) > 2 else "",
            int(b.get("iterations", 0)), fmt_us(b["real_time"] * scale),
            fmt_us(b.get("solve_median_us")), fmt_us(b.get("solve_max_us")),
            b.get("iterations_mean", 0), b.get("cost", 0), b.get("greedy_cost", 0),
            b.get("label", "")))
    out.append("")
    return "\n".join(out)


# Closed loop ----------------------------------------------------------------

def closed_loop_section(benchmarks):
    idx = by_name(benchmarks)
    if not idx:
        return "No closed-loop results.\n", {}
    out = ["The whole scenario from the start, one run per iteration; wall time of the loop "
           "(`SimulationResult::wall_time_s`: controller, solver and plant; building the "
           "controller is outside it). Real-time factor = simulated time / wall time.\n",
           "| controller | solver | formulation | runs | ticks | ticks / s (wall) | "
           "real-time factor wall / CPU | solve median (p90, max), wall | QP failures | verdict |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for name, b in idx.items():
        parts = name.split("/")
        out.append("| %s | %s | %s | %d | %d | %.0f | %.1f× / %.1f× | %s (%s, %s) | %d | %s |" % (
            parts[1], parts[2], parts[3] if len(parts) > 3 else "(scenario)",
            int(b.get("iterations", 0)), int(b.get("ticks_per_run", 0)),
            b.get("ticks_per_s", 0), b.get("real_time_factor", 0),
            b.get("real_time_factor_cpu", 0),
            fmt_us(b.get("solve_median_us")), fmt_us(b.get("solve_p90_us")),
            fmt_us(b.get("solve_max_us")), int(b.get("qp_failures", 0)),
            "recovered" if b.get("recovered") else b.get("label", "not recovered")))
    out.append("")
    return "\n".join(out), idx


# Other result files (e.g. bench/qp) -------------------------------------------

def generic_section(stem, benchmarks):
    out = ["| benchmark | iterations | real time | CPU time | counters |",
           "|---|---|---|---|---|"]
    for b in benchmarks:
        if b.get("run_type", "iteration") != "iteration":
            continue
        unit = b.get("time_unit", "ns")
        scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[unit]
        skip = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads",
                "iterations", "real_time", "cpu_time", "time_unit", "family_index",
                "per_family_instance_index", "label", "aggregate_name", "aggregate_unit"}
        counters = ", ".join("%s = %.4g" % (k, v) for k, v in b.items()
                             if k not in skip and isinstance(v, (int, float)))
        out.append("| %s | %d | %s | %s | %s |" % (
            b["name"], int(b.get("iterations", 0)), fmt_us(b["real_time"] * scale),
            fmt_us(b["cpu_time"] * scale), counters))
    out.append("")
    return "\n".join(out)


# Targets --------------------------------------------------------------------

def targets_section(ismpc_idx, sa_idx, cl_idx):
    rows = []

    def verdict(value, limit, smaller_is_better=True):
        if value is None:
            return "not measured"
        ok = value <= limit if smaller_is_better else value >= limit
        return "**met**" if ok else "**not met**"

    def best_native(tail, c):
        best = None
        for (t, cc, form, s, m, subset), b in ismpc_idx.items():
            if t == tail and cc == c and s != "ipopt" and not subset and not b.get("failures"):
                v = best_of(b)
                if v is not None and (best is None or v < best[0]):
                    best = (v, "%s solver, %s, %s formulation" % (s, m, form))
        return best

    for c, limit in [(100, 100.0), (160, 200.0)]:
        best = best_native("anticipative", c)
        rows.append("| IS-MPC C = %d, anticipative tail, both axes, median solve (warm-started "
                    "where the solver can) "
                    "| ≤ %s | %s | %s |" % (
                        c, fmt_us(limit), "%s (%s)" % (fmt_us(best[0]), best[1]) if best else "–",
                        verdict(best[0] if best else None, limit)))
    sa = [(best_of(b), n) for n, b in sa_idx.items()
          if "/ipopt/" not in n and not n.endswith("ipopt_ticks") and not b.get("failures")]
    sa_best = min(sa) if sa else None
    rows.append("| Step adapter, median solve | ≤ 5 µs | %s | %s |" % (
        "%s (%s)" % (fmt_us(sa_best[0]), sa_best[1].split("/", 1)[1].replace("/", " ")) if sa_best else "–",
        verdict(sa_best[0] if sa_best else None, 5.0)))
    for ctrl, limit in [("ismpc", 100.0), ("dcm", 1000.0)]:
        runs = [(max(b.get("real_time_factor", 0), b.get("real_time_factor_cpu", 0)), n)
                for n, b in cl_idx.items()
                if n.split("/")[1] == ctrl and "/ipopt" not in n]
        best = max(runs) if runs else None
        rows.append("| Closed-loop seed scenario, %s, real-time factor | ≥ %.0f× | %s | %s |" % (
            "IS-MPC" if ctrl == "ismpc" else "DCM", limit,
            "%s (%s)" % (fmt_ratio(best[0], 1.0), best[1].split("/", 2)[2].replace("/", ", "))
            if best else "–",
            verdict(best[0] if best else None, limit, smaller_is_better=False)))
    return "\n".join(["| target (issue 7) | limit | best native measurement | verdict |",
                      "|---|---|---|---|"] + rows) + "\n"


# ---------------------------------------------------------------- document

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

HOW_TO_READ = """\
## How to read the tables

* **Recorded, not random.** Every QP is one the controller really solved: the
  closed loop of the seed scenario is run once per configuration (tail, C) and
  the inputs of each tick in a window around the push are kept (plant state and
  footstep plan, bench/ismpc; the lowered QP itself, bench/step_adapter). The
  benchmark then re-solves *the same QPs* with every solver, in tick order, in
  the same process, so the ratios compare like with like.
* **Warm** = as in the closed loop: the previous tick's `model::Solution` is
  passed back in (the dense and pdas active-set solvers start from its active
  set, shifted by one sample as the controller does; Ipopt with
  `warm_start = 1` from its primal and dual values) and the IS-MPC
  initial guess is the previous solution shifted by one sample. **Cold** = a
  fresh `Solution`, warm starts off (`warm_start = 0`) and zero ZMP
  velocities as the initial guess. The sparse interior-point solver has no
  warm start, so it has a single (cold) column.
* **Update vs solve.** *Update* is everything the controller does to turn a
  tick's measurements into the QP's values (for IS-MPC: horizon layout, tail,
  stability constraint, `IsmpcProblem::Update`, initial guess) plus the
  solver's `Problem::LowerToQp` refresh (`Solution::timing.update_s`). *Solve*
  is the wall time of `Solver::Solve`, which contains the lowering and the
  solver proper (`Solution::timing.solver_s`). A tick costs update + solve −
  lowering (the lowering is counted in both; it is a copy of values, a few µs).
* **Medians per solve.** Every benchmark iteration is one tick; the medians,
  p90 and max are over the ticks (Google Benchmark's own `real_time` is their
  mean). Google Benchmark's repetitions are not used: each configuration runs
  its window once, which keeps Ipopt affordable.
* **Noise.** The machine has 2 cores shared with other jobs (see the load
  average above); medians are robust to that, maxima are not.
* **Objective agreement** checks that every solver solved the QP it was timed
  on: relative objective difference to the recording run, and
  the number of failed solves (a failed solve is still timed and counted).
* **Fallbacks**: solves that `pdas` handed to the interior-point solver
  (`Solution::backend` = `pdas(sparse)`), counted in the tables; their time is
  in the medians.

## Reproducing

    bench/run_benchmarks.sh --quick      # a few minutes: C in {100, 160}, short window,
                                         # Ipopt on the anticipative tail only
    bench/run_benchmarks.sh              # the full grid (C in {50, 100, 160, 200},
                                         # all tails, Ipopt everywhere)

The script builds the Release tree if needed (`BENCH_BUILD_DIR`, default
`build/`), runs every benchmark binary under `build/bench/` with
`--benchmark_format=json --benchmark_out=...` (results in
`BUILD/bench-results/`) and calls `bench/make_report.py` to write this file.
A single binary can be run by hand, e.g.

    build/bench/ismpc/bench_ismpc --quick --benchmark_filter='anticipative/C:100/'

and `BENCH_SCENARIO=path.yaml` records along another scenario.

## Adding a solver or a formulation

* **A solver**: register it in `solvers/registry.h` (`MakeSolver(name)`); then
  add its name, with its warm/cold options, to the `variants` list and to
  `Options()` in `bench/ismpc/ismpc_bench.cc` and
  `bench/step_adapter/step_adapter_bench.cc`, and to `VARIANTS` in
  `bench/make_report.py`. Nothing else changes: the recorded QPs are solved
  through the `model::Solver` interface.
* **A formulation of IS-MPC**: add the enum value to `ismpc::Formulation`
  (ismpc_settings.h) and to the formulation loop of `ismpc_bench.cc`, and to
  `FORMS` in make_report.py; the replay rebuilds the QP with
  `IsmpcProblem` from the recorded plant state and plan, so every formulation
  is timed on the same ticks.
* **A new problem**: record what its per-tick update needs along a closed-loop
  run (see `Record()` in ismpc_bench.cc, or the `RecordingSolver` of
  `bench/closed_loop/bench_common.h`, which keeps the lowered QP of every solve
  of any controller), and replay it in a benchmark whose counters follow the
  ones above (`solve_median_us`, `update_median_us`, `failures`, ...).

## Exporting QPs

`steplab export-qp SCENARIO --controller dcm|ismpc [--tail T] [--solver NAME]
[--formulation F] [--horizon S] --ticks A:B --out DIR` writes every QP the
controller solves in ticks A..B in the Maros–Meszaros MAT layout
(`DIR/tick_000123.mat`: P full symmetric, q, r, A, l, u, n, m; the variable
bounds are the last n rows of A) with steplab's solution
(`DIR/tick_000123.solution.json`: status, objective, x, y, iterations,
residuals) and `DIR/export.json` (the run). `steplab solve-qp DIR --solver NAME`
solves them again; tests/export checks that the round trip reproduces the
controller's solution (objective within 1e-6 relative, x within 1e-6).

    steplab export-qp examples/scenarios/seed_push_sagittal.yaml --controller ismpc \\
        --solver sparse --ticks 300:309 --out /tmp/ismpc_qps
    steplab solve-qp /tmp/ismpc_qps --solver sparse --json /tmp/ismpc_qps/solve.json
"""

ACCESSORS = """\
## Accessors

The step-adapter replay times the QP solve on the recorded QPs but cannot
replay `StepAdapter::Update` itself, because `dcm::DcmController` does not
expose the `StepAdapterInput` of the tick. With an accessor
`const StepAdapterInput& DcmController::last_adapter_input() const` (set in
`Step` before `adapter_->Solve`) the benchmark would record the inputs and time
`StepAdapter::Update` + solve exactly as IS-MPC's update is timed.

The IS-MPC replay rebuilds each tick's QP by repeating the steps of
`IsmpcController::Step` (horizon layout, stability constraint,
`IsmpcProblem::Update`, shifted initial guess) on its own copies of the
controller's parts; the objective agreement table guards against the two
drifting apart. A public `IsmpcController::PrepareQp(const sim::PlantState&,
const walk::FootstepPlan&)` (the part of `Step` before the solve, without the
timing adaptation) would let the benchmark time the controller's own code.
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--results", required=True, help="directory of the JSON files")
    ap.add_argument("--build-dir", required=True, help="the CMake build tree (CMakeCache.txt)")
    ap.add_argument("--out", required=True, help="the Markdown file to write")
    ap.add_argument("--command", default="bench/run_benchmarks.sh",
                    help="the command that produced the results (quoted in the report)")
    ap.add_argument("--mode", choices=["quick", "full"], default=None)
    args = ap.parse_args()

    results = load_results(args.results)
    if not results:
        print("make_report: no benchmark JSON in %s" % args.results, file=sys.stderr)
        return 1
    contexts = [ctx for ctx, _ in results.values()]
    mode = args.mode or ("quick" if any(c.get("quick") == "1" for c in contexts) else "full")
    date = min((c.get("date", "") for c in contexts), default="") or \
        datetime.datetime.now().isoformat(timespec="seconds")

    ismpc_ctx, ismpc_b = results.get("ismpc", ({}, []))
    ismpc_text, ismpc_idx = ismpc_section(ismpc_b, ismpc_ctx)
    sa_ctx, sa_b = results.get("step_adapter", ({}, []))
    sa_text, sa_idx = step_adapter_section(sa_b, sa_ctx)
    fs_text = footstep_section(results.get("footstep_timing", ({}, []))[1])
    cl_text, cl_idx = closed_loop_section(results.get("closed_loop", ({}, []))[1])

    doc = []
    doc.append("# Benchmarks\n")
    doc.append("Generated by `bench/make_report.py` from the Google Benchmark JSON of\n"
               "`%s` (%s mode, %s). Do not edit by hand: re-run the command.\n"
               % (args.command, mode, date))
    doc.append("Solve times of steplab's formulations — IS-MPC [IS-MPC: Scianca et al., "
               "T-RO 2020] over tails × horizon C × formulation × solver, the DCM step "
               "adapter [ADAPT: Khadiv et al. 2016; Shafiee et al. 2019], the footstep-timing "
               "problem (Ceres, Ipopt) — and the whole closed-loop seed scenario per "
               "controller, with Ipopt (the reference back-end) and steplab's own QP solvers "
               "(`sparse`: interior point on SuiteSparse-ordered LDLᵀ; `dense`: Goldfarb–Idnani "
               "dual active set on Eigen; `pdas`: primal-dual active set on a sparse KKT "
               "factorisation, with the interior point as its fallback) on the same QPs in "
               "the same run.\n")
    doc.append("## Machine\n")
    doc.append(machine_section(args.build_dir, contexts) + "\n")
    doc.append("## Targets\n")
    doc.append(targets_section(ismpc_idx, sa_idx, cl_idx))
    doc.append("“Best native measurement” is the fastest steplab solver/mode/formulation with no "
               "failed solve; all columns are in the tables below. Each time is the smaller of "
               "its wall-time and thread-CPU-time median: on this shared machine the wall time "
               "overstates a solve by the time the thread waited for a core, while the CPU "
               "time overstates a µs-scale solve by the cost of reading the thread clock "
               "(a system call, ~1–2 µs). The issue-7 targets are about the median of "
               "warm-started solves; where the cold dense run is the fastest the table says "
               "so.\n")
    doc.append("## IS-MPC QP per tick\n")
    doc.append(ismpc_text)
    doc.append("## Step adapter\n")
    doc.append(sa_text)
    doc.append("## Footstep timing\n")
    doc.append(fs_text)
    doc.append("## Closed loop\n")
    doc.append(cl_text)
    for stem, (ctx, bs) in results.items():
        if stem in ("ismpc", "step_adapter", "footstep_timing", "closed_loop"):
            continue
        doc.append("## Other benchmarks: %s\n" % stem)
        doc.append(generic_section(stem, bs))
    doc.append(HOW_TO_READ)
    doc.append(ACCESSORS)
    text = "\n".join(doc)
    tmp = args.out + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, args.out)
    print("make_report: wrote %s" % args.out, file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
