"""What the studies print and write: text lines, one JSON object, and the figures (PNG)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Mapping

from hfa.files import save_figure, write_atomic


def without_trials(figures: Any) -> Any:
    """The figures without their per-trial lists (what ``--json`` prints)."""
    if isinstance(figures, Mapping):
        return {k: without_trials(v) for k, v in figures.items() if k != "trials"}
    if isinstance(figures, list):
        return [without_trials(v) for v in figures]
    return figures


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _grid(n: int):
    plt = _pyplot()
    cols = min(4, n)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.0 * cols, 2.6 * rows), sharey=True, squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, list(axes.flat)


def plot_fig5(figures: Mapping[str, Any], path: str | Path, *, method: str = "hfa") -> None:
    """Fig. 5: time to reach the ball, one panel per start pose, over every demonstrator's successful runs
    (stacked by demonstrator); the dashed line is the PRIVILEGED oracle's median."""
    people = figures["demonstrators"]
    labels = figures["starts"]
    fig, axes = _grid(len(labels))
    limit = figures["time_limit_s"]
    for ax, label in zip(axes, labels):
        stacks, names = [], []
        for p in people:
            rows = [r for r in p["methods"][method]["trials"] if r["start"] == label]
            stacks.append([r["time_s"] for r in rows if r["success"]])
            names.append(f"{p['demonstrator']}: {p['profile']['name']}")
        n_ok = sum(len(s) for s in stacks)
        n_all = sum(p["methods"][method]["per_start"][label]["n_trials"] for p in people)
        ax.hist(stacks, bins=20, range=(0, min(limit, 60.0)), stacked=True, label=names, edgecolor="black", linewidth=0.3)
        best = figures["oracle"]["per_start"][label]["median_time_s"]
        if best:
            ax.axvline(best, color="black", linestyle="--", linewidth=1)
        ax.set_title(f"Position {label}: {n_ok}/{n_all} reached", fontsize=8)
        ax.set_xlabel("time to reach (s)", fontsize=8)
    axes[0].set_ylabel("runs")
    axes[0].legend(fontsize=6, loc="upper right")
    fig.suptitle(f"{method}: {figures['n_demonstrators']} simulated demonstrators, {figures['minutes_budget']:g} min each "
                 f"(dashed: privileged oracle)", fontsize=9)
    fig.tight_layout()
    save_figure(fig, path)


def plot_methods(figures: Mapping[str, Any], path: str | Path) -> None:
    """Success rate and median time ratio to the oracle, per demonstrator and method (automaton vs behaviour cloning)."""
    plt = _pyplot()
    people = figures["demonstrators"]
    methods = list(people[0]["methods"])
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.0))
    width = 0.8 / len(methods)
    for j, m in enumerate(methods):
        xs = [i + j * width for i in range(len(people))]
        left.bar(xs, [p["methods"][m]["success_rate"] for p in people], width, label=m)
        right.bar(xs, [p["methods"][m]["median_time_ratio_to_oracle"] or 0.0 for p in people], width, label=m)
    names = [f"{p['demonstrator']}: {p['profile']['name']}" for p in people]
    for ax, title in ((left, "success rate"), (right, "median time / oracle's (privileged)")):
        ax.set_xticks([i + 0.4 - width / 2 for i in range(len(people))], names, rotation=20, fontsize=7)
        ax.set_title(title, fontsize=9)
    left.axhline(figures["success_threshold"], color="black", linestyle=":", linewidth=1)
    right.axhline(1.2, color="black", linestyle=":", linewidth=1)
    left.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, path)


def write_novices(figures: Mapping[str, Any], out_dir: str | Path) -> dict[str, str]:
    """``novices.json`` (every trial), ``fig5.png`` and ``methods.png`` in ``out_dir``; returns their paths."""
    plots = {"fig5": plot_fig5, **({"methods": plot_methods} if len(figures["demonstrators"][0]["methods"]) > 1 else {})}
    return _write(figures, out_dir, "novices", plots)


def novices_lines(figures: Mapping[str, Any]) -> list[str]:
    """The study as text."""
    lines = [f"{figures['k_succeeded']} of {figures['n_demonstrators']} demonstrators succeeded "
             f"(reached the ball in >= {figures['success_threshold']:.0%} of {len(figures['starts'])} x {figures['trials_per_start']} trials)"]
    for p in figures["demonstrators"]:
        methods = ", ".join(f"{m} {v['success_rate']:.0%} ({v['median_time_ratio_to_oracle']}x)" for m, v in p["methods"].items())
        lines.append(f"{p['demonstrator']} {p['profile']['name']}: {'success' if p['success'] else 'FAILED'}, {p['n_examples']} examples, "
                     f"{p['n_directives']} directives, {p['minutes']} min; {methods}")
    oracle = ", ".join(f"{k} {v['median_time_s']} s" for k, v in figures["oracle"]["per_start"].items())
    lines.append(f"oracle (privileged) median times: {oracle}")
    lines.append(f"{figures['wall_time_s']} s wall")
    return lines


def plot_examples(figures: Mapping[str, Any], path: str | Path) -> None:
    """Examples per demonstrator: the hierarchy (its two automata stacked) beside the monolithic automaton;
    hatched: the examples that corrections added while the automaton drove."""
    plt = _pyplot()
    people = figures["demonstrators"]
    fig, ax = plt.subplots(figsize=(1.3 * len(people) + 2, 3.0))
    xs = list(range(len(people)))
    bars = (("hierarchy", 0, -0.2, "hierarchy: approach"), ("hierarchy", 1, -0.2, "hierarchy: approach_and_stop"),
            ("monolithic", 0, 0.2, "monolithic"))
    bottom = {-0.2: [0] * len(people), 0.2: [0] * len(people)}
    for (recipe, phase, dx, label), colour in zip(bars, ("C0", "C1", "C2")):
        rows = [p[recipe]["phases"][phase] for p in people]
        trained = [r["n_examples"] - r["n_correction_examples"] for r in rows]
        ax.bar([x + dx for x in xs], trained, 0.4, bottom=bottom[dx], color=colour, label=label)
        bottom[dx] = [b + t for b, t in zip(bottom[dx], trained)]
        ax.bar([x + dx for x in xs], [r["n_correction_examples"] for r in rows], 0.4, bottom=bottom[dx], color=colour, hatch="//",
               edgecolor="white")
        bottom[dx] = [b + r["n_correction_examples"] for b, r in zip(bottom[dx], rows)]
    ax.set_xticks(xs, [f"{p['demonstrator']}: {p['profile']['name']}" for p in people], rotation=20, fontsize=7)
    ax.set_ylabel("examples (hatched: from corrections)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, path)


def write_hierarchy(figures: Mapping[str, Any], out_dir: str | Path) -> dict[str, str]:
    """``hierarchy.json`` (every trial) and ``examples.png`` in ``out_dir``; returns their paths."""
    return _write(figures, out_dir, "hierarchy", {"examples": plot_examples})


def _write(figures: Mapping[str, Any], out_dir: str | Path, name: str, plots: Mapping[str, Any]) -> dict[str, str]:
    """``NAME.json`` and one ``KEY.png`` per plot in ``out_dir``; returns their paths by key."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = {"json": out / f"{name}.json"}
    write_atomic(paths["json"], json.dumps(figures, indent=1, allow_nan=False) + "\n")
    for key, plot in plots.items():
        paths[key] = out / f"{key}.png"
        plot(figures, paths[key])
    return {k: str(v) for k, v in paths.items()}


def _directives(recipe: Mapping[str, Any]) -> str:
    return f"{recipe['n_directives']} directives ({sum(ph['n_corrections'] for ph in recipe['phases'])} corrections)"


def hierarchy_lines(figures: Mapping[str, Any]) -> list[str]:
    """The comparison as text."""
    lines = []
    for p in figures["demonstrators"]:
        h, m = p["hierarchy"], p["monolithic"]
        lines.append(f"{p['demonstrator']} {p['profile']['name']}: hierarchy {h['n_examples']} examples "
                     f"({' + '.join(str(ph['n_examples']) for ph in h['phases'])}), {_directives(h)}, "
                     f"{h['minutes']} min, {h['success_rate']:.0%} stopped in the band; monolithic {m['n_examples']} examples, "
                     f"{_directives(m)}, {m['minutes']} min, {m['success_rate']:.0%}")
    t = figures["totals"]
    lines.append(f"total: hierarchy {t['hierarchy_examples']} examples, {t['hierarchy_success_rate']:.0%}; monolithic "
                 f"{t['monolithic_examples']} examples, {t['monolithic_success_rate']:.0%}; ratio {t['example_ratio']} "
                 f"(goal <= 0.5 with at least the same success: {'met' if figures['goal_met'] else 'not met'}); "
                 f"top level alone (servo already in the library) {t['top_level_examples']} examples, ratio {t['top_level_example_ratio']}")
    lines.append(f"stop rule taught by: {figures['teacher']}; {figures['wall_time_s']} s wall")
    return lines
