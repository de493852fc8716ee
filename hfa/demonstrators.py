"""Scripted demonstrators for the ball task, as ``choose(current, features)`` protocols.

:class:`ForwardLRDemonstrator` is the paper's forwardL/forwardR protocol. It decides from the
features alone, as the paper's demonstrator watched the ball in the frame: walk forward
(``forwardL`` while the ball is in the left half, ``forwardR`` in the right half), and when the
ball is lost turn to the side it was last seen on, until it is near the centre again. Optionally
it also turns when the ball is far off centre. Before the ball is seen it turns left.

:class:`StopWhenBig` teaches the hierarchy's top level: approach until the ball is big enough in
the frame, then stop. How big is a matter of the world's camera, so each world registers its own
(``hfa.registry.demonstrator(id, "stop_when_big")``; the toy's in :mod:`hfa.toy`, the humanoid's
in ``humanoid.teachers``).
"""

from __future__ import annotations

import math
from typing import Any, Mapping

BALL_SERVO_STATES = ("left", "right", "forwardL", "forwardR")
CENTRE_PX = 320.0
STOP_DISTANCE_M = 0.27
"""Where the hierarchy's stop teacher stops the robot: inside the 15-40 cm the task asks for."""


class ForwardLRDemonstrator:
    """Chooses the state the robot should be in.

    Args:
        turn_beyond_px: Also turn when the visible ball is this far from the centre (default: never,
            the paper's protocol, in which the robot turns only when the ball leaves the view).
        stop_turning_within_px: A turn goes on until the ball is this close to the centre.
    """

    def __init__(self, *, turn_beyond_px: float = float("inf"), stop_turning_within_px: float = 60.0) -> None:
        self.turn_beyond_px = turn_beyond_px
        self.stop_turning_within_px = stop_turning_within_px

    def choose(self, current: str, features: Mapping[str, Any]) -> str:
        """The state to direct, given the current state and what the camera reports."""
        if not features["ball_visible"]:
            return "right" if current in ("forwardR", "right") else "left"
        offset = features["ball_x"] - CENTRE_PX
        side = "L" if offset < 0 else "R"
        turn = "left" if offset < 0 else "right"
        if current in ("left", "right") and abs(offset) >= self.stop_turning_within_px:
            return current
        if abs(offset) > self.turn_beyond_px:
            return turn
        return "forward" + side


class StopWhenBig:
    """Direct ``approach`` until the ball's bounding box reaches ``stop_size_px``, then ``stop``.

    Args:
        stop_size_px: Ball size (bounding-box area, native pixels) at which to stop.
        approach, stop: The two states' names.
        servo: Teach a monolithic automaton instead: while not stopping, direct what this
            forwardL/forwardR protocol chooses (the paper's hierarchy study, variant a).
        hysteresis: Once stopped, go on approaching only if the size falls below this share of the threshold.
    """

    def __init__(self, *, stop_size_px: float, approach: str = "approach", stop: str = "stop",
                 servo: ForwardLRDemonstrator | None = None, hysteresis: float = 0.85) -> None:
        if isinstance(stop_size_px, bool) or not isinstance(stop_size_px, (int, float)) or not 0 < stop_size_px < math.inf:
            raise ValueError(f"stop_size_px must be a positive number, got {stop_size_px!r}")
        self.stop_size_px = stop_size_px
        self.approach = approach
        self.stop = stop
        self.servo = servo
        self.hysteresis = hysteresis

    def choose(self, current: str, features: Mapping[str, Any]) -> str:
        """The state the robot should be in."""
        size = features["ball_size"] if features["ball_visible"] else 0.0
        threshold = self.stop_size_px * (self.hysteresis if current == self.stop else 1.0)
        if size >= threshold:
            return self.stop
        return self.approach if self.servo is None else self.servo.choose(current, features)


def pinhole_ball_size(distance_m: float, *, focal_px: float, ball_radius_m: float) -> float:
    """The ball's bounding-box area in pixels seen from ``distance_m`` by a pinhole camera."""
    side_px = 2 * focal_px * ball_radius_m / distance_m
    return side_px * side_px
