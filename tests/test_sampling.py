import os
import time

import numpy as np
import pytest

from sampling.designspace import DesignError, DesignSpace, Variable
from sampling.executors import DaskExecutor, LocalPool
from sampling.lhs import latin_hypercube, quality, unit_lhs
from sampling.runner import run_batch

from . import helpers


def space():
    return DesignSpace(tuple(Variable(f"v{i}", "N/m", 1.0 + i, 3.0 + 2 * i, 2.0 + i) for i in range(9)))


def test_lhs_one_point_per_stratum_bounds_and_seed():
    n = 40
    u = unit_lhs(n, 9, seed=5)
    for j in range(9):
        assert sorted(np.floor(u[:, j] * n).astype(int)) == list(range(n))
    x = latin_hypercube(space(), n, seed=5)
    assert np.all(x >= space().lower) and np.all(x <= space().upper)
    np.testing.assert_array_equal(x, latin_hypercube(space(), n, seed=5))
    assert not np.allclose(x, latin_hypercube(space(), n, seed=6))
    q = quality(space(), x)
    assert q["min_distance"] > 0 and 0 < q["centred_discrepancy"] < 1


def test_design_outside_bounds_is_rejected_naming_the_variable():
    s = space()
    d = s.as_dict(s.benchmark())
    d["v3"] = 100.0
    with pytest.raises(DesignError, match=r"v3 = 100 N/m \(allowed 4 .. 9\)"):
        s.vector(d)
    with pytest.raises(DesignError, match="unknown"):
        s.vector({**d, "zz": 1})


def test_local_pool_isolates_exceptions_crashes_and_timeouts():
    pool = LocalPool(workers=2, timeout_s=3.0)
    out = dict(pool.run(helpers.square, [(1, (3,)), (2, (4,))]))
    assert out[1]["value"] == 9 and out[2]["value"] == 16
    out = dict(pool.run(helpers.boom, [(1, (1,))]))
    assert out[1]["kind"] == "exception" and "bad design" in out[1]["reason"]
    out = dict(pool.run(helpers.die, [(1, (1,))]))
    assert out[1]["kind"] == "crash" and "exit code 7" in out[1]["reason"]
    out = dict(LocalPool(workers=1, timeout_s=0.5).run(helpers.sleepy, [(1, (5,)), (2, (0.01,))]))
    assert out[1]["kind"] == "timeout" and out[2]["value"] == 0.01


def test_gather_returns_the_jobs_results_in_order_and_names_a_job_that_failed():
    """Independent jobs of different functions on one pool: results in the jobs' order; a job that
    raised stops the gathering with its index, function and reason (the pipeline turns it into the
    loop's fit failure, with that reason)."""
    from pipeline.study.train import _on
    from sampling.executors import JobFailed, gather
    from surrogate.model import SurrogateFitError

    pool = LocalPool(workers=2, timeout_s=10.0)
    try:
        jobs = [(helpers.square, (i,)) for i in range(5)] + [(helpers.sleepy, (0.01,))]
        assert gather(pool, jobs) == [0, 1, 4, 9, 16, 0.01]
        bad = [(helpers.square, (2,)), (helpers.boom, (3,))]
        with pytest.raises(JobFailed, match=r"job 1 \(boom\): exception: RuntimeError: bad design 3"):
            gather(pool, bad)
        with pytest.raises(SurrogateFitError, match="bad design 3"):
            _on(pool, bad)
        assert gather(pool, [(helpers.square, (7,))]) == [49]  # the pool goes on after a failed job
    finally:
        pool.close()


def test_runner_retries_then_records_failure_and_carries_on():
    recorded = {}
    counts = run_batch(
        [(1, {"x": 1}), (2, {"x": 2})],
        None,
        LocalPool(1, timeout_s=5),
        retries=1,
        on_result=lambda i, r: recorded.__setitem__(i, r),
        fn=helpers.boom,
    )
    assert counts == {"failed": 2}
    assert "after 2 attempts" in recorded[1].reason


@pytest.mark.slow
def test_dask_local_cluster_gives_the_same_results_as_the_local_pool():
    """The same seeded LHS designs through the real model: identical metrics either way."""
    from .conftest import scenario

    sc = scenario("scenario.solver.end_time=0.5 s")
    from pipeline.study.config import load

    from .conftest import CONFIGS

    sp = load(CONFIGS / "quick.yaml").experiment.design_space_obj()
    X = latin_hypercube(sp, 3, seed=11)
    tasks = [(i, sp.to_si(x)) for i, x in enumerate(X)]
    local, dask = {}, {}
    run_batch(tasks, sc, LocalPool(2), on_result=lambda i, r: local.__setitem__(i, r))
    ex = DaskExecutor(None, workers=2)
    try:
        run_batch(tasks, sc, ex, on_result=lambda i, r: dask.__setitem__(i, r))
    finally:
        ex.close()
    assert all(r.status == "ok" for r in local.values())
    assert {i: r.metrics for i, r in local.items()} == {i: r.metrics for i, r in dask.items()}


def test_local_pool_keeps_its_workers_between_runs_and_drops_an_abandoned_runs_results(tmp_path):
    pool = LocalPool(workers=2, timeout_s=30.0)
    first = dict(pool.run(helpers.pid_after, [(1, (0.0,)), (2, (0.2,))]))
    second = dict(pool.run(helpers.pid_after, [(1, (0.0,)), (2, (0.2,))]))
    assert {o["kind"] for o in [*first.values(), *second.values()]} == {"result"}
    assert {o["value"] for o in second.values()} <= {o["value"] for o in first.values()}  # same processes
    # a consumer that stops after the first result: the other task's result must not reach the next run
    marker = tmp_path / "abandoned"
    it = pool.run(helpers.mark_then_sleep, [(7, (str(tmp_path / "first"), 0.0)), (8, (str(marker), 30.0))])
    next(it)
    deadline = time.monotonic() + 60.0
    while not marker.exists() and time.monotonic() < deadline:  # task 8 is running in its worker
        time.sleep(0.05)
    it.close()  # abandoned with task 8 still running
    busy = int(marker.read_text())
    with pytest.raises(ProcessLookupError):  # its worker was stopped, so no result of it can come later
        os.kill(busy, 0)
    third = dict(pool.run(helpers.pid_after, [(8, (0.0,))]))
    assert set(third) == {8} and third[8]["kind"] == "result" and third[8]["value"] != busy
    fourth = dict(pool.run(helpers.pid_after, [(9, (0.0,))]))
    assert set(fourth) == {9}
    pool.close()
