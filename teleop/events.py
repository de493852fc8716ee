"""The records a session emits: one ``begin`` that says how to rebuild it, then timed directives.

The journal writes them one per line and a demonstration file keeps them in a list, so both are
validated here, by one piece of code, with errors that name the place (``phases[0].events[3].state``).
Every directive carries ``tick``: the session's tick count (ticks since the session began, across
episodes) when it was given. The formats are documented in ``docs/teleop.md``.
"""

from __future__ import annotations

import hashlib
import json
from typing import Any, Mapping

from hfa.automaton import FLAGS, START, FeatureUse
from hfa.behaviors.atomic import ATOMIC
from hfa.errors import Error, brief, cut
from hfa.features import DONE, FAILED, Feature, check_vector
from hfa.files import check_path
from hfa.learners.examples import Example
from hfa.learners.transition import TransitionLearner
from teleop.worlds import check_spec, check_start

OPS = ("reset", "direct", "test", "train", "undo", "forget", "save")
"""The directives, in the order the session's methods are documented."""

_FIELDS = {
    "reset": {"seed", "start", "bindings"},
    "direct": {"state", "examples"},
    "test": set(),
    "train": set(),
    "undo": {"k", "removed"},
    "forget": {"examples"},
    "save": {"name"},
}
_OPTIONAL = {"direct": {"examples"}, "undo": {"removed"}, "reset": {"bindings"}}
BEGIN_FIELDS = ("name", "states", "features", "learner", "examples", "uses", "seed", "start", "world")
OPTIONAL_BEGIN_FIELDS = ("parameters", "bindings", "reaction_s")
"""A parameterised automaton's own parameters, what they are bound to in the first episode, and
the reaction time the session compensates."""
MAX_REACTION_S = 5.0
"""The longest reaction time a session compensates."""
MAX_EVENTS = 1_000_000
MAX_TICKS = 100_000
"""The most ticks a session may run (2 h 47 min at the default tick of 0.1 s). Records and
demonstrations may not ask for later ticks, so replaying or resuming any file ends (issue 14)."""


def jsonable(value: Any) -> Any:
    """``value`` with numpy scalars turned into Python ones (worlds may report numpy numbers)."""
    if isinstance(value, Mapping):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if hasattr(value, "item") and not isinstance(value, (str, bytes)):
        return value.item()
    return value


def examples_digest(examples: list[Mapping[str, Any]]) -> str:
    """SHA-256 of a list of examples in canonical JSON: what replays are compared by."""
    text = json.dumps(jsonable(examples), sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()


def entry_digest(entry: Mapping[str, Any]) -> str:
    """SHA-256 of what a library automaton was taught (states, features, learner, examples; canonical JSON).

    The compiled trees are left out: they follow from the examples, and their floats may differ
    between scikit-learn versions while the automaton taught is the same.
    """
    taught = {k: entry[k] for k in ("parameters", "states", "features", "learner", "examples")}
    return hashlib.sha256(json.dumps(taught, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


def _int(value: Any, where: str, low: int = 0, high: int = 2**53) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise ValueError(f"{where}: {brief(value)} is not a whole number from {low} to {high}")
    return value


def check_tick(value: Any, where: str) -> int:
    """A session tick: a whole number from 0 to :data:`MAX_TICKS`; ValueError names the place."""
    return _int(value, where, 0, MAX_TICKS)


def _examples(value: Any, where: str, states: tuple[str, ...], features: tuple[Feature, ...]) -> list[dict[str, Any]]:
    if not isinstance(value, list):
        raise ValueError(f"{where}: must be a list of examples, got {type(value).__name__}")
    out = []
    for i, raw in enumerate(value):
        try:
            e = Example.from_dict(raw)
            check_vector(features, e.features)
        except ValueError as exc:
            raise ValueError(f"{where}[{i}]: {exc}") from None
        for s in (e.state, e.next_state):
            if s not in states:
                raise ValueError(f"{where}[{i}]: names unknown state {brief(s)}; states: {brief(list(states))}")
        out.append(e.to_dict())
    return out


def state_names(begin: Mapping[str, Any]) -> tuple[str, ...]:
    """Every state a directive of this session may name."""
    return (START, *begin["states"], *FLAGS)


def declared_features(begin: Mapping[str, Any]) -> tuple[Feature, ...]:
    """The feature vector every example of this (checked) session holds: its features under their
    keys (a parameterised one as ``name(p=target)``, as the automaton reads it), then done and failed."""
    uses = [FeatureUse(Feature.from_dict({k: v for k, v in f.items() if k != "bindings"}), f.get("bindings", {}))
            for f in begin["features"]]
    return (*(Feature(u.key, u.feature.kind, u.feature.values, u.feature.period) for u in uses), DONE, FAILED)


def check_library(value: Any, where: str) -> str | None:
    """A record's ``library``: None or a usable path; ValueError names the place."""
    if value is None:
        return None
    if not isinstance(value, str):
        raise ValueError(f"{where}: must be a path or null, got {brief(value)}")
    check_path(value, where)
    return value


def check_name(name: Any, where: str) -> str:
    """An automaton name a session may save under: a non-empty string without surrounding
    spaces that is not a reserved state name; ValueError names the place and the value."""
    if not isinstance(name, str) or not name or name != name.strip() or name in (START, *FLAGS):
        raise ValueError(f"{where}: {brief(name)} is not a valid automaton name")
    return name


def check_begin(begin: Any, where: str) -> dict[str, Any]:
    """Validate a ``begin`` record (how to rebuild a session); ValueError names the field and value."""
    if not isinstance(begin, Mapping):
        raise ValueError(f"{where}: must be an object")
    missing = [k for k in BEGIN_FIELDS if k not in begin]
    unknown = set(begin) - set(BEGIN_FIELDS) - set(OPTIONAL_BEGIN_FIELDS) - {"op", "seq", "library", "format", "format_version"}
    if missing or unknown:
        raise ValueError(f"{where}: missing fields {missing}, unknown fields {sorted(unknown)}")
    check_name(begin["name"], f"{where}.name")
    states = begin["states"]
    if not isinstance(states, Mapping) or not states:
        raise ValueError(f"{where}.states: must be a non-empty object of state name -> behaviour")
    for s, ref in states.items():
        if not isinstance(s, str) or not s or s in (START, *FLAGS):
            raise ValueError(f"{where}.states.{cut(str(s))}: the name is empty or reserved")
        if isinstance(ref, Mapping) and "bindings" in ref:
            _bindings(ref["bindings"], f"{where}.states.{cut(s)}.bindings")
            ref = {k: v for k, v in ref.items() if k != "bindings"}
        if not isinstance(ref, Mapping) or len(ref) != 1 or next(iter(ref)) not in ("atomic", "automaton") or not isinstance(next(iter(ref.values())), str):
            raise ValueError(f'{where}.states.{cut(s)}: must be {{"atomic": NAME}} or {{"automaton": NAME}}, got {brief(ref)}')
        if "atomic" in ref and ref["atomic"] not in ATOMIC:
            raise ValueError(f"{where}.states.{cut(s)}.atomic: unknown atomic behaviour {brief(ref['atomic'])}; known: {sorted(ATOMIC)}")
    if not isinstance(begin["features"], list):
        raise ValueError(f"{where}.features: must be a list of feature declarations")
    names = set()
    for i, raw in enumerate(begin["features"]):
        if isinstance(raw, Mapping) and "bindings" in raw:
            _bindings(raw["bindings"], f"{where}.features[{i}].bindings")
            raw = {k: v for k, v in raw.items() if k != "bindings"}
        try:
            feature = Feature.from_dict(raw)
        except Error as exc:
            raise ValueError(f"{where}.features[{i}]: {exc}") from None
        if feature.name in names or feature.name in FLAGS:
            raise ValueError(f"{where}.features[{i}].name: {brief(feature.name)} is repeated or reserved")
        names.add(feature.name)
    params = begin.get("parameters", [])
    if not isinstance(params, list) or not all(isinstance(p, str) and p for p in params):
        raise ValueError(f"{where}.parameters: must be a list of parameter names, got {brief(params)}")
    _bindings(begin.get("bindings", {}), f"{where}.bindings")
    reaction = begin.get("reaction_s", 0.0)
    if isinstance(reaction, bool) or not isinstance(reaction, (int, float)) or not 0 <= reaction <= MAX_REACTION_S:
        raise ValueError(f"{where}.reaction_s: must be a number of seconds in [0, {MAX_REACTION_S:g}], got {brief(reaction)}")
    learner = begin["learner"]
    if not isinstance(learner, Mapping) or set(learner) - set(TransitionLearner().get_params()):
        raise ValueError(f"{where}.learner: must be an object with keys among {sorted(TransitionLearner().get_params())}, got {brief(learner)}")
    try:
        TransitionLearner(**learner).validate()
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{where}.learner: {exc}") from None
    _examples(begin["examples"], f"{where}.examples", state_names(begin), declared_features(begin))
    uses = begin["uses"]
    if not isinstance(uses, Mapping) or not all(isinstance(v, str) and len(v) == 64 for v in uses.values()):
        raise ValueError(f"{where}.uses: must map automaton names to SHA-256 digests, got {brief(uses)}")
    _int(begin["seed"], f"{where}.seed")
    check_start(begin["start"], f"{where}.start")
    if begin["world"] is not None:
        check_spec(begin["world"], f"{where}.world")
    check_library(begin.get("library"), f"{where}.library")
    return dict(begin)


def _bindings(value: Any, where: str) -> None:
    if not isinstance(value, Mapping) or not all(isinstance(k, str) and isinstance(v, str) and v for k, v in value.items()):
        raise ValueError(f"{where}: must map parameters to target names, got {brief(value)}")


def check_event(event: Any, where: str, states: tuple[str, ...], features: tuple[Feature, ...], after_tick: int = 0) -> dict[str, Any]:
    """Validate one directive record; ticks must not go backwards. ValueError names the field and value.

    ``features`` (:func:`declared_features`) are what the examples the record carries must hold.
    """
    if not isinstance(event, Mapping):
        raise ValueError(f"{where}: must be an object")
    op = event.get("op")
    if op not in OPS:
        raise ValueError(f"{where}.op: must be one of {list(OPS)}, got {brief(op)}")
    fields = _FIELDS[op]
    missing = fields - _OPTIONAL.get(op, set()) - set(event)
    unknown = set(event) - fields - {"op", "tick", "seq", "library"}
    if missing or unknown:
        raise ValueError(f"{where}: a {op!r} record needs {sorted(fields)}; missing {sorted(missing)}, unknown {brief(sorted(unknown))}")
    tick = check_tick(event.get("tick"), f"{where}.tick")
    check_library(event.get("library"), f"{where}.library")
    if tick < after_tick:
        raise ValueError(f"{where}.tick: {tick} is before the previous record's tick {after_tick}")
    if op == "reset":
        _int(event["seed"], f"{where}.seed")
        check_start(event["start"], f"{where}.start")
        _bindings(event.get("bindings", {}), f"{where}.bindings")
    elif op == "direct":
        if not isinstance(event["state"], str) or event["state"] not in states:
            raise ValueError(f"{where}.state: {brief(event['state'])} is not a state; states: {brief(list(states))}")
        if "examples" in event:
            _examples(event["examples"], f"{where}.examples", states, features)
    elif op == "undo":
        _int(event["k"], f"{where}.k", 0, MAX_EVENTS)
        if "removed" in event:
            _int(event["removed"], f"{where}.removed")
    elif op == "forget":
        _examples(event["examples"], f"{where}.examples", states, features)
    elif op == "save":
        check_name(event["name"], f"{where}.name")
    return dict(event)
