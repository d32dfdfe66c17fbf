"""A toy MPC in the modelling layer, solved in closed loop by every back-end.

A cart (double integrator, position p [m], velocity v [m/s], force input
a [m/s^2]) is driven from p = 1 m to rest at 0 over N samples of dt:
variables x (N+1 states) and u (N inputs), the dynamics as equality rows,
|u| <= a_max as bounds, a quadratic cost. The structure is built once; each
tick only the initial-state row's bounds change (set_bounds), as in the
C++ controllers. Writes OUT/toy_mpc.json: per back-end, the final state,
the largest |u| applied and the statuses.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/toy_mpc.py --out /tmp/toy
"""
import argparse
import json
import os

import numpy as np
import scipy.sparse as sp

import steplab

N, DT_S, A_MAX = 20, 0.1, 2.0
A = np.array([[1.0, DT_S], [0.0, 1.0]])
B = np.array([0.5 * DT_S**2, DT_S])


def build():
    p = steplab.Problem()
    x = p.add_variables("x", 2 * (N + 1))
    u = p.add_variables("u", N, lower=-A_MAX * np.ones(N), upper=A_MAX * np.ones(N))
    # Dynamics x_{k+1} = A x_k + B u_k as rows over [x; u].
    rows = sp.lil_matrix((2 * N, 2 * (N + 1) + N))
    for k in range(N):
        rows[2 * k:2 * k + 2, 2 * k:2 * k + 2] = A
        rows[2 * k:2 * k + 2, 2 * k + 2:2 * k + 4] = -np.eye(2)
        rows[2 * k:2 * k + 2, 2 * (N + 1) + k] = B.reshape(2, 1)
    p.add_linear_constraint("dynamics", [x, u], rows.tocsc(), np.zeros(2 * N), np.zeros(2 * N))
    select = sp.csc_matrix(np.hstack([np.eye(2), np.zeros((2, 2 * N))]))
    initial = p.add_linear_constraint("initial_state", [x], select, np.zeros(2), np.zeros(2))
    weights = np.tile([10.0, 1.0], N + 1)
    p.add_quadratic_cost("tracking", [x], sp.diags(weights, format="csc"), np.zeros(2 * (N + 1)))
    p.add_quadratic_cost("effort", [u], sp.identity(N, format="csc") * 0.1, np.zeros(N))
    return p, initial, u


def closed_loop(solver_name, ticks=40):
    p, initial, u = build()
    solver = steplab.make_solver(solver_name)
    solution = steplab.Solution()
    state = np.array([1.0, 0.0])
    statuses, max_u = set(), 0.0
    for _ in range(ticks):
        initial.set_bounds(state, state)  # the measured state: a value update
        solver.solve(p, solution)
        statuses.add(solution.status)
        a = p.block_value(solution, "u")[0] if solution.success else 0.0
        max_u = max(max_u, abs(a))
        state = A @ state + B * a
    return {"final_state": state.tolist(), "max_abs_u": max_u, "statuses": sorted(statuses),
            "backend": solution.backend}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", required=True, help="output directory")
    args = parser.parse_args()
    results = {name: closed_loop(name) for name in steplab.solver_names()}
    for name, r in results.items():
        print("%-6s backend %-6s final p = %+.2e m, v = %+.2e m/s, max |u| = %.3f, %s"
              % (name, r["backend"], r["final_state"][0], r["final_state"][1], r["max_abs_u"],
                 ",".join(r["statuses"])))
        if r["statuses"] != ["solved"] or abs(r["final_state"][0]) > 1e-2:
            raise SystemExit("toy_mpc: %s did not bring the cart to rest" % name)
    with open(os.path.join(args.out, "toy_mpc.json"), "w") as f:
        json.dump(results, f, indent=2)


if __name__ == "__main__":
    main()
