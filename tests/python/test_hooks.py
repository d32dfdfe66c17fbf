"""Extension from Python: IS-MPC constraints over quantities with
parameters, Python tick hooks (IS-MPC and the DCM step adapter) in closed
loop, and their errors as Python exceptions."""
import numpy as np
import pytest
import scipy.sparse as sp

import steplab
from conftest import SAGITTAL, log_without_timing

V_COM_MPS = 0.15  # as examples/ismpc_custom_constraint


def add_com_velocity_limit(run, bound):
    c = run.ismpc
    rows = [steplab.com_velocity_at(i, "y") for i in range(10, c.control_samples + 1, 10)]
    return c.add_linear_constraint("com_velocity_limit", rows, lower=-bound, upper=bound)


def test_quantity_constraint_holds_in_closed_loop():
    run = steplab.Run(SAGITTAL, "ismpc", plant="physical")
    con = add_com_velocity_limit(run, V_COM_MPS)
    assert con.rows == run.ismpc.control_samples // 10
    assert con.lower(0) == -V_COM_MPS and con.upper(0) == V_COM_MPS
    result = run.run()
    assert result.summary["recovered"]
    # The bound is on the predicted samples 10, 20, ...; the measured
    # velocity follows the exact LIP of the same model.
    assert np.abs(result.log["comdot_y"]).max() <= V_COM_MPS + 1e-3


def test_a_parameter_set_by_a_python_hook_is_the_fixed_bound_it_equals():
    """Bound (v, ±1) with v set to V every tick by a Python hook gives the run
    of the fixed bound ±V: the hook and the parameter re-sync are exact."""
    fixed = steplab.Run(SAGITTAL, "ismpc")
    add_com_velocity_limit(fixed, V_COM_MPS)
    expected = fixed.run()

    run = steplab.Run(SAGITTAL, "ismpc")
    c = run.ismpc
    v = c.add_parameter("v_com", 1.0)  # not V: only the hook makes it V
    rows = [steplab.com_velocity_at(i, "y") for i in range(10, c.control_samples + 1, 10)]
    c.add_linear_constraint("com_velocity_limit", rows, lower=(v, -1.0), upper=(v, 1.0))
    times = []

    def hook(controller, problem):
        times.append(controller.state.t_s)
        assert isinstance(problem, steplab.Problem)
        v.set(V_COM_MPS)

    c.set_tick_hook(hook)
    result = run.run()
    assert log_without_timing(result.log_csv) == log_without_timing(expected.log_csv)
    solved = result.log["t"][result.log["solver_status"] != "not_solved"]
    np.testing.assert_allclose(times, solved)
    assert v.value == V_COM_MPS


def test_a_do_nothing_hook_changes_nothing():
    plain = steplab.simulate(SAGITTAL, "ismpc")
    hooked = steplab.simulate(SAGITTAL, "ismpc",
                              setup=lambda r: r.ismpc.set_tick_hook(lambda c, p: None))
    assert log_without_timing(hooked.log_csv) == log_without_timing(plain.log_csv)


def test_dcm_step_adapter_hook_updates_a_user_term():
    """A user cost on the adapter's step block, its target written by the
    hook every adapter tick: the hook runs exactly on the adapter's solves,
    and a far target changes the footsteps."""
    plain = steplab.simulate(SAGITTAL, "dcm")
    run = steplab.Run(SAGITTAL, "dcm")
    d = run.dcm
    assert d.has_step_adapter
    p = d.problem
    step = d.blocks["step"]
    size = p.block(step)["size"]
    cost = p.add_quadratic_cost("pull", [step], sp.identity(size, format="csc") * 1e3,
                                np.zeros(size))
    ticks = []

    def hook(controller, problem):
        t = controller.adapter_tick
        ticks.append(t["t_s"])
        assert t["landing_step"] == t["stance_step"] + 1
        target = np.zeros(size)
        target[1] = 0.0  # pull the step onto the stance foot's line (stance frame)
        cost.set_linear(-1e3 * target)

    d.set_tick_hook(hook)
    result = run.run()
    solved = result.log["t"][result.log["solver_status"] != "not_solved"]
    np.testing.assert_allclose(ticks, solved)
    assert len(ticks) > 0
    assert result.footsteps_csv != plain.footsteps_csv


def test_hook_exceptions_and_structure_calls_raise():
    run = steplab.Run(SAGITTAL, "ismpc")

    def bad(controller, problem):
        raise KeyError("from the hook")

    run.ismpc.set_tick_hook(bad)
    with pytest.raises(RuntimeError, match="IS-MPC tick hook: KeyError: 'from the hook'"):
        run.run()

    run = steplab.Run(SAGITTAL, "ismpc")
    run.ismpc.set_tick_hook(lambda c, p: c.add_parameter("late", 1.0))
    with pytest.raises(RuntimeError, match="add_parameter: set-up only"):
        run.run()

    run = steplab.Run(SAGITTAL, "dcm")
    run.dcm.set_tick_hook(lambda c, p: c.set_tick_hook(None))
    with pytest.raises(RuntimeError, match="set_tick_hook: set-up only"):
        run.run()


def test_bad_user_constraints_raise_with_the_cpp_message():
    c = steplab.Run(SAGITTAL, "ismpc").ismpc
    with pytest.raises(ValueError, match="bounds the ZMP"):
        c.add_linear_constraint("z", [steplab.zmp_at(3, "x")], -1.0, 1.0)
    c.add_linear_constraint("z", [steplab.zmp_at(3, "x")], -1.0, 1.0,
                            outside_stability_theory=True)
    with pytest.raises(ValueError, match="index 100000 outside"):
        c.add_linear_constraint("far", [steplab.com_at(100000, "x")], -1.0, 1.0)
    with pytest.raises(ValueError, match="axis: expected 'x' or 'y', got 'z'"):
        steplab.com_at(3, "z")
    with pytest.raises(TypeError, match=r"rows\[0\]"):
        c.add_linear_constraint("bad", [42], -1.0, 1.0)
    with pytest.raises(ValueError, match="not finite"):
        c.add_parameter("p", float("inf"))
    width = [(1.0, steplab.footstep(1, "y")), (-1.0, steplab.footstep(0, "y"))]
    con = c.add_linear_constraint("step_width", [width], lower=None, upper=0.5)
    assert con.rows == 1 and con.upper(0) == 0.5
