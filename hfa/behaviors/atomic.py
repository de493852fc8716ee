"""The stock atomic behaviours, written against the world interface only.

``idle`` is the start state's behaviour. The locomotion behaviours command the body on start and
on every pulse (so a world reset mid-behaviour is followed at once) and stop the body when they
stop; a transition stops one and starts the next within the same tick, so the body only ever sees
the new command.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Callable

from hfa.behaviors.base import Behavior
from hfa.world import Motion

if TYPE_CHECKING:
    from hfa.world import World

ATOMIC: dict[str, Callable[[], Behavior]] = {}
"""Atomic behaviours by name: what library files refer to. Worlds may register more."""


def register_atomic(cls: type[Behavior]) -> type[Behavior]:
    """Class decorator: make an atomic behaviour known to the library by its ``name``."""
    if not cls.name:
        raise ValueError(f"{cls.__name__} has no name")
    if cls.name in ATOMIC and ATOMIC[cls.name] is not cls:
        raise ValueError(f"an atomic behaviour named {cls.name!r} is already registered")
    ATOMIC[cls.name] = cls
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
class Stop(_Locomote):
    """Stand still."""

    name = "stop"
    motion = Motion.STOP
