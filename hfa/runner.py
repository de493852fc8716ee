"""Run N seeded, independent trials in parallel, in trial order, with a progress bar.

Local processes through joblib by default; given a Dask scheduler address, the same trials run on
a dask.distributed cluster through joblib's dask backend. ``fn(seed, **kwargs)`` must be a
picklable top-level function; trial ``i`` gets seed ``seed + i``. A command that calls
:func:`run_trials` many times (a study) wraps them in :func:`on_cluster`, so they share one
connection to the scheduler.
"""

from __future__ import annotations

from contextlib import ExitStack, contextmanager
from contextvars import ContextVar
from typing import Any, Callable, Iterator

import joblib
from rich.console import Console
from rich.progress import Progress

from hfa.errors import Error

_CLUSTER: ContextVar[str | None] = ContextVar("hfa_runner_cluster", default=None)


class SchedulerUnreachable(Error, ConnectionError):
    """No Dask scheduler answered at the given address."""


@contextmanager
def on_cluster(scheduler: str | None, *, timeout_s: float = 20.0) -> Iterator[None]:
    """Run every :func:`run_trials` call inside the block on the Dask scheduler at ``scheduler``
    (``tcp://host:8786``); None runs them locally, as without the block."""
    if scheduler is None or _CLUSTER.get() == scheduler:
        yield
        return
    from dask.distributed import Client

    try:
        client = Client(scheduler, timeout=timeout_s)
    except (OSError, TimeoutError) as exc:
        raise SchedulerUnreachable(f"no Dask scheduler answered at {scheduler!r} within {timeout_s:g} s: {exc}") from None
    token = _CLUSTER.set(scheduler)
    try:
        with client, joblib.parallel_config(backend="dask"):
            yield
    finally:
        _CLUSTER.reset(token)


def run_trials(fn: Callable[..., Any], n_trials: int, *, seed: int = 0, n_jobs: int = -1, scheduler: str | None = None,
               progress: bool = True, description: str = "trials", **kwargs: Any) -> list[Any]:
    """Results of ``fn(seed + i, **kwargs)`` for ``i`` in ``range(n_trials)``, in that order.

    Args:
        fn: The trial function.
        n_trials: How many trials.
        seed: Seed of the first trial.
        n_jobs: Local worker processes (-1: one per core); ignored on a cluster.
        scheduler: Address of a Dask scheduler (``tcp://host:8786``) to run on a cluster (default:
            the one of the enclosing :func:`on_cluster` block, if any).
        progress: Show a progress bar on stderr.
        description: Label of the progress bar.
    """
    if isinstance(n_trials, bool) or not isinstance(n_trials, int) or n_trials < 0:
        raise ValueError(f"n_trials must be a non-negative integer, got {n_trials!r}")
    if n_trials == 0:
        return []
    seeds = [seed + i for i in range(n_trials)]
    jobs = (joblib.delayed(fn)(s, **kwargs) for s in seeds)
    with ExitStack() as stack:
        stack.enter_context(on_cluster(scheduler))
        if _CLUSTER.get() is not None:
            n_jobs = -1
        console = Console(stderr=True)
        # In a log file or a pipe a bar redrawn in place shows nothing: a line per tenth instead.
        lines = progress and not console.is_terminal
        bar = stack.enter_context(Progress(console=console, disable=not progress or lines, transient=True))
        task = bar.add_task(description, total=n_trials)
        results: list[Any] = []
        for result in joblib.Parallel(n_jobs=n_jobs, return_as="generator")(jobs):
            results.append(result)
            bar.advance(task)
            done = len(results)
            if lines and (done == n_trials or done * 10 // n_trials != (done - 1) * 10 // n_trials):
                console.print(f"{description}: {done}/{n_trials}", highlight=False, soft_wrap=True)
    return results
