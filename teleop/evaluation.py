"""``hfa eval``: run a library automaton from start poses, as the paper's Fig. 5 evaluation.

Each trial builds (once per worker process) the world, resets it with the trial's seed at a start
pose, loads the automaton fresh from the library and lets it drive until the robot reaches the
ball, falls, or the time limit passes. The automaton only needs an :class:`hfa.world.World`, so
the same evaluation serves the toy world and the humanoid. Trials run in parallel through
:func:`hfa.runner.run_trials`; results go to JSON and CSV, and a PNG has one time-to-reach
histogram per start pose, side by side like Fig. 5.
"""

from __future__ import annotations

import csv
import io
import json
import statistics
import time
from pathlib import Path
from typing import Any, Mapping, Sequence

from hfa.library import Library, write_atomic
from hfa.runner import run_trials
from teleop import worlds

_WORLDS: dict[str, Any] = {}
"""The world each worker process reuses across its trials (building a humanoid world costs)."""


def _world(spec: Mapping[str, Any]):
    key = json.dumps(spec, sort_keys=True)
    if key not in _WORLDS:
        _WORLDS[key] = worlds.make_world(spec)
    return _WORLDS[key]


def run_episode(automaton, world, *, time_limit_s: float) -> dict[str, Any]:
    """Let ``automaton`` drive in ``world`` (already reset) until reached, fallen, or out of time."""
    fallen = getattr(world, "fallen", lambda: False)
    automaton.start(world)
    while world.time_s < time_limit_s - 1e-9 and not world.reached() and not fallen():
        automaton.pulse(world)
        world.tick()
    automaton.stop(world)
    return {**worlds.outcome(world), "time_s": round(world.time_s, 3)}


def _trial(seed: int, *, library: str, name: str, world: Mapping[str, Any], start: Any, time_limit_s: float) -> dict[str, Any]:
    w = _world(world)
    worlds.reset(w, seed=seed, start=start)
    return {"seed": seed, **run_episode(Library(library).load(name), w, time_limit_s=time_limit_s)}


def _median(values: Sequence[float]) -> float | None:
    return round(statistics.median(values), 3) if values else None


def evaluate(library: str, name: str, *, world: Mapping[str, Any], starts: Sequence[Any] = (1, 2, 3), trials: int = 10,
             time_limit_s: float = 120.0, seed: int = 0, n_jobs: int = -1, progress: bool = True) -> dict[str, Any]:
    """Run ``trials`` seeded trials from each start; returns the figures and every trial.

    Trial ``i`` from every start uses seed ``seed + i``.
    """
    world = worlds.check_spec(world)
    starts = [worlds.check_start(s, "starts") for s in starts]
    if isinstance(trials, bool) or not isinstance(trials, int) or trials < 1:
        raise ValueError(f"trials must be a positive integer, got {trials!r}")
    if not time_limit_s > 0:
        raise ValueError(f"time_limit_s must be positive, got {time_limit_s!r}")
    Library(library).load(name)  # fail before starting workers
    t0 = time.perf_counter()
    per_start, rows = {}, []
    for start in starts:
        label = worlds.start_label(start)
        results = run_trials(_trial, trials, seed=seed, n_jobs=n_jobs, progress=progress, description=f"start {label}",
                             library=str(library), name=name, world=world, start=start, time_limit_s=time_limit_s)
        times = [r["time_s"] for r in results if r["reached"]]
        per_start[label] = {"start": start, "n_trials": trials, "n_reached": len(times), "success_rate": len(times) / trials,
                            "median_time_s": _median(times), "n_fell": sum(r["fell"] for r in results),
                            "median_final_distance_m": _median([r["final_distance_m"] for r in results])}
        rows += [{"start": label, "trial": i, **r} for i, r in enumerate(results)]
    reached = [r["time_s"] for r in rows if r["reached"]]
    return {"name": name, "library": str(library), "world": world, "trials_per_start": trials, "time_limit_s": time_limit_s,
            "seed": seed, "success_rate": len(reached) / len(rows), "median_time_s": _median(reached),
            "per_start": per_start, "wall_time_s": round(time.perf_counter() - t0, 2), "trials": rows}


def write_results(figures: Mapping[str, Any], out_dir: str | Path) -> dict[str, str]:
    """Write ``trials.json``, ``trials.csv`` and ``time_to_reach.png`` into ``out_dir``; returns their paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = {"json": out / "trials.json", "csv": out / "trials.csv", "png": out / "time_to_reach.png"}
    write_atomic(paths["json"], json.dumps(figures, indent=1, allow_nan=False) + "\n")
    columns = ["start", "trial", "seed", "reached", "time_s", "fell", "final_distance_m"]
    buffer = io.StringIO(newline="")
    writer = csv.DictWriter(buffer, fieldnames=columns, extrasaction="ignore")
    writer.writeheader()
    writer.writerows(figures["trials"])
    write_atomic(paths["csv"], buffer.getvalue())
    plot(figures, paths["png"])
    return {k: str(v) for k, v in paths.items()}


def plot(figures: Mapping[str, Any], path: str | Path) -> None:
    """Histograms of time to reach, one panel per start pose in a row (the paper's Fig. 5 layout)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = list(figures["per_start"])
    limit = figures["time_limit_s"]
    fig, axes = plt.subplots(1, len(labels), figsize=(3.2 * len(labels), 2.8), sharey=True, squeeze=False)
    top = max(1, figures["trials_per_start"])
    for ax, label in zip(axes[0], labels):
        times = [r["time_s"] for r in figures["trials"] if r["start"] == label and r["reached"]]
        ax.hist(times, bins=12, range=(0, min(limit, max([60.0, *times]))), color="tab:orange", edgecolor="black")
        stats = figures["per_start"][label]
        ax.set_title(f"Position {label}: {stats['n_reached']}/{stats['n_trials']} reached", fontsize=9)
        ax.set_xlabel("time to reach (s)")
        ax.set_ylim(0, top)
    axes[0][0].set_ylabel("runs")
    fig.suptitle(f"{figures['name']} ({figures['world']['kind']} world)", fontsize=10)
    fig.tight_layout()
    tmp = Path(path).with_name(f".{Path(path).name}.tmp.png")
    fig.savefig(tmp, dpi=100)
    plt.close(fig)
    tmp.replace(path)
