"""Run N seeded, independent trials in parallel, in trial order, with a progress bar.

Local processes through joblib by default; given a Dask scheduler address, the same trials run on
a dask.distributed cluster through joblib's dask backend. ``fn(seed, **kwargs)`` must be a
picklable top-level function; trial ``i`` gets seed ``seed + i``.
"""

from __future__ import annotations

from contextlib import ExitStack
from typing import Any, Callable

import joblib
from rich.console import Console
from rich.progress import Progress


def run_trials(fn: Callable[..., Any], n_trials: int, *, seed: int = 0, n_jobs: int = -1, scheduler: str | None = None,
               progress: bool = True, description: str = "trials", **kwargs: Any) -> list[Any]:
    """Results of ``fn(seed + i, **kwargs)`` for ``i`` in ``range(n_trials)``, in that order.

    Args:
        fn: The trial function.
        n_trials: How many trials.
        seed: Seed of the first trial.
        n_jobs: Local worker processes (-1: one per core); ignored with ``scheduler``.
        scheduler: Address of a Dask scheduler (``tcp://host:8786``) to run on a cluster.
        progress: Show a progress bar on stderr.
        description: Label of the progress bar.
    """
    if not isinstance(n_trials, int) or n_trials < 0:
        raise ValueError(f"n_trials must be a non-negative integer, got {n_trials!r}")
    if n_trials == 0:
        return []
    seeds = [seed + i for i in range(n_trials)]
    jobs = (joblib.delayed(fn)(s, **kwargs) for s in seeds)
    with Progress(console=Console(stderr=True), disable=not progress, transient=True) as bar, ExitStack() as stack:
        if scheduler is not None:
            from dask.distributed import Client

            stack.enter_context(Client(scheduler))
            stack.enter_context(joblib.parallel_config(backend="dask"))
            n_jobs = -1
        task = bar.add_task(description, total=n_trials)
        results: list[Any] = []
        for result in joblib.Parallel(n_jobs=n_jobs, return_as="generator")(jobs):
            results.append(result)
            bar.advance(task)
    return results
