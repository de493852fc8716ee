"""PRIVILEGED: the ground-truth ball-servo controller, the yardstick of learned behaviours.

:class:`BallServoOracle` drives the same gait with the same three commands as a learned
automaton (turn left, turn right, walk forward), but decides from ground truth: the robot's pose
and the ball's position, read from the simulation, not from the cameras. It turns on the spot
until the ball is within ``aim_within_rad`` of straight ahead, then walks, and turns again only
when the bearing drifts beyond ``turn_beyond_rad``. Its time to reach the ball is what this gait
can do from a start pose; an evaluation reports a learned automaton's median time as a ratio to
it (``median_time_ratio_to_oracle``). No learned behaviour can see what it sees, so it is marked
privileged wherever it appears: its class attribute, evaluation results, and documents.

:class:`ArcServoOracle` may also walk on arcs (8 % faster over the study poses); it is the
yardstick of automata that use the arcs (``hfa eval --oracle-controller
humanoid.oracle:ArcServoOracle``), not the evaluations' default, so that every ratio reported for
the four-motion automata stays comparable.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from hfa.behaviors.base import Behavior
from hfa.world import Motion

if TYPE_CHECKING:
    from humanoid.world import HumanoidWorld

TURN_BEYOND_RAD = math.radians(12.0)
AIM_WITHIN_RAD = math.radians(4.0)
"""Chosen by ``hfa``-free search from poses 1-3 (docs/studies.md): the fastest pair of a small grid."""


def bearing_to_ball_rad(world: "HumanoidWorld") -> float:
    """PRIVILEGED: the ball's bearing from the robot's heading, in (-pi, pi], positive to the left."""
    x, y, heading = world.robot.base_pose()
    bx, by, _ = world.field.ball_position_m
    angle = math.atan2(by - y, bx - x) - heading
    return math.atan2(math.sin(angle), math.cos(angle))


class BallServoOracle(Behavior):
    """PRIVILEGED ground-truth ball servoing for :class:`humanoid.world.HumanoidWorld`.

    Args:
        turn_beyond_rad: While walking, turn when the ball's bearing exceeds this.
        aim_within_rad: While turning, walk again once the bearing is within this.
    """

    name = "ball_servo_oracle"
    privileged = True
    """It reads ground truth (the robot's pose, the ball's position), which no learned behaviour sees."""

    def __init__(self, *, turn_beyond_rad: float = TURN_BEYOND_RAD, aim_within_rad: float = AIM_WITHIN_RAD) -> None:
        super().__init__()
        if not 0 < aim_within_rad <= turn_beyond_rad < math.pi:
            raise ValueError(f"need 0 < aim_within_rad <= turn_beyond_rad < pi, got {aim_within_rad!r}, {turn_beyond_rad!r}")
        self.turn_beyond_rad = turn_beyond_rad
        self.aim_within_rad = aim_within_rad
        self.motion = Motion.STOP

    def choose(self, bearing_rad: float) -> Motion:
        """The command for a bearing, given the command running now (hysteresis between the thresholds)."""
        turning = self.motion in (Motion.LEFT, Motion.RIGHT)
        limit = self.aim_within_rad if turning or self.motion == Motion.STOP else self.turn_beyond_rad
        if abs(bearing_rad) <= limit:
            return Motion.FORWARD
        return Motion.LEFT if bearing_rad > 0 else Motion.RIGHT

    def on_start(self, world: "HumanoidWorld") -> None:
        self.motion = Motion.STOP
        self.on_pulse(world)

    def on_pulse(self, world: "HumanoidWorld") -> None:
        self.motion = self.choose(bearing_to_ball_rad(world))
        world.body.locomote(self.motion)

    def on_stop(self, world: "HumanoidWorld") -> None:
        self.motion = Motion.STOP
        world.body.locomote(Motion.STOP)


ARC_WITHIN_RAD = math.radians(60.0)
"""The fastest of 30, 45, 60, 90 and 180 degrees over the eight study poses (docs/studies.md)."""


class ArcServoOracle(BallServoOracle):
    """PRIVILEGED ground-truth ball servoing that may also walk on arcs (the world's ``walk_forward_left``/``_right``).

    It walks straight while the ball is within ``aim_within_rad`` of straight ahead, arcs toward
    it while within ``arc_within_rad``, and turns on the spot beyond.

    Args:
        arc_within_rad: Arc toward the ball while its bearing is within this, turn on the spot beyond.
        aim_within_rad: Walk straight while the bearing is within this.
    """

    name = "arc_servo_oracle"

    def __init__(self, *, arc_within_rad: float = ARC_WITHIN_RAD, aim_within_rad: float = AIM_WITHIN_RAD) -> None:
        if not 0 < aim_within_rad <= arc_within_rad <= math.pi:
            raise ValueError(f"need 0 < aim_within_rad <= arc_within_rad <= pi, got {aim_within_rad!r}, {arc_within_rad!r}")
        super().__init__(aim_within_rad=aim_within_rad)
        self.arc_within_rad = arc_within_rad

    def choose(self, bearing_rad: float) -> Motion:
        """The command for a bearing: straight, an arc, or a turn on the spot, toward the ball."""
        if abs(bearing_rad) <= self.aim_within_rad:
            return Motion.FORWARD
        left = bearing_rad > 0
        if abs(bearing_rad) <= self.arc_within_rad:
            return Motion.FORWARD_LEFT if left else Motion.FORWARD_RIGHT
        return Motion.LEFT if left else Motion.RIGHT
