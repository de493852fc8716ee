"""The shared report helpers of ``hfa shaping run``: tables (markdown + CSV), learning-curve plots,
the JSON file, and the small statistics every experiment reports."""

from __future__ import annotations

import csv
import io
import json
import statistics
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from hfa.files import save_figure, write_atomic


def fmt(value: Any) -> str:
    if value is None:
        return "–"
    if isinstance(value, float):
        return f"{value:.3f}"
    return str(value)


def write_table(out_dir: Path, name: str, headers: Sequence[str], rows: Sequence[Sequence[Any]], notes: str = "",
                title: str = "") -> dict[str, str]:
    """``name.md`` (``title`` above the table, ``notes`` below) and ``name.csv`` in ``out_dir``; returns their paths."""
    md = [f"**{title}**", ""] if title else []
    md += ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    md += ["| " + " | ".join(fmt(v) for v in row) + " |" for row in rows]
    buf = io.StringIO()
    writer = csv.writer(buf)
    writer.writerow(headers)
    writer.writerows([[("" if v is None else v) for v in row] for row in rows])
    write_atomic(out_dir / f"{name}.md", "\n".join(md) + ("\n\n" + notes if notes else "") + "\n")
    write_atomic(out_dir / f"{name}.csv", buf.getvalue())
    return {"markdown": str(out_dir / f"{name}.md"), "csv": str(out_dir / f"{name}.csv")}


def plot_curves(path: Path, curves: Mapping[str, Sequence[float]], *, window: int, title: str,
                ylabel: str = "P (moving window)") -> str:
    """Mean learning curves, one line per condition, P per ``window`` cycles (like Fig. 4.3)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4))
    for label, curve in curves.items():
        x = (np.arange(len(curve)) + 1) * window
        ax.plot(x, curve, label=label)
    ax.set_xlabel("cycles")
    ax.set_ylabel(ylabel)
    ax.set_ylim(0, 1)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return str(save_figure(fig, path))


def windowed(correct: Sequence[bool], window: int) -> list[float]:
    """P over consecutive windows of ``window`` cycles (a last partial window is dropped)."""
    a = np.asarray(correct, dtype=float)
    n = len(a) // window
    return a[: n * window].reshape(n, window).mean(axis=1).tolist() if n else []


def mean_curve(curves: Sequence[Sequence[float]]) -> list[float]:
    n = min((len(c) for c in curves), default=0)
    return np.mean([c[:n] for c in curves], axis=0).tolist() if n else []


def mean_sd(values: Sequence[float | None]) -> tuple[float | None, float | None]:
    v = [x for x in values if x is not None]
    if not v:
        return None, None
    return statistics.fmean(v), statistics.stdev(v) if len(v) > 1 else 0.0


def cycles(n: int, scale: float) -> int:
    return max(1, int(round(n * scale)))


def save_results(out_dir: Path, figures: Mapping[str, Any]) -> str:
    path = out_dir / f"{figures['experiment']}.json"
    write_atomic(path, json.dumps(figures, indent=2, default=float) + "\n")
    return str(path)
