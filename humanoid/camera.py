"""One OV7725-like pinhole camera rendered headless with pybullet's TinyRenderer.

A camera pose is ``(position_m, quaternion_wxyz)`` of a frame whose x axis is the optical axis,
y points left and z up: the robot's base frame when the head looks straight ahead. Image
coordinates are always native pixels of the 640x480 sensor (u right from the left edge, v down
from the top edge), whatever resolution is rendered: a :class:`Window` maps a rectangle of the
native image to a rendered pixel grid, so a small region can be rendered through an off-centre
frustum at a fraction of the cost of the full view.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from humanoid._pybullet import pybullet as p

from humanoid.quat import rotation_matrix, yaw_quat_wxyz

NATIVE_WIDTH_PX = 640
NATIVE_HEIGHT_PX = 480
HFOV_RAD = math.pi / 2
FOCAL_PX = (NATIVE_WIDTH_PX / 2) / math.tan(HFOV_RAD / 2)
BASELINE_M = 0.105
NEAR_M = 0.01
FAR_M = 12.0


def stereo_head_poses(x_m: float, y_m: float, yaw_rad: float, *, height_m: float, baseline_m: float = BASELINE_M) -> dict:
    """Poses of a level stereo head at ``(x_m, y_m, height_m)`` looking along ``yaw_rad``.

    For looking at the field without a robot (tests, views of a pose); returns
    ``{"left": (pos, quat_wxyz), "right": (pos, quat_wxyz)}`` like ``Robot.camera_poses``.
    """
    quat = tuple(yaw_quat_wxyz(yaw_rad))
    left = np.array([-math.sin(yaw_rad), math.cos(yaw_rad), 0.0]) * baseline_m / 2
    centre = np.array([x_m, y_m, height_m], dtype=float)
    return {"left": (tuple(centre + left), quat), "right": (tuple(centre - left), quat)}


@dataclass(frozen=True)
class Window:
    """A rectangle ``[u0, u1) x [v0, v1)`` of the native image rendered as ``width_px x height_px``."""

    u0: float
    v0: float
    u1: float
    v1: float
    width_px: int
    height_px: int

    @classmethod
    def full(cls, width_px: int) -> "Window":
        """The whole native image at ``width_px`` across (4:3, so the height follows)."""
        if not isinstance(width_px, int) or isinstance(width_px, bool) or not 16 <= width_px <= NATIVE_WIDTH_PX or width_px % 4:
            raise ValueError(f"render width must be a multiple of 4 in [16, {NATIVE_WIDTH_PX}], got {width_px!r}")
        return cls(0.0, 0.0, NATIVE_WIDTH_PX, NATIVE_HEIGHT_PX, width_px, width_px * 3 // 4)

    @property
    def scale(self) -> float:
        """Rendered pixels per native pixel."""
        return self.width_px / (self.u1 - self.u0)

    def touches_inner_edge(self, col0: int, row0: int, col1: int, row1: int) -> bool:
        """True iff a bounding box (rendered pixels, end-exclusive) touches an edge of the window
        that is not an edge of the native image, so the object may extend beyond the window."""
        return (
            (col0 == 0 and self.u0 > 0)
            or (row0 == 0 and self.v0 > 0)
            or (col1 == self.width_px and self.u1 < NATIVE_WIDTH_PX)
            or (row1 == self.height_px and self.v1 < NATIVE_HEIGHT_PX)
        )


def view_matrix(pose) -> list[float]:
    """pybullet's view matrix for a camera pose (x forward, y left, z up)."""
    pos, quat = pose
    R = rotation_matrix(quat)
    eye = np.asarray(pos, dtype=float)
    return p.computeViewMatrix(eye.tolist(), (eye + R[:, 0]).tolist(), R[:, 2].tolist())


def render(client_id: int, pose, window: Window) -> np.ndarray:
    """The RGB image (``height_px x width_px x 3``, uint8) of ``window`` seen from ``pose``."""
    s = NEAR_M / FOCAL_PX
    cx, cy = NATIVE_WIDTH_PX / 2, NATIVE_HEIGHT_PX / 2
    proj = p.computeProjectionMatrix(
        (window.u0 - cx) * s, (window.u1 - cx) * s, (cy - window.v1) * s, (cy - window.v0) * s, NEAR_M, FAR_M
    )
    out = p.getCameraImage(
        window.width_px,
        window.height_px,
        view_matrix(pose),
        proj,
        lightDirection=[0.0, 0.0, 1.0],
        lightAmbientCoeff=0.6,
        lightDiffuseCoeff=0.4,
        lightSpecularCoeff=0.0,
        shadow=0,
        flags=p.ER_NO_SEGMENTATION_MASK,
        renderer=p.ER_TINY_RENDERER,
        physicsClientId=client_id,
    )
    return np.asarray(out[2], dtype=np.uint8).reshape(window.height_px, window.width_px, 4)[:, :, :3]


def _in_camera_frame(point_m, pose) -> tuple[float, float, float]:
    """A world point in the camera frame of ``pose`` (x along the optical axis, y left, z up)."""
    pos, quat = pose
    d = [float(a) - float(b) for a, b in zip(point_m, pos)]
    R = rotation_matrix(quat).tolist()  # R^T d written out: a BLAS product's rounding differs by CPU
    x, y, z = (R[0][i] * d[0] + R[1][i] * d[1] + R[2][i] * d[2] for i in range(3))
    return x, y, z


def project(point_m, pose) -> tuple[float, float] | None:
    """Native pixel ``(u, v)`` of a world point seen from ``pose``; None if it is behind the camera."""
    x, y, z = _in_camera_frame(point_m, pose)
    if x <= NEAR_M:
        return None
    return (NATIVE_WIDTH_PX / 2 - FOCAL_PX * y / x, NATIVE_HEIGHT_PX / 2 - FOCAL_PX * z / x)


CULL_MARGIN_PX = 2.0
"""Native pixels added around a window by :func:`sphere_may_be_seen` (for the renderer's rounding)."""


def sphere_may_be_seen(centre_m, radius_m: float, pose, window: Window) -> bool:
    """False only if the sphere lies wholly outside the frustum of ``window`` seen from ``pose``
    (grown by :data:`CULL_MARGIN_PX` and a millimetre of radius), so no pixel of it can be rendered.

    The frustum's side planes pass through the camera: the sphere is outside one if its centre is
    more than the radius beyond it. A sphere near a corner can be outside the frustum yet not
    beyond any one plane; then this says True (render), never the reverse.
    """
    x, y, z = _in_camera_frame(centre_m, pose)
    r = radius_m + 1e-3
    if x < NEAR_M - r:
        return False
    cx, cy, m = NATIVE_WIDTH_PX / 2, NATIVE_HEIGHT_PX / 2, CULL_MARGIN_PX
    # (a, b, s): the plane a * x + b * s >= 0 bounds the view, s the sideways (y) or upward (z) coordinate.
    for a, b, s in ((cx - (window.u0 - m), -FOCAL_PX, y), ((window.u1 + m) - cx, FOCAL_PX, y),
                    (cy - (window.v0 - m), -FOCAL_PX, z), ((window.v1 + m) - cy, FOCAL_PX, z)):
        if a * x + b * s < -r * math.sqrt(a * a + b * b):
            return False
    return True
