"""The GIL is released while C++ simulates: Python code in another thread
runs while a simulate call is in progress (seen through the run's progress,
which C++ updates without calling Python), and threads each running a
simulation get the results of running them one after the other."""
import threading

import steplab
from conftest import LATERAL, SAGITTAL, log_without_timing


def test_python_runs_while_a_simulation_is_in_progress():
    run = steplab.Run(SAGITTAL, "ismpc")
    t_end = run.scenario.duration_s
    worker = threading.Thread(target=run.run)
    seen = []
    worker.start()
    while worker.is_alive():
        seen.append(run.progress_t_s)  # Python bytecode, in this thread
    worker.join()
    # With the GIL held by run(), this thread would only see the value
    # before the run (-1) or after it: no Python runs in between (no
    # callback is given).
    inside = [t for t in seen if 0 < t < t_end - 1e-9]
    assert inside, "no Python code ran while the simulation was in progress"


def test_a_progress_callback_runs_in_python():
    times = []
    steplab.simulate(SAGITTAL, "dcm", progress=lambda t, t_end: times.append((t, t_end)))
    assert len(times) >= 2 and all(a[0] <= b[0] for a, b in zip(times, times[1:]))
    assert times[0][0] < times[-1][0] <= times[-1][1]


def test_threads_running_simulations_give_the_sequential_results():
    cases = [(SAGITTAL, "ismpc"), (LATERAL, "ismpc"), (SAGITTAL, "dcm"), (LATERAL, "dcm")]
    sequential = [steplab.simulate(s, c) for s, c in cases]
    runs = [steplab.Run(s, c) for s, c in cases]  # built with the GIL
    results = [None] * len(runs)

    def work(i):
        results[i] = runs[i].run()

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(runs))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for got, want in zip(results, sequential):
        assert log_without_timing(got.log_csv) == log_without_timing(want.log_csv)
