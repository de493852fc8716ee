"""The automaton being trained as an SVG state diagram, rendered on the server.

States sit on a circle (``start`` on top); an arrow is drawn for every transition the examples
teach, labelled with how many examples teach it; each state shows its example count (the
training set of its classifier); the active state is filled. Below, the leaf probabilities behind
the current decision as bars, in room kept for every state, so the panel below does not move
when the classifiers are fitted. Plain SVG in an HTML element: nothing to load in the browser.
"""

from __future__ import annotations

import math
from collections import Counter
from html import escape
from typing import Iterable, Mapping

from hfa.learners.contradictions import contradictions
from hfa.learners.transition import SHARED
from hfa.learners.tree import pruning_text

WIDTH, HEIGHT, RADIUS_PX = 300, 230, 26
ACTIVE, IDLE, EDGE = "#f59f00", "#e7f5ff", "#495057"


def _layout(states: tuple[str, ...]) -> dict[str, tuple[float, float]]:
    cx, cy, r = WIDTH / 2, 112, 80
    n = len(states)
    return {s: (cx + r * math.sin(2 * math.pi * i / n), cy - r * math.cos(2 * math.pi * i / n)) for i, s in enumerate(states)}


def _arrow(a, b, label: str, bend: float) -> str:
    (x1, y1), (x2, y2) = a, b
    dx, dy = x2 - x1, y2 - y1
    d = math.hypot(dx, dy) or 1.0
    ux, uy = dx / d, dy / d
    sx, sy, ex, ey = x1 + ux * RADIUS_PX, y1 + uy * RADIUS_PX, x2 - ux * RADIUS_PX, y2 - uy * RADIUS_PX
    mx, my = (sx + ex) / 2 - uy * bend, (sy + ey) / 2 + ux * bend  # bent, so a->b and b->a do not overlap
    return (f'<path d="M{sx:.0f},{sy:.0f} Q{mx:.0f},{my:.0f} {ex:.0f},{ey:.0f}" fill="none" stroke="{EDGE}" '
            f'stroke-width="1.2" marker-end="url(#hfa-arrow)"/>'
            f'<text x="{mx:.0f}" y="{my:.0f}" font-size="10" fill="{EDGE}" text-anchor="middle">{escape(label)}</text>')


def diagram_svg(states: tuple[str, ...], current: str, examples: Iterable, distribution: Mapping[str, float], mode: str) -> str:
    """The SVG of an automaton's states, taught transitions, active state and current decision.

    Args:
        states: Every state name (start first).
        current: The active state.
        examples: The automaton's examples (``state``, ``next_state`` attributes).
        distribution: Leaf probabilities of the next state, for the decision in ``current``
            (empty before the classifiers are fitted).
        mode: ``"training"`` or ``"testing"``, shown in the title.
    """
    examples = list(examples)
    per_state = Counter(e.state for e in examples)
    taught = Counter((e.state, e.next_state) for e in examples if e.state != e.next_state)
    at = _layout(states)
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT + 16 * len(states) + 8}" '
             f'font-family="sans-serif" data-active="{escape(current)}" data-mode="{escape(mode)}">',
             f'<defs><marker id="hfa-arrow" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="6" markerHeight="6" '
             f'orient="auto-start-reverse"><path d="M0,0 L10,5 L0,10 z" fill="{EDGE}"/></marker></defs>',
             f'<text x="4" y="12" font-size="11" fill="{EDGE}">{escape(mode)} · {len(examples)} examples</text>']
    for (a, b), n in sorted(taught.items()):
        parts.append(_arrow(at[a], at[b], str(n), 14))
    for s in states:
        x, y = at[s]
        fill = ACTIVE if s == current else IDLE
        parts.append(f'<g class="hfa-state" data-state="{escape(s)}"><circle cx="{x:.0f}" cy="{y:.0f}" r="{RADIUS_PX}" '
                     f'fill="{fill}" stroke="{EDGE}" stroke-width="{2.5 if s == current else 1}"/>'
                     f'<text x="{x:.0f}" y="{y - 2:.0f}" font-size="10" text-anchor="middle">{escape(s)}</text>'
                     f'<text x="{x:.0f}" y="{y + 10:.0f}" font-size="9" text-anchor="middle" fill="{EDGE}">{per_state[s]} ex</text></g>')
    y = HEIGHT
    title = f"P(next | {escape(current)}, features):" if distribution else "no classifiers yet: switch to test to fit them"
    parts.append(f'<text x="4" y="{y - 4}" font-size="10" fill="{EDGE}">{title}</text>')
    for s, prob in sorted(distribution.items(), key=lambda kv: -kv[1]):
        parts.append(f'<text x="4" y="{y + 11}" font-size="10">{escape(s)}</text>'
                     f'<rect x="70" y="{y + 2}" width="{200 * prob:.0f}" height="11" fill="{ACTIVE}"/>'
                     f'<text x="{74 + 200 * prob:.0f}" y="{y + 11}" font-size="10">{prob:.2f}</text>')
        y += 16
    parts.append("</svg>")
    return "".join(parts)


def tree_markdown(automaton, state: str) -> str:
    """The learned tree of ``state`` as rules: feature thresholds, leaf probabilities, the examples in each leaf,
    and the examples that contradict each other (same features, different next states)."""
    if not automaton.fitted:
        return f"**{escape(state)}**: no tree yet. Switch to test (T) to fit the classifiers from the examples."
    learner = automaton.learner
    key = SHARED if learner.stateless else state
    tree = learner.trees_.get(key)
    if tree is None:
        return f"**{escape(state)}**: no examples start here, so the automaton stays in it."
    encoder, columns = learner.encoder_, learner.encoder_.column_names
    examples = [e for e in automaton.examples if learner.stateless or e.state == state]
    per_leaf: dict[int, list] = {}
    for e in examples:
        per_leaf.setdefault(tree.leaf(encoder.encode(e.features)), []).append(e)
    lines = [f"**Tree of {escape(state)}**" + (" (stateless: one tree for every state)" if learner.stateless else "")
             + f": {len(examples)} examples"
             + (f", {pruning_text(tree.cv_)}" if tree.cv_ else "")]

    def walk(node: int, depth: int) -> None:
        pad = "&nbsp;" * (4 * depth)
        if tree.left_[node] == -1:
            probs = ", ".join(f"{escape(c)} {p:.2f}" for c, p in sorted(zip(tree.classes_, tree.proba_[node]), key=lambda cp: -cp[1]) if p > 0)
            held = per_leaf.get(node, [])
            times = ", ".join(f"t={e.time_s:.1f}" for e in held[:4]) + (" …" if len(held) > 4 else "")
            lines.append(f"{pad}→ **{probs}** ({len(held)} examples{': ' + times if held else ''})")
            return
        column, threshold = columns[tree.feature_[node]], tree.threshold_[node]
        if "==" in column:  # a one-hot column of a categorical feature: split 0 (not that value) from 1
            feature, value = (escape(part) for part in column.split("==", 1))
            low, high = f"{feature} is not {value}", f"{feature} is {value}"
        else:
            low, high = f"{escape(column)} ≤ {threshold:.3g}", f"{escape(column)} > {threshold:.3g}"
        lines.append(f"{pad}if {low}:")
        walk(tree.left_[node], depth + 1)
        lines.append(f"{pad}if {high}:")
        walk(tree.right_[node], depth + 1)

    walk(0, 0)
    flags = contradictions(examples, encoder, stateless=learner.stateless)
    if flags:
        lines.append(f"**Contradictions ({len(flags)})**, the same features with different next states (the outvoted is the likely slip): "
                     + "; ".join(escape(c.text()) for c in flags[:2]) + (" …" if len(flags) > 2 else ""))
    return "\n\n".join(lines)
