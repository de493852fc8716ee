"""Test doubles and a contract checker for code built on :mod:`hfa`.

``ScriptedBehaviour`` records its life cycle into a shared log and raises flags on chosen pulses
(like py_trees' ``StatusQueue``); ``ScriptedWorld`` is a world whose features a test sets by hand.
``check_behaviour`` runs the behaviour contract over any behaviour, so every registered atomic
behaviour (and a world's own) can be checked the same way; ``check_world`` runs the world
contract over any world, as Gymnasium's ``check_env`` does over environments.
"""

from __future__ import annotations

import itertools
from typing import Any, Mapping

import numpy as np

from hfa.behaviors.atomic import ATOMIC, make_atomic
from hfa.behaviors.base import Behavior
from hfa.errors import Error, FeatureError, UnboundParameter
from hfa.features import Feature, check_vector
from hfa.world import EnvStep, Focus, GroundTruth, GymEnvironment, Motion, Shape, Truth, Views, World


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
    """A body that keeps every locomotion command and every named action (:func:`hfa.behaviors.action`) it was given."""

    def __init__(self) -> None:
        self.motions: list[Motion] = []
        self.actions: list[str | None] = []

    def locomote(self, motion: Motion) -> None:
        self.motions.append(Motion(motion))

    def perform(self, name: str | None) -> None:
        self.actions.append(name)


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


def _values(world: World) -> dict[str, Any]:
    out = dict(check_vector(tuple(f for f in world.features if not f.parameters), world.observe()))
    for f in (f for f in world.features if f.parameters):
        for combo in itertools.product(world.targets, repeat=len(f.parameters)):
            bindings = dict(zip(f.parameters, combo))
            out[f"{f.name}{bindings}"] = f.check(world.measure(f.name, bindings))
    return out


def check_world(world: World, *, seed: int = 0, n_ticks: int = 3) -> None:
    """Check the world contract; raise :class:`Error` naming the first breach.

    The contract: declared features with unique names; ``observe`` gives exactly the plain ones,
    valid, and ``measure`` every parameterised one bound to every target, while a binding to an
    unknown target raises KeyError; every declared behaviour is a registered atomic behaviour that
    runs in the world; a seeded reset is repeatable, every named start is accepted, a tick
    advances the clock by ``tick_s``; the optional ground truth and views give what they declare; a
    Gymnasium environment's observation is in its space and its last step an :class:`EnvStep`, none
    after a reset; ``close`` is safe twice.
    """
    try:
        _check_world(world, seed, n_ticks)
    except (AttributeError, FeatureError, KeyError, TypeError, ValueError) as exc:
        raise Error(f"{type(world).__name__}: {type(exc).__name__}: {exc}") from None


def _check_world(world: World, seed: int, n_ticks: int) -> None:
    name = type(world).__name__
    if not isinstance(world, World):
        raise Error(f"{name} is not an hfa.world.World")
    features = world.features
    if not all(isinstance(f, Feature) for f in features) or len({f.name for f in features}) != len(features):
        raise Error(f"{name}: features must be Feature declarations with unique names, got {features!r}")
    targets = world.targets
    if not all(isinstance(t, str) and t for t in targets) or len(set(targets)) != len(targets):
        raise Error(f"{name}: targets must be distinct names, got {targets!r}")
    unknown = [b for b in world.behaviors if b not in ATOMIC]
    if unknown:
        raise Error(f"{name}: declares behaviours {unknown} that are not registered atomic behaviours; known: {sorted(ATOMIC)}")
    for f in features:
        if f.parameters:
            try:
                world.measure(f.name, {p: "no such target" for p in f.parameters})
            except KeyError:
                pass
            else:
                raise Error(f"{name}: measure({f.name!r}) accepted a binding to an unknown target")
    world.reset(seed=seed)
    first = _values(world)
    world.reset(seed=seed)
    if _values(world) != first:
        raise Error(f"{name}: two resets with seed {seed} gave different features")
    for start in world.starts:
        world.reset(seed=seed, options={"start": start})
        _values(world)
    world.reset(seed=seed)
    for behavior in world.behaviors:
        b = make_atomic(behavior)
        b.start(world)
        for _ in range(n_ticks):
            before = world.time_s
            b.pulse(world)
            world.tick()
            if abs(world.time_s - before - world.tick_s) > 1e-9:
                raise Error(f"{name}: a tick advanced the clock by {world.time_s - before} s, not tick_s={world.tick_s}")
            _values(world)
        b.stop(world)
    if isinstance(world, GroundTruth) and not isinstance(world.truth(), Truth):
        raise Error(f"{name}: truth() must return an hfa.world.Truth, got {world.truth()!r}")
    if isinstance(world, Views):
        for key, image in world.frames().items():
            if not isinstance(image, np.ndarray) or image.dtype != np.uint8 or image.ndim != 3 or image.shape[2] != 3:
                raise Error(f"{name}: frame {key!r} must be an (H, W, 3) uint8 array")
        if not all(isinstance(s, Shape) for s in world.scene()):
            raise Error(f"{name}: scene() must give hfa.world.Shape s")
        captions = world.captions()
        if not (isinstance(captions, dict) and set(captions) <= set(world.frames()) and all(isinstance(c, str) for c in captions.values())):
            raise Error(f"{name}: captions() must map names of frames to strings, got {captions!r}")
        if not (world.focus() is None or isinstance(world.focus(), Focus)):
            raise Error(f"{name}: focus() must give an hfa.world.Focus or None, got {world.focus()!r}")
    if isinstance(world, GymEnvironment):
        _check_gym(world, name, seed)
    world.close()
    world.close()


def _check_gym(world: GymEnvironment, name: str, seed: int) -> None:
    try:
        world.env_spec()
    except ValueError:  # settings no environment has, named in the message: allowed
        pass
    for when in ("after ticks", "after a reset"):
        if when == "after a reset":
            world.reset(seed=seed)
        step = world.last_step()
        if not isinstance(step, EnvStep):
            raise Error(f"{name}: last_step() {when} must return an hfa.world.EnvStep, got {step!r}")
        if not world.observation_space.contains(world.env_observation()):
            raise Error(f"{name}: env_observation() {when} is not in observation_space {world.observation_space}")
    if step != EnvStep(None, 0.0, False, False):
        raise Error(f"{name}: last_step() after a reset must be EnvStep(None, 0.0, False, False), got {world.last_step()!r}")
