"""Feature declarations: the three kinds of the paper, plus validation of a feature vector.

A feature is declared once (by a world, or by an automaton for its own use) and every vector an
automaton sees is checked against the declarations, so a typo or a NaN fails loudly at the
boundary instead of silently steering a decision tree.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass, field
from typing import Any, Mapping

from hfa.errors import FeatureError, brief

KINDS = ("categorical", "continuous", "toroidal")
MAX_MAGNITUDE = 1e38
"""The largest magnitude of a numeric feature value: the decision trees split on float32 columns."""
PERIOD_RANGE = (1e-6, 1e9)
"""The periods a toroidal feature may have, so that its phase ``2*pi*value/period`` stays finite."""


@dataclass(frozen=True)
class Feature:
    """One observable feature.

    Args:
        name: Unique name within a world or automaton.
        kind: ``"categorical"`` (finite unordered set, booleans included), ``"continuous"``
            (1-D metric) or ``"toroidal"`` (1-D wrap-around, with ``period``).
        values: The allowed values of a categorical feature.
        period: The period of a toroidal feature (e.g. ``2*pi`` for an angle in radians).
        parameters: Names of the feature's parameters (``distance_to(target)``); an automaton
            binds each to a target or to one of its own parameters.
    """

    name: str
    kind: str
    values: tuple = ()
    period: float | None = None
    parameters: tuple[str, ...] = field(default=())

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise FeatureError(f"feature name must be a non-empty string, got {brief(self.name)}")
        name = brief(self.name)
        if not isinstance(self.kind, str) or self.kind not in KINDS:
            raise FeatureError(f"feature {name}: kind must be one of {KINDS}, got {brief(self.kind)}")
        if not isinstance(self.parameters, tuple) or not all(isinstance(p, str) and p for p in self.parameters):
            raise FeatureError(f"feature {name}: parameters must be names, got {brief(self.parameters)}")
        if self.kind == "categorical":
            if not all(isinstance(v, str) or (isinstance(v, numbers.Real) and -MAX_MAGNITUDE <= v <= MAX_MAGNITUDE) for v in self.values):
                raise FeatureError(f"feature {name}: categorical values must be strings, finite numbers or booleans, got {brief(self.values)}")
            if len(self.values) < 1 or len(set(self.values)) != len(self.values):
                raise FeatureError(f"feature {name}: categorical values must be distinct and non-empty, got {brief(self.values)}")
        elif self.values:
            raise FeatureError(f"feature {name}: only categorical features have values")
        if self.kind == "toroidal":
            low, high = PERIOD_RANGE
            if isinstance(self.period, bool) or not isinstance(self.period, (int, float)) or not low <= self.period <= high:
                raise FeatureError(f"feature {name}: toroidal period must be a positive finite number from {low:g} to {high:g}, got {brief(self.period)}")
        elif self.period is not None:
            raise FeatureError(f"feature {name}: only toroidal features have a period")

    def check(self, value: Any) -> Any:
        """Return ``value`` as a plain Python value if valid for this feature, else raise :class:`FeatureError`.

        Worlds may report numpy scalars; the plain value (the declared categorical value, or a
        float) is what examples store and what library files can hold.
        """
        if self.kind == "categorical":
            try:
                return self.values[self.values.index(value)]
            except (ValueError, TypeError):  # not among them (NaN never is), or not comparable
                raise FeatureError(f"feature {brief(self.name)}: value {brief(value)} is not one of {brief(list(self.values))}") from None
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise FeatureError(f"feature {brief(self.name)}: expected a number, got {brief(value)}")
        if not -MAX_MAGNITUDE <= value <= MAX_MAGNITUDE:  # a comparison: NaN fails it, and 10**400 does not overflow
            raise FeatureError(f"feature {brief(self.name)}: value {brief(value)} is not finite, or of magnitude above {MAX_MAGNITUDE:g}")
        if isinstance(value, (int, float)):
            return value
        return int(value) if isinstance(value, numbers.Integral) else float(value)

    def to_dict(self) -> dict:
        """A JSON-ready description (see ``docs/library-format.md``)."""
        out: dict[str, Any] = {"name": self.name, "kind": self.kind}
        if self.kind == "categorical":
            out["values"] = list(self.values)
        if self.kind == "toroidal":
            out["period"] = self.period
        if self.parameters:
            out["parameters"] = list(self.parameters)
        return out

    @classmethod
    def from_dict(cls, data: Mapping) -> "Feature":
        """Inverse of :meth:`to_dict`; raises :class:`FeatureError` on a malformed entry."""
        if not isinstance(data, Mapping):
            raise FeatureError(f"a feature must be an object, got {brief(data)}")
        unknown = set(data) - {"name", "kind", "values", "period", "parameters"}
        if unknown:
            raise FeatureError(f"feature {brief(data.get('name'))}: unknown keys {brief(sorted(unknown))}")
        values = data.get("values", [])
        params = data.get("parameters", [])
        if not isinstance(values, list) or not isinstance(params, list):
            raise FeatureError(f"feature {brief(data.get('name'))}: values and parameters must be lists")
        return cls(
            name=data.get("name"),
            kind=data.get("kind"),
            values=tuple(values),
            period=data.get("period"),
            parameters=tuple(params),
        )


def categorical(name: str, values, *, parameters=()) -> Feature:
    """A categorical feature over a finite unordered set of values."""
    return Feature(name, "categorical", values=tuple(values), parameters=tuple(parameters))


def boolean(name: str, *, parameters=()) -> Feature:
    """A boolean feature (a categorical one over ``False, True``)."""
    return Feature(name, "categorical", values=(False, True), parameters=tuple(parameters))


def continuous(name: str, *, parameters=()) -> Feature:
    """A 1-D metric feature."""
    return Feature(name, "continuous", parameters=tuple(parameters))


def toroidal(name: str, period: float, *, parameters=()) -> Feature:
    """A 1-D wrap-around feature with the given period."""
    return Feature(name, "toroidal", period=float(period), parameters=tuple(parameters))


DONE = boolean("done")
FAILED = boolean("failed")
"""The automatic features: true iff the current state's behaviour is an automaton that raised its flag."""


def check_vector(features: tuple[Feature, ...], vector: Mapping[str, Any]) -> dict[str, Any]:
    """Check a vector against declarations (no missing or extra names, valid values); return its plain values."""
    declared = {f.name for f in features}
    given = set(vector)
    if declared != given:
        missing, extra = sorted(declared - given), sorted(given - declared)
        raise FeatureError(f"feature vector mismatch: missing {brief(missing)}, extra {brief(extra)}")
    return {f.name: f.check(vector[f.name]) for f in features}
