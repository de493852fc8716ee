"""The panel's 3D view: the world's bodies drawn in a viser scene, and a camera that follows the robot.

A pybullet world (one with a ``client_id``, as :class:`humanoid.world.HumanoidWorld`) is mirrored
shape by shape from pybullet's own visual shapes, so the robot's links move with its joints
exactly as simulated and the field needs no second description. The toy world has no bodies; it
is drawn as a box on the plane with the ball on its pillar. Scenes are built and updated only
from the control loop's thread.
"""

from __future__ import annotations

import math

import numpy as np

from humanoid.quat import from_pybullet

ROBOT_RGB = (170, 170, 185)
TOY_ROBOT_RGB = (40, 90, 230)
"""The toy robot is blue: it stands out from the field, the pillar and the ball."""
GROUND_RGB = (46, 128, 46)
BALL_RGB = (255, 115, 0)
PILLAR_RGB = (56, 158, 66)


def _rgb(rgba) -> tuple[int, int, int]:
    rgb = tuple(int(round(255 * c)) for c in rgba[:3])
    return ROBOT_RGB if rgb == (255, 255, 255) else rgb


class PybulletScene:
    """Every visual shape of a pybullet client, one viser frame per link, posed on each update."""

    def __init__(self, server, world, *, root: str = "/world") -> None:
        self.server, self.world, self.root = server, world, root
        self._root = None
        self.rebuild()

    def rebuild(self) -> None:
        """Draw the bodies anew (a reset rebuilds the simulation)."""
        from humanoid._pybullet import pybullet as p

        if self._root is not None:
            self._root.remove()
        c = self.world.client_id
        self._root = self.server.scene.add_frame(self.root, show_axes=False)
        self._moving: list[tuple[int, int, object]] = []
        for i in range(p.getNumBodies(physicsClientId=c)):
            body = p.getBodyUniqueId(i, physicsClientId=c)
            moving = p.getNumJoints(body, physicsClientId=c) > 0 or p.getDynamicsInfo(body, -1, physicsClientId=c)[0] > 0
            frames: dict[int, object] = {}
            for n, shape in enumerate(p.getVisualShapeData(body, physicsClientId=c)):
                link, geom, dims, pos, orn, rgba = shape[1], shape[2], shape[3], shape[5], shape[6], shape[7]
                if link not in frames:
                    frames[link] = self.server.scene.add_frame(f"{self.root}/b{body}/l{link}", show_axes=False)
                    self._pose(p, body, link, frames[link])
                    if moving:
                        self._moving.append((body, link, frames[link]))
                self._add_shape(f"{self.root}/b{body}/l{link}/s{n}", p, geom, dims, pos, from_pybullet(orn), _rgb(rgba))

    def _add_shape(self, name, p, geom, dims, pos, wxyz, rgb) -> None:
        scene = self.server.scene
        if geom == p.GEOM_BOX:
            scene.add_box(name, color=rgb, dimensions=tuple(dims), position=pos, wxyz=wxyz)
        elif geom == p.GEOM_SPHERE:
            scene.add_icosphere(name, radius=dims[0], color=rgb, position=pos, wxyz=wxyz)
        elif geom == p.GEOM_CYLINDER:
            scene.add_cylinder(name, radius=dims[1], height=dims[0], color=rgb, position=pos, wxyz=wxyz)

    def _pose(self, p, body: int, link: int, frame) -> None:
        c = self.world.client_id
        if link == -1:  # pybullet reports the base's inertial frame, not its URDF frame
            com_pos, com_orn = p.getBasePositionAndOrientation(body, physicsClientId=c)
            info = p.getDynamicsInfo(body, -1, physicsClientId=c)
            pos, orn = p.multiplyTransforms(com_pos, com_orn, *p.invertTransform(info[3], info[4]))
        else:
            state = p.getLinkState(body, link, computeForwardKinematics=True, physicsClientId=c)
            pos, orn = state[4], state[5]
        frame.position, frame.wxyz = pos, from_pybullet(orn)

    def update(self) -> None:
        """Move every moving link to its simulated pose, in one batch."""
        from humanoid._pybullet import pybullet as p

        with self.server.atomic():
            for body, link, frame in self._moving:
                self._pose(p, body, link, frame)

    def robot_pose(self) -> tuple[float, float, float]:
        """``(x_m, y_m, yaw_rad)`` of the robot, for the follow camera."""
        x, y, yaw = self.world.robot.base_pose()
        return float(x), float(y), float(yaw)


class ToyScene:
    """The toy world: the robot as a box with a nose, the ball on its pillar at the origin."""

    def __init__(self, server, world, *, root: str = "/world") -> None:
        self.server, self.world = server, world
        scene = server.scene
        scene.add_box(f"{root}/ground", color=GROUND_RGB, dimensions=(6.0, 6.0, 0.002))
        height = 0.36
        scene.add_cylinder(f"{root}/pillar", radius=0.03, height=height, color=PILLAR_RGB,
                           position=(0, 0, height / 2))
        scene.add_icosphere(f"{root}/ball", radius=world.ball_radius_m, color=BALL_RGB, position=(0, 0, height))
        self.robot = scene.add_frame(f"{root}/robot", show_axes=False)
        scene.add_box(f"{root}/robot/body", color=TOY_ROBOT_RGB, dimensions=(0.08, 0.12, 0.4), position=(0, 0, 0.2))
        scene.add_box(f"{root}/robot/nose", color=(40, 40, 40), dimensions=(0.04, 0.04, 0.04), position=(0.06, 0, 0.36))
        self.update()

    def rebuild(self) -> None:
        """Nothing to rebuild: the toy's bodies never change."""
        self.update()

    def update(self) -> None:
        x, y, yaw = self.robot_pose()
        self.robot.position, self.robot.wxyz = (x, y, 0.0), (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))

    def robot_pose(self) -> tuple[float, float, float]:
        return float(self.world.x), float(self.world.y), float(self.world.yaw)


def make_scene(server, world):
    """The scene for ``world``: mirrored from pybullet if it has a client, else the toy's drawing."""
    return PybulletScene(server, world) if hasattr(world, "client_id") else ToyScene(server, world)


class FollowCamera:
    """Keeps every tab's camera looking at the robot as it moves; tabs may still orbit and zoom.

    Each update puts the camera's look-at point on the robot and keeps the tab's own viewing
    offset (its camera position minus its look-at point), so an orbit or a zoom stays, and a
    camera report that arrives late from the browser cannot drag the view back to where the
    robot was. A tab's camera is moved only after the tab has reported its own camera once, or
    the browser's first report would undo the move. After :meth:`reset` (a new episode) the
    camera goes behind the robot again.
    """

    def __init__(self, *, distance_m: float = 1.2, height_m: float = 0.7) -> None:
        self.distance_m, self.height_m = distance_m, height_m
        self._targets: dict[int, np.ndarray] = {}
        self._reported: set[int] = set()
        self._watched: set[int] = set()

    def reset(self) -> None:
        """Put every camera behind the robot again on the next update."""
        self._targets.clear()

    def update(self, clients: dict, pose: tuple[float, float, float]) -> None:
        x, y, yaw = pose
        target = np.array([x, y, 0.25])
        for client_id, client in clients.items():
            if client_id not in self._watched:
                self._watched.add(client_id)
                client.camera.on_update(lambda _, i=client_id: self._reported.add(i))  # a flag only
            if client_id not in self._reported:
                continue
            last = self._targets.get(client_id)
            if last is None:
                offset = np.array([-self.distance_m * math.cos(yaw), -self.distance_m * math.sin(yaw), self.height_m])
            elif np.allclose(last, target):
                continue
            else:
                offset = np.asarray(client.camera.position) - np.asarray(client.camera.look_at)
            with client.atomic():  # position first: viser moves look_at with it, so look_at is set after
                client.camera.position = target + offset
                client.camera.look_at = target
            self._targets[client_id] = target
