"""What people see of the humanoid world (:class:`hfa.world.Views`): its camera images and its bodies as shapes.

The scene is read from pybullet's own visual shapes, so the robot's links move with its joints
exactly as simulated and the field needs no second description: each box, sphere and cylinder
becomes an :class:`hfa.world.Shape` posed in the world (the link's URDF frame, then the shape's
own offset). The camera images are rendered small for people, separately from the detector's
windowed renders, and the box drawn on an image is the detector's report for that camera, so a
caption made from the same report never contradicts its image.
"""

from __future__ import annotations

import numpy as np

from hfa.world import Shape
from humanoid._pybullet import pybullet as p
from humanoid.camera import NATIVE_WIDTH_PX, Window, render
from humanoid.quat import from_pybullet
from humanoid.vision import MASTER, SLAVE

ROBOT_RGBA = (0.67, 0.67, 0.73, 1.0)
"""The robot's links, which the URDF leaves white: grey stands out from the field's lines."""
BOX_RGB = (255, 0, 255)
CAMERAS = ((MASTER, "master"), (SLAVE, "slave"))
"""Camera names as the robot reports them, and the role each plays for the blob detector."""
VIEW_WIDTH_PX = 160


def visual_parts(client: int, names: dict[int, str]) -> list[tuple[int, int, int, tuple, tuple, tuple, tuple, str]]:
    """Every box, sphere and cylinder of every body: (body, link, geometry, dimensions, local position, local orientation, rgba, name).

    ``names`` names bodies by id (the field's ground, pillar and ball); others go by their URDF name.
    """
    parts = []
    for i in range(p.getNumBodies(physicsClientId=client)):
        body = p.getBodyUniqueId(i, physicsClientId=client)
        body_name = p.getBodyInfo(body, physicsClientId=client)[1].decode() or f"body{body}"
        for shape in p.getVisualShapeData(body, physicsClientId=client):
            link, geom, dims, pos, orn, rgba = shape[1], shape[2], shape[3], shape[5], shape[6], shape[7]
            if geom not in (p.GEOM_BOX, p.GEOM_SPHERE, p.GEOM_CYLINDER):
                continue
            link_name = "base" if link == -1 else p.getJointInfo(body, link, physicsClientId=client)[12].decode()
            rgba = ROBOT_RGBA if tuple(rgba[:3]) == (1.0, 1.0, 1.0) else tuple(float(c) for c in rgba)
            parts.append((body, link, geom, tuple(dims), tuple(pos), tuple(orn), rgba, names.get(body) or f"{body_name}/{link_name}"))
    return parts


def _link_pose(client: int, body: int, link: int) -> tuple[tuple, tuple]:
    if link == -1:  # pybullet reports the base's inertial frame, not its URDF frame
        com_pos, com_orn = p.getBasePositionAndOrientation(body, physicsClientId=client)
        info = p.getDynamicsInfo(body, -1, physicsClientId=client)
        return p.multiplyTransforms(com_pos, com_orn, *p.invertTransform(info[3], info[4]))
    state = p.getLinkState(body, link, computeForwardKinematics=True, physicsClientId=client)
    return state[4], state[5]


def scene_shapes(client: int, parts) -> tuple[Shape, ...]:
    """The ``parts`` (from :func:`visual_parts`) posed where the simulation has them now."""
    poses: dict[tuple[int, int], tuple] = {}
    shapes = []
    for body, link, geom, dims, pos, orn, rgba, name in parts:
        if (body, link) not in poses:
            poses[body, link] = _link_pose(client, body, link)
        where, how = p.multiplyTransforms(*poses[body, link], pos, orn)
        wxyz = tuple(float(c) for c in from_pybullet(how))
        if geom == p.GEOM_BOX:
            kind, size = "box", dims[:3]
        elif geom == p.GEOM_SPHERE:
            kind, size = "sphere", dims[:1]
        else:  # pybullet gives a cylinder's (length, radius)
            kind, size = "cylinder", (dims[1], dims[0])
        shapes.append(Shape(name, kind, tuple(float(v) for v in size), tuple(float(v) for v in where), rgba=rgba, orientation=wxyz))
    return tuple(shapes)


def draw_box(image: np.ndarray, box_px, *, scale: float, rgb=BOX_RGB, width_px: int = 2) -> np.ndarray:
    """``image`` with the rectangle ``(u0, v0, u1, v1)`` (native pixels, times ``scale``) drawn on it."""
    h, w = image.shape[:2]
    u0, v0, u1, v1 = (int(round(c * scale)) for c in box_px)
    u0, u1 = max(0, min(u0, w - 1)), max(0, min(u1, w))
    v0, v1 = max(0, min(v0, h - 1)), max(0, min(v1, h))
    out = image.copy()
    out[v0:v0 + width_px, u0:u1] = rgb
    out[max(v1 - width_px, 0):v1, u0:u1] = rgb
    out[v0:v1, u0:u0 + width_px] = rgb
    out[v0:v1, max(u1 - width_px, 0):u1] = rgb
    return out


def camera_frames(client: int, camera_poses, sighting, *, width_px: int = VIEW_WIDTH_PX) -> dict[str, np.ndarray]:
    """Both cameras' images, the ball boxed on the camera whose report the features come from."""
    window, scale = Window.full(width_px), width_px / NATIVE_WIDTH_PX
    frames = {}
    for name, role in CAMERAS:
        rgb = render(client, camera_poses[name], window)
        blob = sighting.blob if sighting.camera == role else None
        frames[name] = rgb if blob is None else draw_box(rgb, (blob.u0, blob.v0, blob.u1, blob.v1), scale=scale)
    return frames


def camera_captions(sighting) -> dict[str, str]:
    """What each camera's image shows: the ball boxed (and where), or no ball."""
    out = {}
    for name, role in CAMERAS:
        blob = sighting.blob if sighting.camera == role else None
        out[name] = (f"↑ {name} camera ({role}): no ball detected" if blob is None else
                     f"↑ {name} camera ({role}): **ball boxed** at x = {blob.x_px:.0f} px (the features come from this camera)")
    return out
