"""The simulated AutonoMouse of Ch. 4: arena, two-motor body, eyes, sonar and bumpers.

Shared geometry of every AutonoMouse world (Robot Shaping L237-L264; notes
``robot-shaping-ch4_5.md`` §4). Coordinates are pixels, x to the right and y up, headings in
radians counter-clockwise from +x; a bearing is the angle of an object from the heading, positive
to the left. The book gives no wheelbase: one wheel step of difference turns the mouse 45°, so
headings fall on the book's eight directions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple, Sequence

import numpy as np

from hfa.world import Motion

ARENA_WIDTH_PX = 640.0
ARENA_HEIGHT_PX = 480.0
STEP_PX = 3.0
"""One AutonoMouse step (L237)."""
MAX_SPEED_PX = 2 * STEP_PX
"""Two steps per cycle: the mouse's, the light's and the predator's top speed (L237, L264)."""
TURN_PER_STEP_RAD = math.radians(45.0)
"""Heading change per step of difference between the wheels (chosen: one wheel alone turns 45°)."""

NOT_SEEN, RIGHT, LEFT, AHEAD = 0b00, 0b01, 0b10, 0b11
"""The two-bit codes of where an eye pair sees an object (L362)."""
MOTOR_STEPS = (-1, 0, 1, 2)
"""Steps per cycle of a wheel for its two-bit code 00, 01, 10, 11 (Fig. 4.2)."""
WHEEL_STEPS = dict(enumerate(MOTOR_STEPS))
"""Fig. 4.2 motor code of one wheel: one step back, still, one step forward, two steps forward."""
MOTOR_BITS = 4
"""A motor command: the left wheel's 2 bits, then the right wheel's."""
STILL = 0b0101
FORWARD_FAST = 0b1111
FORWARD_SLOW = 0b1010
BACKWARD = 0b0000
MOTION_COMMANDS = {Motion.FORWARD: FORWARD_FAST, Motion.LEFT: 0b0110, Motion.RIGHT: 0b1001, Motion.STOP: STILL}
"""How the toolkit's locomotion commands map to motor codes (a turn is one wheel still, the other a
step forward: 45° and a little way on)."""

POSITION_NAMES = {NOT_SEEN: "none", RIGHT: "right", LEFT: "left", AHEAD: "ahead"}


class Pose(NamedTuple):
    """Where the mouse is and where it faces (a named tuple: one is made every cycle)."""

    x_px: float
    y_px: float
    heading_rad: float

    @property
    def xy(self) -> tuple[float, float]:
        return (self.x_px, self.y_px)


def wheel_steps(command: int | None) -> tuple[int, int]:
    """(left, right) steps of a 4-bit motor command; None (no effector message) stands still."""
    if command is None:
        return (0, 0)
    if not 0 <= command < 1 << MOTOR_BITS:
        raise ValueError(f"motor command {command!r} must be a {MOTOR_BITS}-bit integer")
    return WHEEL_STEPS[command >> 2], WHEEL_STEPS[command & 0b11]


def move(pose: Pose, left_steps: int, right_steps: int) -> Pose:
    """The pose after one cycle of differential drive: the heading turns 45° per step of wheel
    difference and the mouse rolls the mean wheel travel along the mid-turn heading. The arena
    walls stop it."""
    turn = (right_steps - left_steps) * TURN_PER_STEP_RAD
    heading = pose.heading_rad + turn / 2
    distance = (left_steps + right_steps) / 2.0 * STEP_PX
    x = min(max(pose.x_px + distance * math.cos(heading), 0.0), ARENA_WIDTH_PX)
    y = min(max(pose.y_px + distance * math.sin(heading), 0.0), ARENA_HEIGHT_PX)
    return Pose(x, y, math.remainder(pose.heading_rad + turn, math.tau))


def distance(a: tuple[float, float], b: tuple[float, float]) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])


def bearing(pose: Pose, point: tuple[float, float]) -> float:
    """Angle of ``point`` from the heading, in (-pi, pi], positive to the left."""
    return math.remainder(math.atan2(point[1] - pose.y_px, point[0] - pose.x_px) - pose.heading_rad, math.tau)


def two_eye_code(bearing_rad: float) -> int:
    """Two 180° eyes overlapping by 90° ahead (L240-L242): AHEAD (|bearing| <= 45°, both eyes),
    LEFT (45..135°), RIGHT (-135..-45°) or NOT_SEEN behind."""
    b = math.remainder(bearing_rad, math.tau)
    if abs(b) <= math.pi / 4:
        return AHEAD
    if abs(b) > 3 * math.pi / 4:
        return NOT_SEEN
    return LEFT if b > 0 else RIGHT


def four_eye_code(angle_rad: float) -> int:
    """Four 90° eyes without overlap (L240): one bit per eye, ordered front, left, rear, right."""
    sector = int(((angle_rad + math.pi / 4) % math.tau) // (math.pi / 2))  # 0 front, 1 left, 2 rear, 3 right
    return 1 << (3 - sector)


@dataclass
class MovingObject:
    """A point moving in a straight line at constant speed, bouncing off the arena walls (L338)."""

    x_px: float
    y_px: float
    vx_px: float
    vy_px: float

    @property
    def xy(self) -> tuple[float, float]:
        return (self.x_px, self.y_px)

    @classmethod
    def random(cls, rng: np.random.Generator, speed_px: float = MAX_SPEED_PX) -> "MovingObject":
        angle = rng.uniform(-math.pi, math.pi)
        return cls(float(rng.uniform(0, ARENA_WIDTH_PX)), float(rng.uniform(0, ARENA_HEIGHT_PX)),
                   speed_px * math.cos(angle), speed_px * math.sin(angle))

    def advance(self) -> None:
        self.x_px, self.vx_px = _bounce(self.x_px + self.vx_px, self.vx_px, ARENA_WIDTH_PX)
        self.y_px, self.vy_px = _bounce(self.y_px + self.vy_px, self.vy_px, ARENA_HEIGHT_PX)


def _bounce(position: float, velocity: float, limit: float) -> tuple[float, float]:
    if position < 0.0:
        return -position, -velocity
    if position > limit:
        return 2 * limit - position, -velocity
    return position, velocity


Segment = tuple[tuple[float, float], tuple[float, float]]
ARENA_WALLS: tuple[Segment, ...] = (
    ((0.0, 0.0), (ARENA_WIDTH_PX, 0.0)), ((ARENA_WIDTH_PX, 0.0), (ARENA_WIDTH_PX, ARENA_HEIGHT_PX)),
    ((ARENA_WIDTH_PX, ARENA_HEIGHT_PX), (0.0, ARENA_HEIGHT_PX)), ((0.0, ARENA_HEIGHT_PX), (0.0, 0.0)))


def ray_distance(origin: tuple[float, float], angle_rad: float, segments: Sequence[Segment]) -> float:
    """Distance along a ray to the nearest segment it hits (inf if none)."""
    ox, oy = origin
    dx, dy = math.cos(angle_rad), math.sin(angle_rad)
    best = math.inf
    for (ax, ay), (bx, by) in segments:
        ex, ey = bx - ax, by - ay
        denominator = dx * ey - dy * ex
        if abs(denominator) < 1e-12:
            continue
        t = ((ax - ox) * ey - (ay - oy) * ex) / denominator  # along the ray
        u = ((ax - ox) * dy - (ay - oy) * dx) / denominator  # along the segment
        if t >= 0.0 and 0.0 <= u <= 1.0:
            best = min(best, t)
    return best


def segments_cross(p: tuple[float, float], q: tuple[float, float], segment: Segment) -> bool:
    """Whether the segment p-q crosses ``segment`` (used for the wall hiding the light)."""
    (ax, ay), (bx, by) = segment

    def side(ux: float, uy: float, vx: float, vy: float, wx: float, wy: float) -> float:
        return (vx - ux) * (wy - uy) - (vy - uy) * (wx - ux)

    d1, d2 = side(ax, ay, bx, by, *p), side(ax, ay, bx, by, *q)
    d3, d4 = side(*p, *q, ax, ay), side(*p, *q, bx, by)
    return d1 * d2 < 0 and d3 * d4 < 0


def sonar_px(pose: Pose, segments: Sequence[Segment]) -> float:
    """The highly directional sonar (L539): distance to the obstacle straight ahead."""
    return ray_distance(pose.xy, pose.heading_rad, segments)


BUMPER_ANGLE_RAD = math.radians(60.0)
BUMPER_REACH_PX = 12.0


def bumpers(pose: Pose, segments: Sequence[Segment]) -> tuple[bool, bool]:
    """(left, right) side bumpers: an obstacle within reach at 60° to either side (L242)."""
    return tuple(ray_distance(pose.xy, pose.heading_rad + s * BUMPER_ANGLE_RAD, segments) <= BUMPER_REACH_PX
                 for s in (1, -1))


class AutonoMouse:
    """The body: it keeps the latest motor command and executes it once per cycle.

    ``locomote`` (the toolkit's body interface) and ``drive`` (a 4-bit Fig. 4.2 motor code) both
    set the command; ``wheels`` and ``motions`` override how a command turns into wheel steps and
    which command each locomotion stands for (Find Hidden's 2-bit code).
    """

    def __init__(self, pose: Pose, *, wheels=wheel_steps, motions=MOTION_COMMANDS) -> None:
        self.pose = pose
        self.command: int | None = STILL
        self.wheels = wheels
        self.motions = motions

    def locomote(self, motion: Motion) -> None:
        motion = Motion(motion)
        if motion not in self.motions:  # the arcs: no motor code of the book walks on them
            raise ValueError(f"the AutonoMouse has no motor command for {motion.value!r}; its motions: {', '.join(m.value for m in self.motions)}")
        self.command = self.motions[motion]

    def drive(self, command: int | None) -> None:
        self.wheels(command)  # validates
        self.command = command

    def moved(self, pose: Pose | None = None) -> Pose:
        """The pose the current command leads to from ``pose`` (default: the current pose)."""
        return move(self.pose if pose is None else pose, *self.wheels(self.command))

    def advance(self) -> None:
        self.pose = self.moved()


def random_pose(rng: np.random.Generator, margin_px: float = 20.0) -> Pose:
    return Pose(float(rng.uniform(margin_px, ARENA_WIDTH_PX - margin_px)),
                float(rng.uniform(margin_px, ARENA_HEIGHT_PX - margin_px)), float(rng.uniform(-math.pi, math.pi)))

