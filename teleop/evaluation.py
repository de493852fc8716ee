"""``hfa eval``: run a library automaton from start poses, as the paper's Fig. 5 evaluation.

Each trial builds a fresh world, resets it with the trial's seed at a start pose, takes a fresh
copy of the automaton (loaded once from the library) and lets it drive until the robot reaches the
ball, falls, or the time limit passes. The automaton only needs an :class:`hfa.world.World`, so
the same evaluation serves the toy world and the humanoid. Trials run in parallel through
:func:`hfa.runner.run_trials` (locally or on a Dask cluster); results go to JSON and CSV, and a
PNG has one time-to-reach histogram per start pose, side by side like Fig. 5.

Identical runs are never reported as independent trials: in a world without noise one trial per
start is run, and the figures say so. Where the world registers one, the PRIVILEGED ground-truth
controller (the humanoid's :mod:`humanoid.oracle`) runs from the same starts, and each start's median time is
also given as a ratio to the oracle's.
"""

from __future__ import annotations

import copy
import csv
import io
import json
import statistics
import time
from pathlib import Path
from typing import Any, Mapping, Sequence

from hfa import registry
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


def identical_note(world: Mapping[str, Any]) -> str:
    """What ``hfa eval`` says when every trial from a start would be the same run."""
    knobs = worlds.noise_params(world)
    hint = f" (give one of its noise parameters, {', '.join(knobs)}, with --param for independent trials)" if knobs else ""
    return f"this world has no noise, so every trial from a start would be the same run: one trial per start was run{hint}"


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


def _trial(index: int, *, behavior: Behavior, world: Mapping[str, Any], starts: Sequence[Any], trials: int, first_seed: int,
           **run: Any) -> dict[str, Any]:
    # A fresh world per trial (0.2 s for the humanoid): a trial's result must not depend on which
    # trials the same worker ran before, and a reused humanoid world carries state across resets.
    # The behaviour is copied for the same reason (in-process runs would share it otherwise).
    start, i = starts[index // trials], index % trials
    w = worlds.make_world(world)
    try:
        worlds.reset(w, seed=first_seed + i, start=start)
        return {"start": worlds.start_label(start), "trial": i, "seed": first_seed + i,
                **run_episode(copy.deepcopy(behavior), w, **run)}
    finally:
        worlds.close(w)


def _median(values: Sequence[float]) -> float | None:
    return round(statistics.median(values), 3) if values else None


def run_trials_from(behavior: Behavior, *, world: Mapping[str, Any], starts: Sequence[Any], trials: int, seed: int = 0,
                    time_limit_s: float = 120.0, goal: str = "reach", stop_band_m: tuple[float, float] = STOP_BAND_M,
                    n_jobs: int = -1, scheduler: str | None = None, progress: bool = True,
                    description: str = "trials") -> list[dict[str, Any]]:
    """One row per trial of ``behavior`` (trial ``i`` from every start: seed ``seed + i``), starts in order.

    The behaviour goes to the workers as it is, so a cluster's workers need no library file.
    """
    return run_trials(_trial, len(starts) * trials, seed=0, n_jobs=n_jobs, scheduler=scheduler, progress=progress,
                      description=description, behavior=behavior, world=world, starts=list(starts), trials=trials, first_seed=seed,
                      time_limit_s=time_limit_s, goal=goal, stop_band_m=tuple(stop_band_m))


def summarize(rows: Sequence[Mapping[str, Any]], starts: Sequence[Any]) -> dict[str, dict[str, Any]]:
    """Per start label: trials, successes, success rate, median time of the successes, reached, fell, median final distance."""
    per_start = {}
    for start in starts:
        label = worlds.start_label(start)
        results = [r for r in rows if r["start"] == label]
        times = [r["time_s"] for r in results if r["success"]]
        per_start[label] = {"start": start, "n_trials": len(results), "n_success": len(times),
                            "success_rate": len(times) / len(results), "median_time_s": _median(times),
                            "n_reached": sum(r["reached"] for r in results), "n_fell": sum(r["fell"] for r in results),
                            "median_final_distance_m": _median([r["final_distance_m"] for r in results])}
    return per_start


def has_oracle(world: Mapping[str, Any], goal: str) -> bool:
    """Whether the task has a ground-truth controller to compare with: reaching the goal in a world
    that registers one (``oracle`` in :func:`hfa.registry.register`; the humanoid's ball field)."""
    return goal == "reach" and bool(registry.spec(world["id"]).oracle)


def oracle_times(world: Mapping[str, Any], starts: Sequence[Any], *, trials: int, seed: int = 0, time_limit_s: float = 120.0,
                 n_jobs: int = -1, scheduler: str | None = None, progress: bool = True, controller: str | None = None) -> dict[str, Any]:
    """PRIVILEGED: the median time per start of the ground-truth controller the world registers
    (the humanoid's :class:`humanoid.oracle.BallServoOracle`), or of ``controller`` (``"module:Class"``,
    e.g. ``humanoid.oracle:ArcServoOracle``) in its place.

    It does not look through the cameras, so in a world whose only noise is the camera's its
    trials are one run, and one trial per start is run.
    """
    controller = controller or registry.spec(world["id"]).oracle
    if not controller:
        raise ValueError(f"world {world['id']} registers no oracle (a ground-truth controller to compare with)")
    n = 1 if worlds.identical_trials(world, sees=False) else trials
    rows = run_trials_from(registry.load(controller)(), world=world, starts=starts, trials=n, seed=seed, time_limit_s=time_limit_s,
                           n_jobs=n_jobs, scheduler=scheduler, progress=progress, description="oracle (privileged)")
    per_start = summarize(rows, starts)
    return {"privileged": True, "controller": controller.replace(":", "."), "trials_per_start": n,
            "per_start": {label: {k: s[k] for k in ("n_trials", "n_success", "median_time_s")} for label, s in per_start.items()}}


def add_oracle_ratios(figures: dict[str, Any], oracle: Mapping[str, Any]) -> None:
    """Add ``median_time_ratio_to_oracle`` per start and overall to evaluation figures.

    Each successful trial's time is divided by the oracle's median time from the same start; a
    start's ratio, and the overall one, are the medians of those quotients (None without successes).
    """
    figures["oracle"] = oracle
    ratios: list[float] = []
    for label, stats in figures["per_start"].items():
        best = oracle["per_start"][label]["median_time_s"]
        mine = [r["time_s"] / best for r in figures["trials"] if r["start"] == label and r["success"]] if best else []
        stats["oracle_median_time_s"] = best
        stats["median_time_ratio_to_oracle"] = _median(mine)
        ratios += mine
    figures["median_time_ratio_to_oracle"] = _median(ratios)


def evaluate(library: str, name: str, *, world: Mapping[str, Any], starts: Sequence[Any] = (1, 2, 3), trials: int = 10,
             time_limit_s: float = 120.0, goal: str = "reach", stop_band_m: tuple[float, float] = STOP_BAND_M,
             seed: int = 0, n_jobs: int = -1, scheduler: str | None = None, oracle: bool | None = None,
             oracle_controller: str | None = None, progress: bool = True) -> dict[str, Any]:
    """Run ``trials`` seeded trials from each start (see :func:`run_episode`); returns the figures and every trial.

    Trial ``i`` from every start uses seed ``seed + i``. In a world where every trial from a start
    would be the same run (:func:`teleop.worlds.identical_trials`), one trial per start is run and
    the figures say so (``identical_trials``, ``trials_requested``). ``oracle`` (default: where the
    task has one, :func:`has_oracle`) adds the ground-truth controller's times and the ratios to them;
    ``oracle_controller`` times another privileged controller in its place (see :func:`oracle_times`).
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
    oracle = has_oracle(world, goal) if oracle is None else oracle
    if oracle and not has_oracle(world, goal):
        raise ValueError(f"no oracle for goal {goal!r} in {world['id']} (only for reaching the goal, in worlds that register one)")
    if oracle_controller is not None:
        if not oracle:
            raise ValueError("an oracle controller was given, but the oracle is off")
        try:
            registry.load(oracle_controller)
        except (ImportError, AttributeError, ValueError) as exc:
            raise ValueError(f"oracle controller {oracle_controller!r}: cannot load it ({exc})") from None
    automaton = Library(library).load(name)  # fail before starting workers
    identical = worlds.identical_trials(world)
    n = 1 if identical else trials
    t0 = time.perf_counter()
    rows = run_trials_from(automaton, world=world, starts=starts, trials=n, seed=seed, time_limit_s=time_limit_s, goal=goal,
                           stop_band_m=(low, high), n_jobs=n_jobs, scheduler=scheduler, progress=progress, description=name)
    times = [r["time_s"] for r in rows if r["success"]]
    figures = {"name": name, "library": str(library), "world": world, "goal": goal, **({"stop_band_m": [low, high]} if goal == "stop" else {}),
               "trials_per_start": n, "trials_requested": trials, "identical_trials": identical,
               **({"note": identical_note(world)} if identical else {}), "time_limit_s": time_limit_s, "seed": seed,
               "success_rate": len(times) / len(rows), "median_time_s": _median(times), "per_start": summarize(rows, starts),
               "trials": rows}
    if oracle:
        add_oracle_ratios(figures, oracle_times(world, starts, trials=n, seed=seed, time_limit_s=time_limit_s, n_jobs=n_jobs,
                                                scheduler=scheduler, progress=progress, controller=oracle_controller))
    figures["wall_time_s"] = round(time.perf_counter() - t0, 2)
    return figures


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
        if stats.get("oracle_median_time_s"):
            ax.axvline(stats["oracle_median_time_s"], color="black", linestyle="--", label="oracle (privileged)")
        ax.set_title(f"Position {label}: {stats['n_success']}/{stats['n_trials']} {'reached' if figures['goal'] == 'reach' else 'stopped'}", fontsize=9)
        ax.set_xlabel("time to reach (s)" if figures["goal"] == "reach" else "time to stop (s)")
        ax.set_ylim(0, top)
    axes[0][0].set_ylabel("runs")
    if "oracle" in figures:
        axes[0][0].legend(fontsize=7, loc="upper left")
    fig.suptitle(f"{figures['name']} ({figures['world']['id']})", fontsize=10)
    fig.tight_layout()
    save_figure(fig, path)
