"""A kinematic toy world: a robot on a plane that sees a ball as a camera would.

No physics: walking moves the robot at a fixed speed (with a per-episode heading drift, as a real
walk has), turning rotates it on the spot. The camera has a 90° horizontal field of view over 640
pixels; the ball is reported by its x in the frame, its bounding-box size in pixels and whether it
is visible, the same features the simulated humanoid reports. The ball sits at the origin.
"""

from __future__ import annotations

import math
from typing import Any, Callable, Mapping

import numpy as np

from hfa.demonstrators import STOP_DISTANCE_M, StopWhenBig, pinhole_ball_size
from hfa.features import Feature, boolean, continuous
from hfa.registry import Param, register
from hfa.world import LOCOMOTION, Focus, GroundTruth, Motion, Shape, Truth, Views, World

IMAGE_WIDTH_PX = 640
IMAGE_HEIGHT_PX = 480
FOCAL_PX = (IMAGE_WIDTH_PX / 2) / math.tan(math.radians(45))
NOT_VISIBLE_X = -1.0
"""Value of ``ball_x`` when the ball is out of view (documented in docs/decisions.md)."""
PILLAR_HEIGHT_M = 0.36
"""Where the ball sits in the drawn scene (only drawn: the toy's camera sees the ball wherever it is)."""

FEATURES = (continuous("ball_x"), continuous("ball_size"), boolean("ball_visible"))
START_POSES: dict[int, tuple[float, float, float]] = {
    1: (-1.40, 0.0, -0.35),  # ball 20 degrees left of centre
    2: (0.0, -1.40, -math.pi / 2 + 0.30),  # facing away: the ball is behind, 17 degrees left of straight back
    3: (0.99, 0.99, -3 * math.pi / 4 + 0.60),  # ball 34 degrees right of centre, near the edge of the view
}
"""The paper's three start poses ``(x_m, y_m, yaw_rad)`` around the ball at the origin (the humanoid's field uses them too)."""


class ToyBody:
    """Holds the latest locomotion command."""

    def __init__(self) -> None:
        self.motion = Motion.STOP

    def locomote(self, motion: Motion) -> None:
        motion = Motion(motion)
        if motion in (Motion.FORWARD_LEFT, Motion.FORWARD_RIGHT):
            raise ValueError(f"the toy body does not walk on arcs ({motion.value!r}); its behaviours: {', '.join(LOCOMOTION)}")
        self.motion = motion


BALL_RADIUS_M = 0.05
"""The ball's radius by default (the humanoid's field has the same ball)."""
PARAMS = (
    Param("tick_s", "float", 0.1, 0.001, 1.0, doc="seconds per tick"),
    Param("forward_m_s", "float", 0.08, 0.0, 2.0, doc="walking speed, m/s"),
    Param("turn_deg_s", "float", 30.0, 0.0, 360.0, doc="turning rate, degrees/s"),
    Param("drift_deg_s", "float", 6.0, 0.0, 90.0, doc="largest heading drift while walking, degrees/s"),
    Param("ball_radius_m", "float", BALL_RADIUS_M, 0.001, 1.0, doc="radius of the ball, m"),
    Param("reach_m", "float", 0.15, 0.001, 2.0, doc="distance at which the ball counts as reached, m"),
)
"""The toy world's parameters with their ranges (hfa/Toy-v0), checked by the registry and the constructor."""


class ToyWorld(World, GroundTruth, Views):
    """The toy ball-servoing world.

    Args:
        tick_s: Seconds per tick.
        forward_m_s: Walking speed.
        turn_deg_s: Turning rate.
        drift_deg_s: Largest heading drift while walking (drawn once per episode from the seed).
        ball_radius_m: Radius of the ball.
        reach_m: Distance at which the ball counts as reached.
    """

    def __init__(self, *, tick_s: float = 0.1, forward_m_s: float = 0.08, turn_deg_s: float = 30.0,
                 drift_deg_s: float = 6.0, ball_radius_m: float = BALL_RADIUS_M, reach_m: float = 0.15) -> None:
        given = {"tick_s": tick_s, "forward_m_s": forward_m_s, "turn_deg_s": turn_deg_s, "drift_deg_s": drift_deg_s,
                 "ball_radius_m": ball_radius_m, "reach_m": reach_m}
        for param in PARAMS:  # the ranges hfa/Toy-v0 declares, so a world built directly is held to them too
            param.check(given[param.name])
        self.tick_s = tick_s
        self.forward_m_s = forward_m_s
        self.turn_deg_s = turn_deg_s
        self.drift_deg_s = drift_deg_s
        self.ball_radius_m = ball_radius_m
        self.reach_m = reach_m
        self.body = ToyBody()
        self.reset(seed=0)

    @property
    def features(self) -> tuple[Feature, ...]:
        return FEATURES

    @property
    def starts(self) -> dict[str, Any]:
        return {**{str(k): list(v) for k, v in START_POSES.items()}, "side": "ball in view, 20-40 degrees to one side, 0.8-1.6 m away"}

    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None) -> None:
        """Start at ``options["start"]``: 1, 2 or 3 (:data:`START_POSES`), a pose ``(x, y, yaw)``, or ``"side"``.

        Without a start the pose is drawn from the seed, 0.8–1.6 m from the ball. With ``"side"``
        the ball starts in view, 20–40° to one side, so that it soon leaves the view: the case
        where remembering its side matters. ``options["pose"]`` is the older name of a pose start.
        """
        rng = np.random.default_rng(seed)
        options = dict(options or {})
        unknown = set(options) - {"start", "pose"}
        if unknown:
            raise ValueError(f"reset options: unknown keys {sorted(unknown)}; known: ['start']")
        start = options.get("start", options.get("pose"))
        if isinstance(start, str) and start.isdigit():
            start = int(start)
        if isinstance(start, int) and not isinstance(start, bool):
            if start not in START_POSES:
                raise ValueError(f"start: pose number must be one of {sorted(START_POSES)}, got {start}")
            start = START_POSES[start]
        if start is not None and start != "side":
            try:
                self.x, self.y, self.yaw = (float(v) for v in start)
            except (TypeError, ValueError):
                raise ValueError(f"start: expected 1, 2, 3, (x, y, yaw) or 'side', got {start!r}") from None
        else:
            r, a = rng.uniform(0.8, 1.6), rng.uniform(-math.pi, math.pi)
            self.x, self.y = r * math.cos(a), r * math.sin(a)
            if start == "side":
                self.yaw = math.atan2(-self.y, -self.x) + rng.choice([-1, 1]) * math.radians(rng.uniform(20, 40))
            else:
                self.yaw = rng.uniform(-math.pi, math.pi)
        self.drift_rad_s = math.radians(rng.uniform(-self.drift_deg_s, self.drift_deg_s))
        self.body.motion = Motion.STOP
        self._time_s = 0.0

    @property
    def time_s(self) -> float:
        return self._time_s

    def bearing(self) -> float:
        """Angle of the ball from the robot's heading, radians, positive to the left."""
        return math.remainder(math.atan2(-self.y, -self.x) - self.yaw, math.tau)

    def distance(self) -> float:
        """Ground-truth distance to the ball (evaluation and scripted demonstrators only)."""
        return math.hypot(self.x, self.y)

    def reached(self) -> bool:
        """The success test: within ``reach_m`` of the ball."""
        return self.distance() <= self.reach_m

    def truth(self) -> Truth:
        """Reached, the distance to the ball and the pose (judging only)."""
        return Truth(success=self.reached(), progress=self.distance(), pose=(self.x, self.y, self.yaw))

    def frames(self) -> dict[str, np.ndarray]:
        """The toy has no camera: a top view, the robot a white square with a heading tick, the ball orange."""
        size, half_m = 96, 2.0
        image = np.full((size, size, 3), (46, 128, 46), dtype=np.uint8)

        def cell(x: float, y: float) -> tuple[int, int]:
            return (min(size - 1, max(0, int((half_m - y) / (2 * half_m) * size))), min(size - 1, max(0, int((x + half_m) / (2 * half_m) * size))))

        r, c = cell(0.0, 0.0)
        image[max(0, r - 1):r + 2, max(0, c - 1):c + 2] = (255, 115, 0)
        r, c = cell(self.x, self.y)
        image[max(0, r - 2):r + 3, max(0, c - 2):c + 3] = 255
        r, c = cell(self.x + 0.15 * math.cos(self.yaw), self.y + 0.15 * math.sin(self.yaw))
        image[r, c] = 0
        return {"top": image}

    def scene(self) -> tuple[Shape, ...]:
        """The field, the ball on its pillar at the origin, and the robot as a blue box with a nose (blue stands out)."""
        nose = (self.x + 0.06 * math.cos(self.yaw), self.y + 0.06 * math.sin(self.yaw), 0.36)
        return (Shape("ground", "box", (6.0, 6.0, 0.002), (0.0, 0.0, 0.0), rgba=(0.18, 0.5, 0.18, 1.0)),
                Shape("pillar", "cylinder", (0.03, PILLAR_HEIGHT_M), (0.0, 0.0, PILLAR_HEIGHT_M / 2), rgba=(0.22, 0.62, 0.26, 1.0)),
                Shape("ball", "sphere", (self.ball_radius_m,), (0.0, 0.0, PILLAR_HEIGHT_M), rgba=(1.0, 0.45, 0.0, 1.0)),
                Shape("robot", "box", (0.08, 0.12, 0.4), (self.x, self.y, 0.2), yaw=self.yaw, rgba=(0.16, 0.35, 0.9, 1.0)),
                Shape("nose", "box", (0.04, 0.04, 0.04), nose, yaw=self.yaw, rgba=(0.16, 0.16, 0.16, 1.0)))

    def focus(self) -> Focus:
        return Focus(self.x, self.y, self.yaw, distance=1.2)

    def observe(self) -> dict[str, Any]:
        b, d = self.bearing(), self.distance()
        if abs(b) >= math.radians(45) or d <= self.ball_radius_m:
            return {"ball_x": NOT_VISIBLE_X, "ball_size": 0.0, "ball_visible": False}
        x = IMAGE_WIDTH_PX / 2 - FOCAL_PX * math.tan(b)
        side = min(2 * FOCAL_PX * self.ball_radius_m / d, IMAGE_HEIGHT_PX)
        return {"ball_x": x, "ball_size": side * side, "ball_visible": True}

    def tick(self) -> None:
        dt, m = self.tick_s, self.body.motion
        if m is Motion.FORWARD:
            self.x += self.forward_m_s * dt * math.cos(self.yaw)
            self.y += self.forward_m_s * dt * math.sin(self.yaw)
            self.yaw += self.drift_rad_s * dt
        elif m is Motion.LEFT:
            self.yaw += math.radians(self.turn_deg_s) * dt
        elif m is Motion.RIGHT:
            self.yaw -= math.radians(self.turn_deg_s) * dt
        self._time_s += dt


def stop_when_big(**kwargs: Any) -> StopWhenBig:
    """The hierarchy's stop teacher in the toy: the ball (of the default radius) as big as from ``STOP_DISTANCE_M``."""
    size = pinhole_ball_size(STOP_DISTANCE_M, focal_px=FOCAL_PX, ball_radius_m=BALL_RADIUS_M)
    return StopWhenBig(stop_size_px=size, **kwargs)


def demonstrators() -> dict[str, Callable[..., Any]]:
    """The teachers ``hfa/Toy-v0`` registers (its ``demonstrators`` entry point)."""
    return {"stop_when_big": stop_when_big}


def register_worlds() -> None:
    """Entry point of the ``hfa.worlds`` group: the toy world's id."""
    register("hfa/Toy-v0", "hfa.toy:ToyWorld", doc="The kinematic toy ball-servoing world (no physics).", params=PARAMS,
             demonstrators="hfa.toy:demonstrators")
