"""The one adapter between the project's wxyz quaternions and pybullet's xyzw."""

from __future__ import annotations

import math
import numpy as np


def to_pybullet(quat_wxyz) -> tuple[float, float, float, float]:
    """wxyz (project) to xyzw (pybullet)."""
    w, x, y, z = (float(c) for c in quat_wxyz)
    return (x, y, z, w)


def from_pybullet(quat_xyzw) -> np.ndarray:
    """xyzw (pybullet) to a wxyz array (project)."""
    x, y, z, w = quat_xyzw
    return np.array([w, x, y, z], dtype=float)


def yaw_quat_wxyz(yaw_rad: float) -> np.ndarray:
    """Rotation about +z by ``yaw_rad``."""
    return np.array([math.cos(yaw_rad / 2), 0.0, 0.0, math.sin(yaw_rad / 2)])


def pitch_quat_wxyz(pitch_rad: float) -> np.ndarray:
    """Rotation about +y by ``pitch_rad``."""
    return np.array([math.cos(pitch_rad / 2), 0.0, math.sin(pitch_rad / 2), 0.0])


def multiply(a_wxyz, b_wxyz) -> np.ndarray:
    """Hamilton product a * b of two wxyz quaternions (b applied first)."""
    w1, x1, y1, z1 = a_wxyz
    w2, x2, y2, z2 = b_wxyz
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def rotation_matrix(quat_wxyz) -> np.ndarray:
    """3x3 rotation matrix of a unit wxyz quaternion."""
    w, x, y, z = (float(c) for c in quat_wxyz)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])
