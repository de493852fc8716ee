"""The world registry, like Gymnasium's: ``register``, ``make`` and ``spec`` over versioned ids.

An id is ``namespace/Name-vN`` (``hfa/Toy-v0``, ``humanoid/BallField-v1``): the namespace is the
package that registers it, and the version goes up whenever what a world reports or how it moves
changes, so a journal or a library entry recorded against an id means the same world later. Each
id declares its parameters (:class:`Param`: a type, a default and a range or choices); ``make``
validates the values given and refuses a bad one naming the parameter.

Installed packages add their worlds through the ``hfa.worlds`` entry-point group: each entry is a
function that calls :func:`register`, loaded the first time the registry is looked at, so ``hfa``
imports none of them.
"""

from __future__ import annotations

import importlib
import json
import math
import re
import sys
from dataclasses import dataclass, field, replace
from importlib.metadata import entry_points
from typing import Any, Callable, Mapping, Sequence

from hfa.errors import RegistryError, brief

ID_PATTERN = re.compile(r"^[a-z][a-z0-9_]*/[A-Z][A-Za-z0-9]*-v\d+$")
TYPES = {"bool": bool, "int": int, "float": float, "str": str}


@dataclass(frozen=True)
class Param:
    """One declared parameter of a world id.

    Args:
        name: Keyword the world's factory takes.
        type: ``"bool"``, ``"int"``, ``"float"`` or ``"str"``.
        default: Its value when not given (None: the factory's own default, "not set").
        low, high: Inclusive bounds of a number (None: unbounded on that side).
        choices: The allowed values, if only some are.
        doc: What it means, with its unit.
        noise: ``"sensor"`` or ``"body"`` if a true or non-zero value makes the seed draw noise, so that
            runs from one start differ (sensor noise only for a controller that reads the sensors).
    """

    name: str
    type: str
    default: Any = None
    low: float | None = None
    high: float | None = None
    choices: tuple = ()
    doc: str = ""
    noise: str = ""

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.isidentifier():
            raise RegistryError(f"parameter name must be an identifier, got {self.name!r}")
        if self.type not in TYPES:
            raise RegistryError(f"parameter {self.name!r}: type must be one of {list(TYPES)}, got {self.type!r}")
        if (self.low is not None or self.high is not None) and self.type not in ("int", "float"):
            raise RegistryError(f"parameter {self.name!r}: only numbers have bounds")
        if self.low is not None and self.high is not None and self.low > self.high:
            raise RegistryError(f"parameter {self.name!r}: low {self.low} is above high {self.high}")
        for value in self.choices:
            self._check_value(value, "choice")
        if self.default is not None:
            self._check_value(self.default, "default")
        if self.noise not in ("", "sensor", "body"):
            raise RegistryError(f"parameter {self.name!r}: noise must be '', 'sensor' or 'body', got {self.noise!r}")

    def _check_value(self, value: Any, what: str) -> Any:
        kind = TYPES[self.type]
        ok = isinstance(value, kind) and not (kind is not bool and isinstance(value, bool))
        if kind is float and isinstance(value, int) and not isinstance(value, bool):
            try:
                value, ok = float(value), True
            except OverflowError:  # an integer of 400 digits
                ok = False
        if not ok or (kind is float and not math.isfinite(value)):
            expected = "true or false" if kind is bool else f"a finite {self.type}"
            raise RegistryError(f"parameter {self.name!r}: {what} {brief(value)} is not {expected}")
        if self.low is not None and value < self.low or self.high is not None and value > self.high:
            raise RegistryError(f"parameter {self.name!r}: {what} {brief(value)} is outside [{self.low}, {self.high}]")
        if self.choices and value not in self.choices:
            raise RegistryError(f"parameter {self.name!r}: {what} {brief(value)} is not one of {list(self.choices)}")
        return value

    def check(self, value: Any) -> Any:
        """``value`` if valid (an int given for a float becomes a float), else :class:`RegistryError` naming the parameter."""
        if value is None and self.default is None:
            return None
        return self._check_value(value, "value")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready description (what ``hfa worlds --json`` prints)."""
        out = {"name": self.name, "type": self.type, "default": self.default, "doc": self.doc}
        if self.low is not None or self.high is not None:
            out["range"] = [self.low, self.high]
        if self.choices:
            out["choices"] = list(self.choices)
        if self.noise:
            out["noise"] = self.noise
        return out


@dataclass(frozen=True)
class WorldSpec:
    """A registered world id: how to build it and what parameters it takes.

    ``seeded`` says whether the seed alone varies a run from a given start (a drift, a layout);
    where it does not, only the ``noise`` parameters do. ``evaluation`` holds the parameters an
    evaluation uses unless given others (noise, so that its trials differ). ``demonstrators`` is
    the ``"module:callable"`` of the world's own scripted teachers (a function returning a mapping
    of names to factories of ``choose(current, features)`` protocols; see :func:`demonstrator`), and
    ``oracle`` that of its PRIVILEGED ground-truth controller for reaching the goal (a behaviour
    class, for judging learned ones only); both are loaded only when asked for, so registering a
    world imports nothing. ``kwargs`` holds the validated parameters a world was made with (empty
    in the registry).
    """

    id: str
    entry_point: str
    params: tuple[Param, ...] = ()
    doc: str = ""
    seeded: bool = True
    evaluation: Mapping[str, Any] = field(default_factory=dict)
    demonstrators: str = ""
    oracle: str = ""
    kwargs: Mapping[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """``{"id", "params"}``: how journals, demonstrations and library entries name a world."""
        return {"id": self.id, "params": dict(self.kwargs)}

    def check(self, params: Mapping[str, Any], where: str = "params") -> dict[str, Any]:
        """The parameters with every name known and every value valid; RegistryError names the bad one."""
        if not isinstance(params, Mapping):
            raise RegistryError(f"{self.id}: {where} must be an object, got {params!r}")
        declared = {p.name: p for p in self.params}
        out = {}
        for name, value in params.items():
            if name not in declared:
                raise RegistryError(f"{self.id}: {where}.{name}: not a parameter of this world; known: {sorted(declared)}")
            try:
                out[name] = declared[name].check(value)
            except RegistryError as exc:
                raise RegistryError(f"{self.id}: {where}.{name}: {exc}") from None
        return out

    def identical_trials(self, params: Mapping[str, Any], *, sees: bool = True) -> bool:
        """True when every run from a start is the same whatever the seed: the world is not
        ``seeded`` and no noise parameter is on (sensor noise counts for a controller that ``sees``)."""
        values = {p.name: p.default for p in self.params} | dict(params)
        noisy = any(p.noise and values.get(p.name) and (sees or p.noise != "sensor") for p in self.params)
        return not self.seeded and not noisy


_REGISTRY: dict[str, WorldSpec] = {}
_plugins_loaded = False


def _entry_point(value: str | Callable[..., Any], what: str) -> str:
    if callable(value):
        value = f"{value.__module__}:{value.__qualname__}"
    if not isinstance(value, str) or not re.match(r"^[\w.]+:[\w.]+$", value):
        raise RegistryError(f"{what} must be 'module:callable', got {value!r}")
    return value


def load(entry_point: str) -> Any:
    """The object a ``"module:callable"`` entry point names (its module imported now).

    Raises RegistryError naming the entry point when it is malformed, its module is missing or lacks the name.
    """
    module, _, attr = _entry_point(entry_point, "an entry point").partition(":")
    try:
        found: Any = importlib.import_module(module)
        for part in attr.split("."):
            found = getattr(found, part)
    except (ImportError, AttributeError) as exc:
        raise RegistryError(f"cannot load {entry_point!r}: {exc}") from None
    return found


def register(id: str, entry_point: str | Callable[..., Any], *, params: tuple[Param, ...] = (), doc: str = "",
             seeded: bool = True, evaluation: Mapping[str, Any] | None = None, demonstrators: str | None = None,
             oracle: str | None = None) -> WorldSpec:
    """Register a world id; ``entry_point`` is ``"module:callable"`` (or the callable) taking the parameters as keywords.

    ``seeded``, ``evaluation``, ``demonstrators`` and ``oracle`` are described in :class:`WorldSpec`;
    ``evaluation``'s values are checked like any parameters.

    Registering the same id again with the same entry point and parameters is a no-op; anything
    else under a taken id is refused.
    """
    if not isinstance(id, str) or not ID_PATTERN.match(id):
        raise RegistryError(f"world id {id!r} must look like 'namespace/Name-v0' (lowercase namespace, versioned name)")
    entry_point = _entry_point(entry_point, f"world {id}: entry point")
    extras = {name: _entry_point(value, f"world {id}: {name}") for name, value in (("demonstrators", demonstrators), ("oracle", oracle))
              if value is not None}
    params = tuple(params)
    if not all(isinstance(p, Param) for p in params):
        raise RegistryError(f"world {id}: params must be Param declarations")
    names = [p.name for p in params]
    if len(set(names)) != len(names):
        raise RegistryError(f"world {id}: parameter names repeat: {names}")
    spec = WorldSpec(id, entry_point, params, doc, bool(seeded), **extras)
    spec = replace(spec, evaluation=spec.check(evaluation or {}, "evaluation"))
    if id in _REGISTRY and _REGISTRY[id] != spec:
        raise RegistryError(f"world {id} is already registered with {_REGISTRY[id].entry_point}")
    _REGISTRY[id] = spec
    return spec


def _load_plugins() -> None:
    global _plugins_loaded
    if _plugins_loaded:
        return
    _plugins_loaded = True
    for ep in sorted(entry_points(group="hfa.worlds"), key=lambda e: e.name):
        try:
            ep.load()()
        except Exception as exc:  # one broken plugin must not hide every other world
            print(f"hfa: skipping worlds of {ep.name!r} ({ep.value}): {type(exc).__name__}: {exc}", file=sys.stderr)


def registry() -> dict[str, WorldSpec]:
    """Every registered world, by id (installed plugins included)."""
    _load_plugins()
    return dict(sorted(_REGISTRY.items()))


def spec(id: str) -> WorldSpec:
    """The registry entry of ``id``; an unknown id is refused with the list of known ones."""
    known = registry()
    if id not in known:
        raise RegistryError(f"unknown world id {id!r}; known: {sorted(known)}")
    return known[id]


def make(id: str, **params: Any) -> Any:
    """A new world of the registered ``id`` with the given parameters (validated first).

    The world's ``spec`` holds the id and the parameters, so that it can be named in a file.
    """
    entry = spec(id)
    kwargs = entry.check(params)
    world = load(entry.entry_point)(**{k: v for k, v in kwargs.items() if v is not None})
    world.spec = replace(entry, kwargs=kwargs)
    return world


def demonstrator(id: str, name: str, **kwargs: Any) -> Any:
    """The scripted teacher ``name`` that the world ``id`` registers (a ``choose(current, features)``
    protocol built with ``kwargs``), so that recipes find a world's own teachers by id. A world
    that registers none, or not that one, is refused with the names it has."""
    entry = spec(id)
    known = dict(load(entry.demonstrators)()) if entry.demonstrators else {}
    if name not in known:
        raise RegistryError(f"world {id} registers no demonstrator {name!r}; it has {sorted(known)}")
    return known[name](**kwargs)


def parse_params(items: list[str], option: str = "--param", *, words: Sequence[str] = ()) -> dict[str, Any]:
    """Parameters given on a command line as ``KEY=VALUE``, each value JSON (``servo_noise=true``, ``tick_s=0.05``)
    or one of ``words``, taken as text (``ccp_alpha=cv``)."""
    out = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep:
            raise RegistryError(f"{option}: expected KEY=VALUE, got {item!r}")
        if value in words:
            out[key] = value
            continue
        try:
            out[key] = json.loads(value)
        except ValueError:
            raise RegistryError(f"{option} {key}: {value!r} is not a JSON value (true, 0.05, ...)") from None
    return out


def check_named(named: Any, where: str = "world") -> dict[str, Any]:
    """A world named as ``{"id", "params"}``, checked against the registry; RegistryError names the field."""
    if not isinstance(named, Mapping) or "id" not in named or set(named) - {"id", "params"}:
        raise RegistryError(f"{where}: must be an object with 'id' and 'params', got {named!r}")
    entry = spec(named["id"])
    return {"id": entry.id, "params": entry.check(named.get("params", {}), f"{where}.params")}
