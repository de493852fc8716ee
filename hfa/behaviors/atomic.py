"""The stock atomic behaviours, written against the world interface only, and their registry.

``idle`` is the start state's behaviour. The locomotion behaviours command the body on start and
on every pulse (so a world reset mid-behaviour is followed at once) and stop the body when they
stop; a transition stops one and starts the next within the same tick, so the body only ever sees
the new command. A body with named actions (a Gymnasium environment's) is commanded the same way
by :func:`action` behaviours.

Installed packages add atomic behaviours through the ``hfa.behaviors`` entry-point group: each
entry is a behaviour class, or a sequence of them, loaded the first time the registry is read.
"""

from __future__ import annotations

import sys
from importlib.metadata import entry_points
from typing import TYPE_CHECKING, Callable, Iterator

from hfa.behaviors.base import Behavior
from hfa.world import Motion

if TYPE_CHECKING:
    from hfa.world import World

class _Registry(dict):
    """A dict of behaviour classes that reads the ``hfa.behaviors`` entry points before its first lookup."""

    _loaded = False

    def _load(self) -> None:
        if self._loaded:
            return
        self._loaded = True
        for ep in sorted(entry_points(group="hfa.behaviors"), key=lambda e: e.name):
            try:
                found = ep.load()
                for cls in (found if isinstance(found, (tuple, list)) else (found,)):
                    register_atomic(cls)
            except Exception as exc:  # one broken plugin must not hide the other behaviours
                print(f"hfa: skipping behaviours of {ep.name!r} ({ep.value}): {type(exc).__name__}: {exc}", file=sys.stderr)

    def __contains__(self, name: object) -> bool:
        self._load()
        return super().__contains__(name)

    def __getitem__(self, name: str) -> Callable[[], Behavior]:
        self._load()
        return super().__getitem__(name)

    def __iter__(self) -> Iterator[str]:
        self._load()
        return super().__iter__()

    def __len__(self) -> int:
        self._load()
        return super().__len__()


ATOMIC: dict[str, Callable[[], Behavior]] = _Registry()
"""Atomic behaviours by name: what library files refer to. Worlds may register more."""


def register_atomic(cls: type[Behavior]) -> type[Behavior]:
    """Class decorator: make an atomic behaviour known to the library by its ``name``."""
    if not isinstance(cls, type) or not issubclass(cls, Behavior):
        raise TypeError(f"an atomic behaviour must be a Behavior subclass, got {cls!r}")
    if not cls.name:
        raise ValueError(f"{cls.__name__} has no name")
    if dict.__contains__(ATOMIC, cls.name) and dict.__getitem__(ATOMIC, cls.name) is not cls:
        raise ValueError(f"an atomic behaviour named {cls.name!r} is already registered")
    dict.__setitem__(ATOMIC, cls.name, cls)
    return cls


def make_atomic(name: str) -> Behavior:
    """A fresh instance of the atomic behaviour ``name``; KeyError names the known ones."""
    try:
        return ATOMIC[name]()
    except KeyError:
        raise KeyError(f"unknown atomic behaviour {name!r}; known: {sorted(ATOMIC)}") from None


@register_atomic
class Idle(Behavior):
    """Do nothing: the behaviour of every automaton's start state."""

    name = "idle"


class _Locomote(Behavior):
    motion: Motion = Motion.STOP

    def on_start(self, world: "World") -> None:
        world.body.locomote(self.motion)

    def on_pulse(self, world: "World") -> None:
        world.body.locomote(self.motion)

    def on_stop(self, world: "World") -> None:
        world.body.locomote(Motion.STOP)


@register_atomic
class WalkForward(_Locomote):
    """Walk straight ahead."""

    name = "walk_forward"
    motion = Motion.FORWARD


@register_atomic
class TurnLeft(_Locomote):
    """Turn left on the spot."""

    name = "turn_left"
    motion = Motion.LEFT


@register_atomic
class TurnRight(_Locomote):
    """Turn right on the spot."""

    name = "turn_right"
    motion = Motion.RIGHT


@register_atomic
class WalkForwardLeft(_Locomote):
    """Walk forward on an arc to the left (a body that walks while turning, :data:`hfa.world.ARCS`)."""

    name = "walk_forward_left"
    motion = Motion.FORWARD_LEFT


@register_atomic
class WalkForwardRight(_Locomote):
    """Walk forward on an arc to the right (a body that walks while turning, :data:`hfa.world.ARCS`)."""

    name = "walk_forward_right"
    motion = Motion.FORWARD_RIGHT


@register_atomic
class Stop(_Locomote):
    """Stand still."""

    name = "stop"
    motion = Motion.STOP


class Act(Behavior):
    """Perform one of the body's named actions on every tick it runs (see :func:`action`)."""

    def on_start(self, world: "World") -> None:
        world.body.perform(self.name)

    def on_pulse(self, world: "World") -> None:
        world.body.perform(self.name)

    def on_stop(self, world: "World") -> None:
        world.body.perform(None)


_ACTIONS: dict[str, type[Behavior]] = {}


def action(name: str) -> type[Behavior]:
    """The atomic behaviour that performs the body action ``name``, registered (the same class for the same name).

    Its body must have ``perform(name | None)`` (None: no action from the next tick on), as
    :class:`hfa.gym.ActionBody` has. Names must not be those of other atomic behaviours.
    """
    if not isinstance(name, str) or not name.isidentifier():
        raise ValueError(f"an action name must be an identifier, got {name!r}")
    if name not in _ACTIONS:
        cls = type(f"Act_{name}", (Act,), {"name": name, "__doc__": f"Perform the body's action {name!r}."})
        register_atomic(cls)
        _ACTIONS[name] = cls
    return _ACTIONS[name]
