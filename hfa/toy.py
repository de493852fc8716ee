"""A kinematic toy world: a robot on a plane that sees a ball as a camera would.

No physics: walking moves the robot at a fixed speed (with a per-episode heading drift, as a real
walk has), turning rotates it on the spot. The camera has a 90° horizontal field of view over 640
pixels; the ball is reported by its x in the frame, its bounding-box size in pixels and whether it
is visible, the same features the simulated humanoid reports. The ball sits at the origin.
"""

from __future__ import annotations

import math
from typing import Any, Mapping

import numpy as np

from hfa.features import Feature, boolean, continuous
from hfa.world import Motion, World

IMAGE_WIDTH_PX = 640
IMAGE_HEIGHT_PX = 480
FOCAL_PX = (IMAGE_WIDTH_PX / 2) / math.tan(math.radians(45))
NOT_VISIBLE_X = -1.0
"""Value of ``ball_x`` when the ball is out of view (documented in docs/decisions.md)."""

FEATURES = (continuous("ball_x"), continuous("ball_size"), boolean("ball_visible"))


class ToyBody:
    """Holds the latest locomotion command."""

    def __init__(self) -> None:
        self.motion = Motion.STOP

    def locomote(self, motion: Motion) -> None:
        self.motion = Motion(motion)


class ToyWorld(World):
    """The toy ball-servoing world.

    Args:
        tick_s: Seconds per tick.
        forward_m_s: Walking speed.
        turn_deg_s: Turning rate.
        drift_deg_s: Largest heading drift while walking (drawn once per episode from the seed).
        ball_radius_m: Radius of the ball.
        reach_m: Distance at which the ball counts as reached.
    """

    PARAMETER_RANGES = {"tick_s": (0.001, 1.0), "forward_m_s": (0.0, 10.0), "turn_deg_s": (0.0, 3600.0),
                        "drift_deg_s": (0.0, 360.0), "ball_radius_m": (0.001, 1.0), "reach_m": (0.0, 10.0)}
    """The allowed range of each parameter, ends included."""

    def __init__(self, *, tick_s: float = 0.1, forward_m_s: float = 0.08, turn_deg_s: float = 30.0,
                 drift_deg_s: float = 6.0, ball_radius_m: float = 0.05, reach_m: float = 0.15) -> None:
        for key, value in (("tick_s", tick_s), ("forward_m_s", forward_m_s), ("turn_deg_s", turn_deg_s),
                           ("drift_deg_s", drift_deg_s), ("ball_radius_m", ball_radius_m), ("reach_m", reach_m)):
            low, high = self.PARAMETER_RANGES[key]
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not low <= value <= high:
                raise ValueError(f"ToyWorld: {key} must be a number from {low:g} to {high:g}, got {value!r}")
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

    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None) -> None:
        """Start at ``options["pose"] = (x, y, yaw)``, or at a seeded random pose 0.8–1.6 m away.

        With ``options["start"] == "side"`` the ball starts in view, 20–40° to one side, so that it
        soon leaves the view: the case where remembering its side matters.
        """
        rng = np.random.default_rng(seed)
        options = options or {}
        if "pose" in options:
            self.x, self.y, self.yaw = (float(v) for v in options["pose"])
        else:
            r, a = rng.uniform(0.8, 1.6), rng.uniform(-math.pi, math.pi)
            self.x, self.y = r * math.cos(a), r * math.sin(a)
            if options.get("start") == "side":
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
