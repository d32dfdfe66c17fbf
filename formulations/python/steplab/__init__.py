"""steplab from Python: the modelling layer, the solvers, the closed loop
and the experiment commands of the steplab C++ toolkit (docs/python.md).

Units are the C++ ones: m, s, N, rad, m/s; names carry them (``t_s``,
``push_force_n``). Matrices are scipy.sparse, vectors numpy arrays.
"""
from ._steplab import (  # noqa: F401  (the public C++ API)
    DcmController,
    INFINITY_BOUND,
    InputError,
    IsmpcController,
    LinearConstraint,
    Parameter,
    PlantState,
    Problem,
    QuadraticCost,
    Quantity,
    Solution,
    Solver,
    UserConstraint,
    __version__,
    auto_solver_name,
    com_at,
    com_velocity_at,
    dcm_at,
    footstep,
    git_commit,
    make_solver,
    option_table,
    solver_names,
    zmp_at,
    zmp_velocity_at,
)
from ._scenario import Scenario, load_scenario, nominal_plan  # noqa: F401
from ._simulation import Run, SimulationResult, simulate  # noqa: F401
from ._commands import (  # noqa: F401
    CommandError,
    capability,
    compare,
    export_qp,
    plan,
    run_cli,
    solve_qp,
    steplab_executable,
    sweep,
)
