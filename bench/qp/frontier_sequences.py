#!/usr/bin/python3
"""steplab's solvers on the QP sequences of issue #21 (docs/solver-frontier.md).

Exports the IS-MPC QPs of ticks 250-449 of the seed's sagittal push
(`steplab export-qp examples/scenarios/seed_push_sagittal.yaml --controller ismpc
--tail anticipative --formulation F --horizon H --ticks 250:449`) for
F in offset, condensed, sparse and H in 1.0, 1.6 s (C = 100, 160), then solves
each sequence with each native solver: warm (one solver, the files as a chain in
tick order, each warm-started from the previous solution: `solve-qp --warm`) and
cold (a fresh solver per file). An answer counts as right only when it is within
1e-6 relative of the optimum found, cold and to 1e-6, by another algorithm: the
sparse interior point's for pdas and dense, the dense active set's for sparse
(Ipopt does not reach 1e-6 on these QPs: dual residual ~4e-4 at its defaults;
at 1e-9 the native ones stop at ~2e-9, 'solved_inaccurate').
Prints a markdown table of the median solve time per QP [us], warm and cold, and
the count of right answers.

    /usr/bin/python3 bench/qp/frontier_sequences.py [--steplab PATH] [--repeat N] [--out DIR]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENARIO = os.path.join(ROOT, "examples/scenarios/seed_push_sagittal.yaml")
CASES = [("offset", 1.0), ("offset", 1.6), ("condensed", 1.0), ("condensed", 1.6),
         ("sparse", 1.0)]
SOLVERS = ["pdas", "dense", "sparse"]


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode not in (0, 1):  # 1: some problem not solved to eps (reported per problem)
        sys.exit(f"frontier_sequences.py: {' '.join(cmd)} exited {p.returncode}:\n{p.stderr}")
    return p


def solve(exe, files, solver, warm, repeat, out_json, eps=None):
    cmd = [exe, "solve-qp", *files, "--solver", solver, "--json", out_json, "--repeat", str(repeat)]
    if eps is not None:
        cmd += ["--eps", str(eps)]
    if warm:
        cmd.append("--warm")
    run(cmd)
    return json.load(open(out_json))["problems"]


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steplab", default=os.path.join(ROOT, "build/formulations/cli/steplab"))
    ap.add_argument("--repeat", type=int, default=3, help="runs per chain / file (median)")
    ap.add_argument("--out", help="keep the exported QPs here (default: a temporary directory)")
    a = ap.parse_args()
    if not os.access(a.steplab, os.X_OK):
        sys.exit(f"frontier_sequences.py: --steplab: no executable at {a.steplab} (build first)")
    if a.repeat < 1:
        sys.exit("frontier_sequences.py: --repeat: expected an integer >= 1")
    base = a.out or tempfile.mkdtemp(prefix="steplab_frontier_")
    print("| formulation, C | n | solver | warm median [µs] | cold median [µs] | right (warm / cold, of 200) |")
    print("|---|---|---|---|---|---|")
    for form, horizon in CASES:
        d = os.path.join(base, f"{form}_{int(round(horizon * 100))}")
        if not os.path.isdir(d):
            run([a.steplab, "export-qp", SCENARIO, "--controller", "ismpc", "--tail", "anticipative",
                 "--formulation", form, "--horizon", str(horizon), "--ticks", "250:449", "--out", d,
                 "-q"])
        files = sorted(os.path.join(d, f) for f in os.listdir(d) if f.endswith(".mat"))
        refs = {r: {p["name"]: p for p in solve(a.steplab, files, r, False, 1,
                                                 os.path.join(base, "ref.json"))}
                for r in ("sparse", "dense")}
        for solver in SOLVERS:
            ref = refs["dense" if solver == "sparse" else "sparse"]
            row = []
            for warm in (True, False):
                probs = solve(a.steplab, files, solver, warm, a.repeat, os.path.join(base, "s.json"))
                times = [1e6 * p["time_s"] for p in probs if p.get("warm", False) == warm or not warm]
                right = sum(
                    1 for p in probs if p["solved"] and ref[p["name"]]["solved"] and
                    abs(p["objective"] - ref[p["name"]]["objective"]) <=
                    1e-6 * max(1.0, abs(ref[p["name"]]["objective"])))
                row.append((statistics.median(times), right))
            n = probs[0]["n"]
            print(f"| {form}, {int(round(horizon * 100))} | {n} | {solver} | {row[0][0]:.0f} | "
                  f"{row[1][0]:.0f} | {row[0][1]} / {row[1][1]} |", flush=True)


if __name__ == "__main__":
    main()
