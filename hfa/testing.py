"""Test doubles and a contract checker for code built on :mod:`hfa`.

``ScriptedBehaviour`` records its life cycle into a shared log and raises flags on chosen pulses
(like py_trees' ``StatusQueue``); ``ScriptedWorld`` is a world whose features a test sets by hand.
``check_behaviour`` runs the behaviour contract over any behaviour, so every registered atomic
behaviour (and a world's own) can be checked the same way.
"""

from __future__ import annotations

from typing import Any, Mapping

from hfa.behaviors.base import Behavior
from hfa.errors import Error, UnboundParameter
from hfa.features import Feature
from hfa.world import Motion, World


class ScriptedBehaviour(Behavior):
    """A behaviour that logs ``(event, name)`` for start, pulse and stop, and raises scripted flags.

    Args:
        name: Name logged with each event.
        log: The list events are appended to (share one list between behaviours to see the order).
        flags: Flag to raise (``"done"`` or ``"failed"``) by pulse number, counted from 1 after each start.
        parameters: The behaviour's parameter names; the bindings given at start are kept in
            ``started_with``.
    """

    def __init__(self, name: str, log: list | None = None, *, flags: Mapping[int, str] | None = None,
                 parameters: tuple[str, ...] = ()) -> None:
        super().__init__()
        self.name = name
        self.log = log if log is not None else []
        self.flags = dict(flags or {})
        self.parameters = tuple(parameters)
        self.n_pulses = 0
        self.started_with: list[dict[str, str]] = []

    def on_start(self, world: World) -> None:
        self.n_pulses = 0
        self.started_with.append(dict(self.bindings))
        self.log.append(("start", self.name))

    def on_pulse(self, world: World) -> None:
        self.n_pulses += 1
        self.log.append(("pulse", self.name))
        if self.n_pulses in self.flags:
            self._raise_flag(self.flags[self.n_pulses])

    def on_stop(self, world: World) -> None:
        self.log.append(("stop", self.name))


class RecordingBody:
    """A body that keeps every locomotion command it was given."""

    def __init__(self) -> None:
        self.motions: list[Motion] = []

    def locomote(self, motion: Motion) -> None:
        self.motions.append(Motion(motion))


class ScriptedWorld(World):
    """A world whose feature values a test sets in ``values`` (and ``measures`` for parameterised ones).

    Args:
        features: The declared features.
        values: Current values of the features without parameters.
        measures: Values of parameterised features, by ``(name, ((param, target), ...))`` with the
            bindings sorted.
        targets: Names parameters may be bound to.
        log: If given, ``("observe", None)`` is appended on every :meth:`observe`.
    """

    def __init__(self, features: tuple[Feature, ...] = (), values: Mapping[str, Any] | None = None, *,
                 measures: Mapping[tuple, Any] | None = None, targets: tuple[str, ...] = (), log: list | None = None) -> None:
        self._features = tuple(features)
        self.values = dict(values or {})
        self.measures = dict(measures or {})
        self._targets = tuple(targets)
        self.log = log
        self.body = RecordingBody()
        self._time_s = 0.0

    @property
    def features(self) -> tuple[Feature, ...]:
        return self._features

    @property
    def targets(self) -> tuple[str, ...]:
        return self._targets

    def observe(self) -> dict[str, Any]:
        if self.log is not None:
            self.log.append(("observe", None))
        return dict(self.values)

    def measure(self, name: str, bindings: Mapping[str, str]) -> Any:
        key = (name, tuple(sorted(bindings.items())))
        if key not in self.measures:
            raise KeyError(f"ScriptedWorld has no value for {name}{dict(bindings)}")
        return self.measures[key]

    def tick(self) -> None:
        self._time_s += self.tick_s

    @property
    def time_s(self) -> float:
        return self._time_s

    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None) -> None:
        self._time_s = 0.0


def check_behaviour(behavior: Behavior, world: World, bindings: Mapping[str, str] | None = None, *, n_pulses: int = 3) -> None:
    """Check the behaviour contract on a fresh behaviour; raise :class:`Error` naming the first breach.

    The contract: pulsing before start is refused; start with a parameter unbound raises
    :class:`UnboundParameter`; start clears both flags; running is true from start to stop; stop
    is idempotent; a restart clears the flags again.
    """
    bindings = dict(bindings or {})
    if behavior.running:
        raise Error(f"{behavior!r}: running before it was started")
    try:
        behavior.pulse(world)
    except Error:
        pass
    else:
        raise Error(f"{behavior!r}: accepted a pulse before start")
    if behavior.parameters:
        try:
            behavior.start(world, {})
        except UnboundParameter:
            pass
        else:
            raise Error(f"{behavior!r}: started with parameters {behavior.parameters} unbound")
    for _ in range(2):
        behavior.start(world, bindings)
        if behavior.done or behavior.failed or not behavior.running:
            raise Error(f"{behavior!r}: after start, done={behavior.done}, failed={behavior.failed}, running={behavior.running}")
        for _ in range(n_pulses):
            behavior.pulse(world)
            world.tick()
        behavior.stop(world)
        behavior.stop(world)
        if behavior.running:
            raise Error(f"{behavior!r}: still running after stop")
