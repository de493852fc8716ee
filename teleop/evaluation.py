"""``hfa eval``: run a library automaton from start poses, as the paper's Fig. 5 evaluation.

Each trial builds a fresh world, resets it with the trial's seed at a start pose, loads the automaton fresh from the library and lets it drive until the robot reaches the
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

from hfa.automaton import Automaton
from hfa.behaviors.atomic import Stop
from hfa.behaviors.base import Behavior
from hfa.files import save_figure, write_atomic
from hfa.library import Library
from hfa.runner import run_trials
from teleop import worlds

GOALS = ("reach", "stop")
STOP_BAND_M = (0.15, 0.40)
"""Goal ``stop``: where the robot must stand, from the ball (the hierarchy task: short of it, not on it)."""
HOLD_S = 2.0
"""Goal ``stop``: standing still this long ends the run."""


def reach_success(outcome: Mapping[str, Any]) -> bool:
    """Success of a reach run, from :func:`teleop.worlds.outcome`: reached without falling."""
    return bool(outcome["reached"]) and not outcome["fell"]


def active_leaf(behavior: Behavior) -> Behavior:
    """The atomic behaviour running at the bottom of a hierarchy."""
    while isinstance(behavior, Automaton):
        behavior = behavior.states[behavior.current].behavior
    return behavior


def run_episode(automaton: Automaton, world, *, time_limit_s: float, goal: str = "reach",
                stop_band_m: tuple[float, float] = STOP_BAND_M, hold_s: float = HOLD_S) -> dict[str, Any]:
    """Let ``automaton`` drive in ``world`` (already reset) until the robot reaches the ball, falls,
    runs out of time or (goal ``"stop"``) has stood still for ``hold_s``.

    Success is reaching the ball (goal ``"reach"``), or standing still with the ball ``stop_band_m``
    away (goal ``"stop"``); ``time_s`` is when the run ended.
    """
    if goal not in GOALS:
        raise ValueError(f"goal must be one of {GOALS}, got {goal!r}")
    still_s = 0.0
    automaton.start(world)
    while world.time_s < time_limit_s - 1e-9 and not worlds.ended(world) and still_s < hold_s - 1e-9:
        automaton.pulse(world)
        world.tick()
        if goal == "stop":
            still_s = still_s + world.tick_s if isinstance(active_leaf(automaton), Stop) else 0.0
    automaton.stop(world)
    out = {**worlds.outcome(world), "time_s": round(world.time_s, 3)}
    if goal == "reach":
        out["success"] = reach_success(out)
    else:
        low, high = stop_band_m
        out["success"] = still_s >= hold_s - 1e-9 and not out["fell"] and out["final_distance_m"] is not None and low < out["final_distance_m"] < high
    return out


def _trial(seed: int, *, library: str, name: str, world: Mapping[str, Any], start: Any, **run: Any) -> dict[str, Any]:
    # A fresh world per trial (0.2 s for the humanoid): a trial's result must not depend on which
    # trials the same worker ran before, and a reused humanoid world carries state across resets.
    w = worlds.make_world(world)
    try:
        worlds.reset(w, seed=seed, start=start)
        return {"seed": seed, **run_episode(Library(library).load(name), w, **run)}
    finally:
        worlds.close(w)


def _median(values: Sequence[float]) -> float | None:
    return round(statistics.median(values), 3) if values else None


def evaluate(library: str, name: str, *, world: Mapping[str, Any], starts: Sequence[Any] = (1, 2, 3), trials: int = 10,
             time_limit_s: float = 120.0, goal: str = "reach", stop_band_m: tuple[float, float] = STOP_BAND_M,
             seed: int = 0, n_jobs: int = -1, progress: bool = True) -> dict[str, Any]:
    """Run ``trials`` seeded trials from each start (see :func:`run_episode`); returns the figures and every trial.

    Trial ``i`` from every start uses seed ``seed + i``.
    """
    if goal not in GOALS:
        raise ValueError(f"goal must be one of {GOALS}, got {goal!r}")
    low, high = stop_band_m
    if not 0 <= low < high:
        raise ValueError(f"stop band must be 0 <= min < max metres, got {stop_band_m!r}")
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
                             library=str(library), name=name, world=world, start=start, time_limit_s=time_limit_s, goal=goal,
                             stop_band_m=(low, high))
        times = [r["time_s"] for r in results if r["success"]]
        per_start[label] = {"start": start, "n_trials": trials, "n_success": len(times), "success_rate": len(times) / trials,
                            "median_time_s": _median(times), "n_reached": sum(r["reached"] for r in results),
                            "n_fell": sum(r["fell"] for r in results),
                            "median_final_distance_m": _median([r["final_distance_m"] for r in results if r["final_distance_m"] is not None])}
        rows += [{"start": label, "trial": i, **r} for i, r in enumerate(results)]
    times = [r["time_s"] for r in rows if r["success"]]
    return {"name": name, "library": str(library), "world": world, "goal": goal, **({"stop_band_m": [low, high]} if goal == "stop" else {}),
            "trials_per_start": trials, "time_limit_s": time_limit_s, "seed": seed, "success_rate": len(times) / len(rows),
            "median_time_s": _median(times), "per_start": per_start, "wall_time_s": round(time.perf_counter() - t0, 2), "trials": rows}


def write_results(figures: Mapping[str, Any], out_dir: str | Path) -> dict[str, str]:
    """Write ``trials.json``, ``trials.csv`` and ``time_to_reach.png`` into ``out_dir``; returns their paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = {"json": out / "trials.json", "csv": out / "trials.csv", "png": out / "time_to_reach.png"}
    write_atomic(paths["json"], json.dumps(figures, indent=1, allow_nan=False) + "\n")
    columns = ["start", "trial", "seed", "success", "time_s", "reached", "fell", "final_distance_m"]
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
        times = [r["time_s"] for r in figures["trials"] if r["start"] == label and r["success"]]
        ax.hist(times, bins=24, range=(0, min(limit, max([60.0, *times]))), color="tab:orange", edgecolor="black")
        stats = figures["per_start"][label]
        ax.set_title(f"Position {label}: {stats['n_success']}/{stats['n_trials']} {'reached' if figures['goal'] == 'reach' else 'stopped'}", fontsize=9)
        ax.set_xlabel("time to reach (s)" if figures["goal"] == "reach" else "time to stop (s)")
        ax.set_ylim(0, top)
    axes[0][0].set_ylabel("runs")
    fig.suptitle(f"{figures['name']} ({figures['world']['id']})", fontsize=10)
    fig.tight_layout()
    save_figure(fig, path)
