"""Turn a feature vector into the numbers a decision tree splits on.

Continuous features pass through. Toroidal features become (sin, cos) of their phase, so a split
can separate values on either side of the wrap (0.1 and 6.2 rad are neighbours). Categorical
features become one indicator column per value, so a tree never treats them as ordered numbers.
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

from hfa.features import Feature


class Encoder:
    """Encodes vectors for a fixed, ordered list of ``(key, feature)`` pairs."""

    def __init__(self, columns: Sequence[tuple[str, Feature]]) -> None:
        self.columns = tuple(columns)
        names: list[str] = []
        for key, f in self.columns:
            if f.kind == "continuous":
                names.append(key)
            elif f.kind == "toroidal":
                names += [f"sin({key})", f"cos({key})"]
            else:
                names += [f"{key}=={v!r}" for v in f.values]
        self.column_names = tuple(names)
        # Precompiled per-feature steps keep encode() a tight loop (it runs on every tick).
        self._steps = [(key, f.kind, (2 * math.pi / f.period) if f.kind == "toroidal" else f.values) for key, f in self.columns]

    @property
    def width(self) -> int:
        """Number of encoded columns."""
        return len(self.column_names)

    def encode(self, vector: Mapping[str, Any]) -> list[float]:
        """The encoded row for one vector (already checked against the declarations)."""
        row: list[float] = []
        for key, kind, arg in self._steps:
            v = vector[key]
            if kind == "continuous":
                row.append(float(v))
            elif kind == "toroidal":
                row.append(math.sin(v * arg))
                row.append(math.cos(v * arg))
            else:
                row.extend(1.0 if v == c else 0.0 for c in arg)
        return row
