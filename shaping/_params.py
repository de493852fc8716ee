"""Declarative constraints on constructor arguments, checked when a learner is (re)initialised.

As in scikit-learn, ``__init__`` only stores its arguments; :func:`validate` runs in ``reset`` and
raises :class:`~shaping.errors.ParameterError` naming the class, the argument and the bad value.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from shaping.errors import ParameterError


@dataclass(frozen=True)
class Interval:
    """A number in ``[low, high]`` (``None`` = unbounded); ``integer`` demands an int."""

    low: float | None
    high: float | None
    integer: bool = False
    low_open: bool = False
    high_open: bool = False

    def accepts(self, value: Any) -> bool:
        if isinstance(value, bool):
            return False
        if self.integer and not isinstance(value, numbers.Integral):
            return False
        if not isinstance(value, numbers.Real) or not np.isfinite(value):
            return False
        if self.low is not None and (value <= self.low if self.low_open else value < self.low):
            return False
        return self.high is None or (value < self.high if self.high_open else value <= self.high)

    def __str__(self) -> str:
        kind = "an integer" if self.integer else "a number"
        low = "-inf" if self.low is None else self.low
        high = "inf" if self.high is None else self.high
        return f"{kind} in {'(' if self.low_open else '['}{low}, {high}{')' if self.high_open else ']'}"


@dataclass(frozen=True)
class Options:
    """One of a fixed set of values."""

    values: tuple

    def accepts(self, value: Any) -> bool:
        return any(value is v or (type(value) is type(v) and value == v) for v in self.values)

    def __str__(self) -> str:
        return "one of " + ", ".join(repr(v) for v in self.values)


class RandomState:
    """``None``, an int seed or a :class:`numpy.random.Generator`."""

    def accepts(self, value: Any) -> bool:
        return value is None or isinstance(value, np.random.Generator) or (
            isinstance(value, numbers.Integral) and not isinstance(value, bool) and value >= 0)

    def __str__(self) -> str:
        return "None, a non-negative int seed or a numpy Generator"


def validate(owner: str, params: Mapping[str, Any], constraints: Mapping[str, tuple]) -> None:
    """Raise ParameterError for the first argument that none of its constraints accepts."""
    for name, allowed in constraints.items():
        value = params[name]
        if not any(c.accepts(value) for c in allowed):
            raise ParameterError(f"{owner}: {name}={value!r} must be " + " or ".join(str(c) for c in allowed))
