"""A scripted demonstrator for ball servoing: the paper's forwardL/forwardR protocol.

It decides from the features alone, as the paper's demonstrator watched the ball in the frame:
walk forward (``forwardL`` while the ball is in the left half, ``forwardR`` in the right half), and
when the ball is lost turn to the side it was last seen on, until it is near the centre again.
Optionally it also turns when the ball is far off centre. Before the ball is seen it turns left.
"""

from __future__ import annotations

from typing import Any, Mapping

BALL_SERVO_STATES = ("left", "right", "forwardL", "forwardR")
CENTRE_PX = 320.0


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
