"""The modelling layer from Python: problems with known optima solved by
every back-end, value updates in place, nonlinear terms through Python
callables, checked options, and C++ errors as Python exceptions."""
import numpy as np
import pytest
import scipy.sparse as sp

import steplab

INF = steplab.INFINITY_BOUND
QP_SOLVERS = ["sparse", "dense", "pdas", "ipopt", "auto"]


def toy_qp():
    """min 1/2 |x|^2 - x0 - 2 x1  s.t.  x0 + x1 <= 1: x* = (0, 1), f* = -1.5,
    the row's dual 1 (upper side active: y > 0)."""
    p = steplab.Problem()
    x = p.add_variables("x", 2)
    cost = p.add_quadratic_cost("c", [x], sp.csc_matrix(np.eye(2)), np.array([-1.0, -2.0]))
    row = p.add_linear_constraint("sum", [x], sp.csc_matrix(np.ones((1, 2))),
                                  np.array([-INF]), np.array([1.0]))
    return p, cost, row


@pytest.mark.parametrize("name", QP_SOLVERS)
def test_toy_qp_known_optimum(name):
    p, _, _ = toy_qp()
    sol = steplab.make_solver(name, {"tolerance": 1e-8}).solve(p)
    assert sol.status == "solved" and sol.success
    np.testing.assert_allclose(sol.x, [0.0, 1.0], atol=1e-5)
    assert sol.objective == pytest.approx(-1.5, abs=1e-6)
    np.testing.assert_allclose(sol.y_rows[:1], [1.0], atol=1e-5)
    assert sol.primal_residual <= 1e-6 and sol.dual_residual <= 1e-6
    assert sol.backend in ("sparse", "dense", "pdas", "ipopt")
    assert set(sol.timing) == {"update_s", "evaluation_s", "solver_s", "total_s"}
    if name == "auto":
        assert "chosen" in sol.selection
        assert sol.backend == steplab.auto_solver_name(p)


@pytest.mark.parametrize("name", QP_SOLVERS)
def test_updates_in_place_move_the_optimum(name):
    p, cost, row = toy_qp()
    solver = steplab.make_solver(name, {"tolerance": 1e-8})
    sol = steplab.Solution()
    solver.solve(p, sol)
    row.set_bounds(np.array([-INF]), np.array([5.0]))  # inactive now: x* = (1, 2)
    solver.solve(p, sol)
    np.testing.assert_allclose(sol.x, [1.0, 2.0], atol=1e-5)
    cost.set_linear(np.array([-4.0, 0.0]), 1.0)  # x* = (4, 0) is feasible (4 <= 5)
    solver.solve(p, sol)
    np.testing.assert_allclose(sol.x, [4.0, 0.0], atol=1e-5)
    assert sol.objective == pytest.approx(-8.0 + 1.0, abs=1e-6)
    row.set_values(np.array([2.0, 1.0]))  # 2 x0 + x1 <= 5 active: x* = (2.8, -0.6)
    solver.solve(p, sol)
    np.testing.assert_allclose(sol.x, [2.8, -0.6], atol=1e-5)
    np.testing.assert_allclose(sol.y_rows[:1], [0.6], atol=1e-5)
    p.set_variable_bounds(0, np.array([-INF, -INF]), np.array([1.0, INF]))
    solver.solve(p, sol)
    np.testing.assert_allclose(sol.x, [1.0, 0.0], atol=1e-5)


def test_lowered_qp_and_block_values():
    p, _, _ = toy_qp()
    qp = p.lower_to_qp()
    assert sp.issparse(qp["P"]) and sp.issparse(qp["A"])
    np.testing.assert_allclose(qp["P"].toarray(), np.eye(2))
    assert qp["A"].shape == (3, 2)  # the row, then the two variable bounds
    sol = steplab.make_solver("dense").solve(p)
    np.testing.assert_allclose(p.block_value(sol, "x"), sol.x)
    assert p.block(0)["name"] == "x" and p.block_id("x") == 0
    assert p.type == "QP" and p.num_variables == 2


def test_hs071_with_python_callables():
    """HS071 (Ipopt's example): f* = 17.0140173 at (1, 4.743, 3.821, 1.379)."""
    p = steplab.Problem()
    x = p.add_variables("x", 4, lower=np.ones(4), upper=5 * np.ones(4),
                        initial=np.array([1.0, 5.0, 5.0, 1.0]))
    p.add_nonlinear_cost(
        "f", [x], lambda v: v[0] * v[3] * (v[0] + v[1] + v[2]) + v[2],
        lambda v: np.array([v[3] * (2 * v[0] + v[1] + v[2]), v[0] * v[3], v[0] * v[3] + 1,
                            v[0] * (v[0] + v[1] + v[2])]))
    pattern = [(0, j) for j in range(4)] + [(1, j) for j in range(4)]
    p.add_nonlinear_constraint(
        "g", [x], 2, pattern,
        lambda v: np.array([v.prod(), v @ v]),
        lambda v: np.concatenate([v.prod() / v, 2 * v]),
        lower=np.array([25.0, 40.0]), upper=np.array([INF, 40.0]))
    assert p.type == "NLP"
    sol = steplab.make_solver("ipopt", {"tolerance": 1e-8}).solve(p)
    assert sol.success, sol.message
    assert sol.objective == pytest.approx(17.0140173, abs=1e-5)
    np.testing.assert_allclose(sol.x, [1.0, 4.7429994, 3.8211503, 1.3794082], atol=1e-4)
    with pytest.raises(ValueError, match="does not support|cannot|not supported|QP"):
        steplab.make_solver("dense").solve(p)


def test_python_callable_errors_are_exceptions():
    p = steplab.Problem()
    x = p.add_variables("x", 1, initial=np.array([1.0]))
    p.add_nonlinear_cost("f", [x], lambda v: 1 / 0, lambda v: np.zeros(1))
    with pytest.raises(RuntimeError, match="ZeroDivisionError"):
        steplab.make_solver("ipopt").solve(p)


def test_bad_options_carry_the_cpp_message():
    with pytest.raises(ValueError, match="unknown option 'tolerancee'"):
        steplab.make_solver("sparse", {"tolerancee": 1e-6})
    with pytest.raises(ValueError, match="max_iterations"):
        steplab.make_solver("dense", {"max_iterations": "many"})
    with pytest.raises(ValueError, match="unknown solver 'nope'.*known: ipopt"):
        steplab.make_solver("nope")
    with pytest.raises(ValueError, match="pdas"):
        steplab.make_solver("auto", {"pdas.no_such_option": 1})
    with pytest.raises(TypeError, match="tolerance"):
        steplab.make_solver("sparse", {"tolerance": [1]})
    table = steplab.option_table("sparse")
    assert any(o["name"] == "tolerance" and o["type"] == "double" for o in table)


def test_bad_problem_arguments_carry_the_cpp_message():
    p = steplab.Problem()
    x = p.add_variables("x", 2)
    with pytest.raises(ValueError, match="x"):
        p.add_variables("x", 3)  # duplicate name
    with pytest.raises(ValueError, match="size must be > 0"):
        p.add_variables("y", 0)
    with pytest.raises(ValueError, match="lower: expected 2 values"):
        p.add_variables("z", 2, lower=np.zeros(3))
    row = p.add_linear_constraint("r", [x], sp.csc_matrix(np.array([[1.0, 0.0]])),
                                  np.zeros(1), np.ones(1))
    with pytest.raises(ValueError):
        row.update_coefficients(sp.csc_matrix(np.array([[1.0, 1.0]])))  # new pattern
    with pytest.raises(ValueError):
        row.set_bounds(np.ones(1), np.zeros(1))  # lower > upper
    with pytest.raises(ValueError, match="expected 1 values"):
        row.set_values(np.ones(2))
    with pytest.raises(ValueError):
        p.linear_constraint("no_such_term")
    with pytest.raises(ValueError):
        p.block_id("no_such_block")
    with pytest.raises(IndexError):
        p.block(7)
    with pytest.raises(ValueError):
        p.add_quadratic_cost("c", [x], sp.csc_matrix(np.ones((2, 2))), np.zeros(2))  # lower entry


def test_non_finite_values_are_refused_with_the_cpp_message():
    p, cost, row = toy_qp()
    with pytest.raises(ValueError, match=r"quadratic cost 'c': q\(0\) is nan"):
        cost.set_linear(np.array([np.nan, 0.0]))
    with pytest.raises(ValueError, match="sum"):
        row.set_bounds(np.array([np.nan]), np.array([1.0]))
    sol = steplab.make_solver("sparse").solve(p)  # the problem is unchanged
    np.testing.assert_allclose(sol.x, [0.0, 1.0], atol=1e-5)
