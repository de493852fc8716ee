"""The humanoid's own scripted teachers, which know its camera (registered with its world id).

The hierarchy's stop teacher stops the robot where the ball looks as big as it does from
:data:`hfa.demonstrators.STOP_DISTANCE_M`, by the pinhole model of the humanoid's cameras; ``teleop``'s recipes find
it through ``hfa.registry.demonstrator("humanoid/BallField-v1", "stop_when_big")``.
"""

from __future__ import annotations

from typing import Any, Callable

from hfa.demonstrators import STOP_DISTANCE_M, StopWhenBig, pinhole_ball_size
from humanoid.camera import FOCAL_PX
from humanoid.field import BALL_RADIUS_M


def ball_size_at(distance_m: float) -> float:
    """The ball's bounding-box area in native pixels seen from ``distance_m`` by the humanoid's cameras."""
    return pinhole_ball_size(distance_m, focal_px=FOCAL_PX, ball_radius_m=BALL_RADIUS_M)


def stop_when_big(**kwargs: Any) -> StopWhenBig:
    """Approach until the ball looks as big as from ``STOP_DISTANCE_M``, then stop."""
    return StopWhenBig(stop_size_px=ball_size_at(STOP_DISTANCE_M), **kwargs)


def demonstrators() -> dict[str, Callable[..., Any]]:
    """The teachers ``humanoid/BallField-v1`` registers (its ``demonstrators`` entry point)."""
    return {"stop_when_big": stop_when_big}
