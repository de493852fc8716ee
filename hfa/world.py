"""The world interface: the small contract a world offers to the toolkit.

A world declares its features, its targets and the atomic behaviours its body performs, gives the
features' current values, advances a clock by ticks, and is reset with a seed and one start
option. Two optional interfaces sit beside it, each a small ABC a world may also subclass (so
consumers test ``isinstance``, never guess at attributes):

* :class:`GroundTruth` tells how a run is going (success, failure, progress, pose). It is for
  judging a run only (evaluation, scripted teachers' end tests, the panel's readouts), never for
  features: what an automaton decides on comes through :meth:`World.observe` and
  :meth:`World.measure` only.
* :class:`Views` gives pictures for people: camera or frame images as arrays (with a caption
  each), a scene of plain shapes that a viewer can draw without knowing the simulator, and the
  point a viewer's camera follows.
* :class:`GymEnvironment` says which Gymnasium environment the world is, and what its last tick
  was in that environment's terms (observation, action, reward, end), so that a demonstration's
  runs can be written as an offline dataset (``hfa export``).

Worlds are found by id through :mod:`hfa.registry`.
"""

from __future__ import annotations

import enum
import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Mapping, Protocol

from hfa.features import Feature

if TYPE_CHECKING:
    import numpy as np
    from gymnasium.envs.registration import EnvSpec
    from gymnasium.spaces import Space

    from hfa.registry import WorldSpec


class Motion(str, enum.Enum):
    """The locomotion commands of walking bodies (the toy, the humanoid, the AutonoMouse).

    Every such body performs the first four; the arcs (walk forward while turning) only a body
    whose world declares ``walk_forward_left``/``walk_forward_right`` in :attr:`World.behaviors`
    (the humanoid); the others refuse them.
    """

    FORWARD = "forward"
    LEFT = "left"
    RIGHT = "right"
    STOP = "stop"
    FORWARD_LEFT = "forward_left"
    FORWARD_RIGHT = "forward_right"


class Body(Protocol):
    """What atomic locomotion behaviours command. The body keeps the latest command until changed."""

    def locomote(self, motion: Motion) -> None:
        """Walk forward, turn left, turn right, stop (or walk on an arc, if it can), from the next tick on."""


LOCOMOTION = ("idle", "walk_forward", "turn_left", "turn_right", "stop")
"""The atomic behaviours of a body that understands :class:`Motion` (its first four)."""
ARCS = ("walk_forward_left", "walk_forward_right")
"""The atomic behaviours of the arcs, for a body that also walks while turning."""


class World(ABC):
    """A world that automata can observe and act in.

    Subclasses set ``tick_s`` (simulated seconds per tick) and ``body``, declare ``features``, and
    implement :meth:`observe`, :meth:`tick` and :meth:`reset`. Worlds whose body is not a
    :class:`Body` declare their own ``behaviors``.

    Attributes:
        spec: The registry entry the world was made from, with its parameters (set by
            :func:`hfa.registry.make`; None for a world built directly).
    """

    tick_s: float = 0.1
    body: Any
    spec: "WorldSpec | None" = None

    @property
    @abstractmethod
    def features(self) -> tuple[Feature, ...]:
        """Declarations of every feature this world can report (parameterised ones too)."""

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

    @property
    def behaviors(self) -> tuple[str, ...]:
        """Names of the atomic behaviours this world's body can perform (:data:`hfa.behaviors.ATOMIC` names)."""
        return LOCOMOTION

    @property
    def starts(self) -> dict[str, Any]:
        """Named starts that ``reset(options={"start": name})`` accepts, with what each stands for."""
        return {}

    @abstractmethod
    def tick(self) -> None:
        """Advance the world's clock by one tick of ``tick_s`` seconds."""

    @property
    @abstractmethod
    def time_s(self) -> float:
        """Simulated time since the last reset, in seconds."""

    @abstractmethod
    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None) -> None:
        """Put the world back to a start configuration; the same seed gives the same run.

        Every world understands ``options={"start": S}``, with S one of :attr:`starts` (or a
        start the world documents, such as a pose); without it the start is drawn from the seed.
        """

    def close(self) -> None:
        """Release what the world holds (a physics client, an environment); safe to call twice."""


@dataclass(frozen=True)
class Truth:
    """How a run is going, by the world's ground truth (for judging only, never for features).

    Attributes:
        success: The task is achieved (the ball reached, the goal entered).
        failure: The run cannot go on (the robot fell, the episode was lost).
        progress: A measure of how far from done, smaller is closer (e.g. metres to the ball).
        pose: Where the body is, in the world's own frame (e.g. ``(x, y, yaw)``).
    """

    success: bool
    failure: bool = False
    progress: float | None = None
    pose: tuple[float, ...] | None = None


class GroundTruth(ABC):
    """Optional interface: a world that can judge a run. For evaluation and teachers' end tests only."""

    @abstractmethod
    def truth(self) -> Truth:
        """The ground truth now."""


@dataclass(frozen=True)
class Shape:
    """One thing in a scene, in the world's frame (metres or cells, radians).

    Attributes:
        name: What it is (``"ball"``, ``"robot"``, ``"wall"``...).
        kind: ``"box"``, ``"sphere"`` or ``"cylinder"``.
        size: Box: full extents ``(x, y, z)``; sphere: ``(radius,)``; cylinder: ``(radius, height)``.
        position: Centre ``(x, y, z)``.
        yaw: Heading about the vertical axis.
        rgba: Colour, each 0..1.
        orientation: A full orientation as a unit quaternion ``(w, x, y, z)``, for things that
            tilt (a walking robot's links); it replaces ``yaw`` when given. A cylinder's axis is
            its local z.
    """

    name: str
    kind: str
    size: tuple[float, ...]
    position: tuple[float, float, float]
    yaw: float = 0.0
    rgba: tuple[float, float, float, float] = (0.5, 0.5, 0.5, 1.0)
    orientation: tuple[float, float, float, float] | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        out = {"name": self.name, "kind": self.kind, "size": list(self.size), "position": list(self.position),
               "yaw": self.yaw, "rgba": list(self.rgba)}
        if self.orientation is not None:
            out["orientation"] = list(self.orientation)
        return out

    def wxyz(self) -> tuple[float, float, float, float]:
        """The orientation as a unit quaternion ``(w, x, y, z)`` (from ``yaw`` unless given)."""
        if self.orientation is not None:
            return self.orientation
        return (math.cos(self.yaw / 2), 0.0, 0.0, math.sin(self.yaw / 2))


@dataclass(frozen=True)
class Focus:
    """Where a viewer's camera looks: the body it follows, and from how far.

    Attributes:
        x, y: The body's position on the ground, in the scene's frame and units.
        yaw: Its heading; a follow camera stands behind it.
        distance: How far behind (and, by half as much, above) the camera stands, in the scene's
            units: about a metre for a humanoid, a few cells for a grid world.
    """

    x: float
    y: float
    yaw: float = 0.0
    distance: float = 1.2


class Views(ABC):
    """Optional interface: pictures of a world for people (the panel), never for features."""

    @abstractmethod
    def frames(self) -> dict[str, "np.ndarray"]:
        """Images by name (``"left"``, ``"frame"``...), each an ``(H, W, 3)`` uint8 array."""

    @abstractmethod
    def scene(self) -> tuple[Shape, ...]:
        """The scene as plain shapes."""

    def captions(self) -> dict[str, str]:
        """A line under each frame, by the frame's name, saying what it shows (default: none).

        Made from the same state as :meth:`frames`, so that a caption never contradicts its image.
        """
        return {}

    def focus(self) -> Focus | None:
        """What a viewer's camera follows (the robot, the agent), or None for a camera that stays put."""
        return None

@dataclass(frozen=True)
class EnvStep:
    """What the last tick was in a Gymnasium environment's terms.

    Attributes:
        action: The environment's action index the tick performed; None if it performed none
            (an automaton's start state idling in a world whose ticks without an action do not step).
        reward: The environment's reward for the tick (0 if it did not step).
        terminated, truncated: The environment's episode ends, as its ``step`` reports them.
    """

    action: int | None
    reward: float
    terminated: bool
    truncated: bool


class GymEnvironment(ABC):
    """Optional interface: a world that is a registered Gymnasium environment, for datasets of its runs.

    One tick is one ``step`` of the environment (or, with :attr:`EnvStep.action` None, a tick that
    performed no action); the observations are the environment's own.
    """

    @abstractmethod
    def env_spec(self) -> "EnvSpec":
        """The environment, with the arguments that make it this world; ValueError names what no environment has."""

    @property
    @abstractmethod
    def observation_space(self) -> "Space":
        """The space of :meth:`env_observation`."""

    @abstractmethod
    def env_observation(self) -> Any:
        """The environment's observation now."""

    @abstractmethod
    def last_step(self) -> EnvStep:
        """What the last tick did in the environment (after a reset: no action, no reward, not ended)."""
