"""The field of the paper's experiment: green ground, a green pillar, an orange ball at eye level.

The world frame's origin is the foot of the pillar (x, y on the ground, z up), so the ball is at
``(0, 0, ball_height_m)``. Only boxes, a cylinder and a sphere: TinyRenderer's cost grows with
what it draws. The field holds no randomness, so it is the same for every seed; run-to-run
variation comes from the sensors and servos.
"""

from __future__ import annotations

import contextlib
import math
from dataclasses import dataclass

from humanoid._pybullet import pybullet as p

from hfa.toy import START_POSES as TOY_START_POSES

BALL_RADIUS_M = 0.05
PILLAR_RADIUS_M = 0.03
FIELD_HALF_SIZE_M = 5.0
SUCCESS_RADIUS_M = 0.15
"""A run succeeds when the robot's torso is this close to the ball, horizontally (paper: about 15 cm)."""

GROUND_RGBA = (0.18, 0.50, 0.18, 1.0)
PILLAR_RGBA = (0.22, 0.62, 0.26, 1.0)
BALL_RGBA = (1.0, 0.45, 0.0, 1.0)

START_POSES = TOY_START_POSES
"""The three start poses ``(x_m, y_m, yaw_rad)``, each 1.40 m from the ball, with very different views (shared with the toy world, laid out alike)."""


def start_pose(start) -> tuple[float, float, float]:
    """The pose ``(x_m, y_m, yaw_rad)`` for a start given as 1, 2, 3, ``(x, y, yaw)`` or ``"x,y,yaw"``.

    Raises:
        ValueError: an unknown pose number, a malformed pose, or one off the field.
    """
    if isinstance(start, bool):
        raise ValueError(f"start: expected 1, 2, 3 or (x, y, yaw), got {start!r}")
    if isinstance(start, int):
        if start not in START_POSES:
            raise ValueError(f"start: pose number must be one of {sorted(START_POSES)}, got {start}")
        return START_POSES[start]
    if isinstance(start, str):
        parts = start.split(",")
        if len(parts) == 1 and parts[0].strip().isdigit():
            return start_pose(int(parts[0]))
        try:
            start = tuple(float(s) for s in parts)
        except ValueError:
            raise ValueError(f"start: expected 'x,y,yaw' (metres, metres, radians), got {start!r}") from None
    try:
        x, y, yaw = (float(v) for v in start)
    except (TypeError, ValueError, OverflowError):  # OverflowError: an integer too large for a float
        raise ValueError(f"start: expected 1, 2, 3 or (x, y, yaw), got {start!r}") from None
    if not all(math.isfinite(v) for v in (x, y, yaw)):
        raise ValueError(f"start: pose values must be finite, got {start!r}")
    if max(abs(x), abs(y)) > FIELD_HALF_SIZE_M - 0.5:
        raise ValueError(f"start: ({x}, {y}) is off the field (|x|, |y| <= {FIELD_HALF_SIZE_M - 0.5} m)")
    return (x, y, yaw)


@dataclass(frozen=True)
class Field:
    """The bodies of a built field, and the success test (ground truth: evaluation only)."""

    client_id: int
    ground_id: int
    pillar_id: int
    ball_id: int
    ball_height_m: float

    @property
    def ball_position_m(self) -> tuple[float, float, float]:
        """Where the ball's centre is, in the world frame."""
        return (0.0, 0.0, self.ball_height_m)

    def ball_distance_m(self, x_m: float, y_m: float) -> float:
        """Horizontal distance from ``(x_m, y_m)`` to the ball's centre."""
        return math.hypot(x_m, y_m)

    def reached(self, x_m: float, y_m: float) -> bool:
        """True iff ``(x_m, y_m)`` is within :data:`SUCCESS_RADIUS_M` of the ball."""
        return self.ball_distance_m(x_m, y_m) <= SUCCESS_RADIUS_M

    @contextlib.contextmanager
    def ground_unrendered(self):
        """Leave the ground out of the images rendered inside the block (the renderer skips a
        transparent shape), for the ball detector.

        The ground cannot hide anything above it and the colour thresholds never pick its green,
        so the detector finds the same blobs; it fills half of every frame, three quarters of
        TinyRenderer's time. Pictures for people are rendered outside the block.
        """
        p.changeVisualShape(self.ground_id, -1, rgbaColor=(*GROUND_RGBA[:3], 0.0), physicsClientId=self.client_id)
        try:
            yield
        finally:
            p.changeVisualShape(self.ground_id, -1, rgbaColor=GROUND_RGBA, physicsClientId=self.client_id)


def build_field(client_id: int, *, ball_height_m: float = 0.36) -> Field:
    """Add the ground, the pillar and the ball to the pybullet client ``client_id``.

    Args:
        ball_height_m: Height of the ball's centre: the robot's camera height, so the ball is at
            eye level as in the paper.
    """
    if not isinstance(ball_height_m, (int, float)) or not 2 * BALL_RADIUS_M < ball_height_m < 2.0:
        raise ValueError(f"ball_height_m must be a number in ({2 * BALL_RADIUS_M}, 2.0), got {ball_height_m!r}")
    c = client_id
    half = FIELD_HALF_SIZE_M
    ground = p.createMultiBody(
        0,
        p.createCollisionShape(p.GEOM_PLANE, physicsClientId=c),
        p.createVisualShape(p.GEOM_BOX, halfExtents=[half, half, 0.001], rgbaColor=GROUND_RGBA, physicsClientId=c),
        basePosition=[0, 0, 0],
        physicsClientId=c,
    )
    pillar_len = ball_height_m - BALL_RADIUS_M
    pillar = p.createMultiBody(
        0,
        p.createCollisionShape(p.GEOM_CYLINDER, radius=PILLAR_RADIUS_M, height=pillar_len, physicsClientId=c),
        p.createVisualShape(p.GEOM_CYLINDER, radius=PILLAR_RADIUS_M, length=pillar_len, rgbaColor=PILLAR_RGBA, physicsClientId=c),
        basePosition=[0, 0, pillar_len / 2],
        physicsClientId=c,
    )
    ball = p.createMultiBody(
        0,
        p.createCollisionShape(p.GEOM_SPHERE, radius=BALL_RADIUS_M, physicsClientId=c),
        p.createVisualShape(p.GEOM_SPHERE, radius=BALL_RADIUS_M, rgbaColor=BALL_RGBA, physicsClientId=c),
        basePosition=[0, 0, ball_height_m],
        physicsClientId=c,
    )
    return Field(client_id=c, ground_id=ground, pillar_id=pillar, ball_id=ball, ball_height_m=float(ball_height_m))
