"""Contradictions: examples of one classifier that no tree can tell apart but that disagree.

Two examples contradict when the same classifier learns from both (the same state, or any state in
stateless mode), their encoded rows are equal at the trees' resolution (float32, what the splits
compare), and their next states differ. No split separates them, so their leaf decides by vote and
at least one of them is outvoted: usually a wrong button or a press that came late. Each group
lists its examples by label with their times and directives, so a person can see which press was
the slip and drop it (``Session.forget``) or undo it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np

from hfa.features import DONE, FAILED
from hfa.learners.encoding import Encoder
from hfa.learners.examples import Example
from hfa.learners.transition import SHARED


@dataclass(frozen=True)
class Contradiction:
    """Examples with the same encoded features and different next states.

    Attributes:
        state: The state whose classifier learns from them (``"*"`` in stateless mode).
        features: The features they share (those of the earliest one).
        examples: Every example of the group, in the order they were recorded.
    """

    state: str
    features: Mapping[str, Any]
    examples: tuple[Example, ...]

    @property
    def labels(self) -> dict[str, list[Example]]:
        """The examples by next state, the most frequent label first (ties: the earliest first)."""
        by: dict[str, list[Example]] = {}
        for e in self.examples:
            by.setdefault(e.next_state, []).append(e)
        return dict(sorted(by.items(), key=lambda kv: -len(kv[1])))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form: the state, the features, and per label the examples' times, kinds and directives."""
        return {"state": self.state, "features": dict(self.features),
                "labels": {label: [{"time_s": e.time_s, "kind": e.kind, "directive": e.directive} for e in group]
                           for label, group in self.labels.items()}}

    def text(self) -> str:
        """One line for a person: where (the done and failed flags left out), and which label was given when."""
        where = ", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in self.features.items()
                          if k not in (DONE.name, FAILED.name))
        said = "; ".join(f"{label} x{len(group)} (" + ", ".join(f"directive {e.directive} at {e.time_s:.1f} s" for e in group) + ")"
                         for label, group in self.labels.items())
        return f"in {self.state} with {where}: {said}"


def contradictions(examples: Sequence[Example], encoder: Encoder, *, stateless: bool = False) -> list[Contradiction]:
    """Every group of contradicting examples, the group with the most recent example first."""
    groups: dict[tuple, list[int]] = {}
    for i, e in enumerate(examples):
        row = np.asarray(encoder.encode(e.features), dtype=np.float32) + np.float32(0.0)  # -0.0 and 0.0 split alike
        groups.setdefault((SHARED if stateless else e.state, row.tobytes()), []).append(i)
    found = [(members[-1], Contradiction(key[0], dict(examples[members[0]].features), tuple(examples[i] for i in members)))
             for key, members in groups.items() if len({examples[i].next_state for i in members}) > 1]
    return [c for _, c in sorted(found, key=lambda pair: -pair[0])]
