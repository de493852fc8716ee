"""Seeded trials in trial order, locally and on a Dask cluster."""

import time

import numpy as np
import pytest

from hfa.runner import SchedulerUnreachable, on_cluster, run_trials


def draw(seed, *, n=3, slow_first=False):
    """A seeded trial; with ``slow_first`` the early trials finish last."""
    if slow_first:
        time.sleep(0.2 if seed % 2 == 0 else 0.0)
    return (seed, [float(v) for v in np.random.default_rng(seed).random(n)])


def test_results_come_in_trial_order_with_seeds_counted_from_the_first():
    results = run_trials(draw, 5, seed=10, n_jobs=1, progress=False, n=2)
    assert results == [draw(s, n=2) for s in range(10, 15)]


def test_parallel_trials_keep_trial_order_and_repeat():
    first = run_trials(draw, 6, seed=0, n_jobs=2, progress=False, slow_first=True)
    assert [seed for seed, _ in first] == list(range(6))
    assert run_trials(draw, 6, seed=0, n_jobs=1, progress=False) == first


def test_progress_goes_to_stderr(capsys):
    assert run_trials(draw, 3, n_jobs=1, progress=True) == [draw(s) for s in range(3)]
    assert capsys.readouterr().out == ""


def test_progress_in_a_log_file_is_a_line_per_tenth(capsys):
    run_trials(draw, 20, n_jobs=1, progress=True, description="teaching")
    err = capsys.readouterr().err.splitlines()  # captured stderr is not a terminal
    assert err == [f"teaching: {done}/20" for done in range(2, 21, 2)]


def test_no_trials_and_bad_counts():
    assert run_trials(draw, 0, progress=False) == []
    for bad in (-1, 2.0, "3"):
        with pytest.raises(ValueError, match="n_trials"):
            run_trials(draw, bad, progress=False)


def test_trials_run_on_a_dask_cluster_given_its_scheduler_address():
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        results = run_trials(draw, 4, seed=3, scheduler=cluster.scheduler_address, progress=False)
    assert results == [draw(s) for s in range(3, 7)]


def test_an_unreachable_scheduler_is_one_clear_error():
    pytest.importorskip("dask.distributed")
    with pytest.raises(SchedulerUnreachable, match="no Dask scheduler answered at 'tcp://127.0.0.1:9'"):
        with on_cluster("tcp://127.0.0.1:9", timeout_s=1):
            pass


def test_trials_inside_a_cluster_block_share_its_scheduler():
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        with on_cluster(cluster.scheduler_address):
            assert run_trials(draw, 3, seed=1, n_jobs=1, progress=False) == [draw(s) for s in range(1, 4)]
            assert distributed.get_client().scheduler.address == cluster.scheduler_address
