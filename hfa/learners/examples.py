"""Training examples and the paper's rule for collecting them.

Each time the demonstrator directs a *new* behaviour, two examples are stored: the transition
``(S_t, f_t) -> S_t+1`` and the default ``(S_t+1, f_t) -> S_t+1`` ("in the new state, with these
features, stay"). Every example remembers the directive that added it, so undoing the last k
directives removes exactly the examples they added.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Iterable, Mapping

from hfa.errors import brief

KINDS = ("directive", "default", "correction")


@dataclass(frozen=True)
class Example:
    """One labelled transition with its provenance.

    Attributes:
        state: The state the automaton was in.
        features: The feature vector it saw (keys as the automaton names them).
        next_state: The state it should go to.
        time_s: Simulated time at which the example was recorded.
        kind: ``"directive"`` (a transition directed in training), ``"default"`` (the stay example
            that goes with a directive) or ``"correction"`` (a transition corrected while testing).
        directive: Serial number of the directive that added it.
    """

    state: str
    features: Mapping[str, Any]
    next_state: str
    time_s: float
    kind: str
    directive: int

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {"state": self.state, "features": dict(self.features), "next": self.next_state,
                "time_s": self.time_s, "kind": self.kind, "directive": self.directive}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> "Example":
        """Inverse of :meth:`to_dict`; ValueError names the bad field."""
        if not isinstance(data, Mapping):
            raise ValueError(f"an example must be an object, got {type(data).__name__}")
        for key, typ in (("state", str), ("next", str), ("kind", str), ("features", Mapping)):
            if not isinstance(data.get(key), typ):
                raise ValueError(f"example field {key!r} is missing or not a {typ.__name__}: {brief(data.get(key))}")
        if data["kind"] not in KINDS:
            raise ValueError(f"example field 'kind' must be one of {KINDS}, got {brief(data['kind'])}")
        t, d = data.get("time_s"), data.get("directive")
        if isinstance(t, bool) or not isinstance(t, (int, float)) or not 0 <= t < 1e9:  # a comparison, not isfinite: 10**400 is an int
            raise ValueError(f"example field 'time_s' must be a number from 0 to 1e9, got {brief(t)}")
        if isinstance(d, bool) or not isinstance(d, int) or not 0 <= d < 2**53:
            raise ValueError(f"example field 'directive' must be a non-negative integer, got {brief(d)}")
        return cls(data["state"], dict(data["features"]), data["next"], float(t), data["kind"], d)


@dataclass
class ExampleSet:
    """The examples of one automaton, in the order they were added."""

    examples: list[Example] = field(default_factory=list)
    n_directives: int = 0

    def record(self, state: str, next_state: str, features: Mapping[str, Any], *, time_s: float, correction: bool = False,
               seen: Mapping[str, Any] | None = None) -> list[Example]:
        """Apply the paper's rule for one directive and return the examples it added.

        Directing the behaviour already running adds nothing (it is not a *new* behaviour).
        ``seen``: the features the demonstrator decided from, a reaction time before the press
        (default: ``features``). The transition holds them (switch where the person decided); the
        default holds ``features``, where the new behaviour began.
        """
        if next_state == state:
            return []
        self.n_directives += 1
        kind = "correction" if correction else "directive"
        added = [
            Example(state, dict(features if seen is None else seen), next_state, float(time_s), kind, self.n_directives),
            Example(next_state, dict(features), next_state, float(time_s), "default", self.n_directives),
        ]
        self.examples.extend(added)
        return added

    def undo(self, k: int = 1) -> list[Example]:
        """Remove the examples added by the last ``k`` directives that still have examples."""
        if not isinstance(k, int) or k < 0:
            raise ValueError(f"undo needs a non-negative number of directives, got {k!r}")
        directives = sorted({e.directive for e in self.examples})[-k:] if k else []
        gone = set(directives)
        removed = [e for e in self.examples if e.directive in gone]
        self.examples = [e for e in self.examples if e.directive not in gone]
        return removed

    def remove(self, examples: Iterable[Example]) -> None:
        """Remove the given examples (by identity of content), as blame suggests."""
        drop = [e for e in examples]
        kept = list(self.examples)
        for e in drop:
            if e not in kept:
                raise ValueError(f"cannot remove an example that is not in the set: {e}")
            kept.remove(e)
        self.examples = kept

    def states(self) -> set[str]:
        """Every state named by an example, as origin or target."""
        return {e.state for e in self.examples} | {e.next_state for e in self.examples}

    def __len__(self) -> int:
        return len(self.examples)

    def __iter__(self):
        return iter(self.examples)

    def to_list(self) -> list[dict[str, Any]]:
        """JSON-ready form."""
        return [e.to_dict() for e in self.examples]

    @classmethod
    def of(cls, examples: Iterable[Example]) -> "ExampleSet":
        """The set of ``examples``, numbering new directives after the highest one among them."""
        examples = list(examples)
        return cls(examples, max((e.directive for e in examples), default=0))

    @classmethod
    def from_list(cls, items: Iterable[Mapping[str, Any]]) -> "ExampleSet":
        """Inverse of :meth:`to_list`."""
        return cls.of(Example.from_dict(d) for d in items)
