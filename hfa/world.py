"""The world interface: the small contract a world offers to the toolkit.

A world declares its features and gives their current values, advances a clock by ticks, and
has a body that atomic behaviours command. The toy world, the simulated humanoid and the
AutonoMouse worlds all implement it, so the same behaviours and learners serve every world.
"""

from __future__ import annotations

import enum
from abc import ABC, abstractmethod
from typing import Any, Mapping, Protocol

from hfa.features import Feature


class Motion(str, enum.Enum):
    """The locomotion commands every body understands."""

    FORWARD = "forward"
    LEFT = "left"
    RIGHT = "right"
    STOP = "stop"


class Body(Protocol):
    """What atomic locomotion behaviours command. The body keeps the latest command until changed."""

    def locomote(self, motion: Motion) -> None:
        """Walk forward, turn left, turn right or stop, from the next tick on."""


class World(ABC):
    """A world that automata can observe and act in.

    Subclasses set ``tick_s`` (simulated seconds per tick) and ``body``, declare ``features``, and
    implement :meth:`observe`, :meth:`tick` and :meth:`reset`.
    """

    tick_s: float = 0.1
    body: Body

    @property
    @abstractmethod
    def features(self) -> tuple[Feature, ...]:
        """Declarations of every feature this world can report."""

    @abstractmethod
    def observe(self) -> dict[str, Any]:
        """Current values of every declared feature that has no parameters."""

    def measure(self, name: str, bindings: Mapping[str, str]) -> Any:
        """Current value of a parameterised feature with its parameters bound to targets.

        Worlds without parameterised features keep this default, which refuses.
        """
        raise KeyError(f"world {type(self).__name__} has no parameterised feature {name!r}")

    @property
    def targets(self) -> tuple[str, ...]:
        """Names that a behaviour's or feature's parameter may be bound to (e.g. ``"ball"``)."""
        return ()

    @abstractmethod
    def tick(self) -> None:
        """Advance the world's clock by one tick of ``tick_s`` seconds."""

    @property
    @abstractmethod
    def time_s(self) -> float:
        """Simulated time since the last reset, in seconds."""

    @abstractmethod
    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None) -> None:
        """Put the world back to a start configuration; the same seed gives the same run."""
