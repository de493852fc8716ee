"""The panel's 3D view: the world's scene drawn with viser primitives, and a camera that follows its body.

The panel knows no simulator. A world that offers views (:class:`hfa.world.Views`) describes
its scene as plain shapes (boxes, spheres, cylinders with poses and colours); each becomes a viser
primitive, moved in place while it keeps its look, and redrawn when its size or colour changes
(a door that opens) or when it comes or goes (a key picked up). The camera follows what the
world's ``focus`` names. Scenes are built and updated only from the control loop's thread.
"""

from __future__ import annotations

import math
from collections import Counter

import numpy as np

from hfa.world import Focus, Shape, Views


def _rgb(rgba) -> tuple[int, int, int]:
    return tuple(int(round(255 * min(max(c, 0.0), 1.0))) for c in rgba[:3])


class SceneView:
    """The world's shapes in a viser scene, one primitive per shape, updated in one batch per frame."""

    def __init__(self, server, world, *, root: str = "/world") -> None:
        self.server, self.world, self.root = server, world, root
        self._drawn: dict[str, tuple[tuple, object, tuple]] = {}  # key -> (look, handle, pose)
        self.rebuild()

    def rebuild(self) -> None:
        """Draw the scene anew (a reset may rebuild the world's bodies)."""
        for _, handle, _ in self._drawn.values():
            handle.remove()
        self._drawn = {}
        self.update()

    def update(self) -> None:
        """Move every shape to where the world has it now; add, redraw or remove those that changed."""
        if not isinstance(self.world, Views):
            return
        seen: Counter[str] = Counter()
        keep = set()
        with self.server.atomic():
            for shape in self.world.scene():
                key = f"{shape.name}#{seen[shape.name]}".replace("/", ".")
                seen[shape.name] += 1
                keep.add(key)
                look, pose = (shape.kind, shape.size, shape.rgba), (shape.position, shape.wxyz())
                drawn = self._drawn.get(key)
                if drawn is not None and drawn[0] != look:
                    drawn[1].remove()
                    drawn = None
                if drawn is None:
                    self._drawn[key] = (look, self._add(f"{self.root}/{key}", shape), pose)
                elif drawn[2] != pose:
                    drawn[1].position, drawn[1].wxyz = pose
                    self._drawn[key] = (look, drawn[1], pose)
            for key in set(self._drawn) - keep:
                self._drawn.pop(key)[1].remove()

    def _add(self, name: str, shape: Shape):
        scene, rgb, opacity = self.server.scene, _rgb(shape.rgba), (shape.rgba[3] if shape.rgba[3] < 1.0 else None)
        where = {"position": shape.position, "wxyz": shape.wxyz(), "opacity": opacity}
        if shape.kind == "box":
            return scene.add_box(name, color=rgb, dimensions=tuple(shape.size), **where)
        if shape.kind == "sphere":
            return scene.add_icosphere(name, radius=shape.size[0], color=rgb, **where)
        if shape.kind == "cylinder":
            return scene.add_cylinder(name, radius=shape.size[0], height=shape.size[1], color=rgb, **where)
        raise ValueError(f"shape {shape.name!r}: kind must be box, sphere or cylinder, got {shape.kind!r}")

    def focus(self) -> Focus | None:
        """What the camera follows, if the world names anything."""
        return self.world.focus() if isinstance(self.world, Views) else None


class FollowCamera:
    """Keeps every tab's camera looking at the robot as it moves; tabs may still orbit and zoom.

    Each update puts the camera's look-at point on the robot and keeps the tab's own viewing
    offset (its camera position minus its look-at point), so an orbit or a zoom stays, and a
    camera report that arrives late from the browser cannot drag the view back to where the
    robot was. A tab's camera is moved only after the tab has reported its own camera once, or
    the browser's first report would undo the move. After :meth:`reset` (a new episode) the
    camera goes behind the robot again.
    """

    def __init__(self) -> None:
        self._targets: dict[int, np.ndarray] = {}
        self._reported: set[int] = set()
        self._watched: set[int] = set()

    def reset(self) -> None:
        """Put every camera behind the robot again on the next update."""
        self._targets.clear()

    def update(self, clients: dict, focus: Focus) -> None:
        """Look at ``focus`` from every tab that has reported its camera (from behind it after a reset)."""
        x, y, yaw, distance = focus.x, focus.y, focus.yaw, focus.distance
        target = np.array([x, y, 0.2 * distance])
        for client_id, client in clients.items():
            if client_id not in self._watched:
                self._watched.add(client_id)
                client.camera.on_update(lambda _, i=client_id: self._reported.add(i))  # a flag only
            if client_id not in self._reported:
                continue
            last = self._targets.get(client_id)
            if last is None:
                offset = np.array([-distance * math.cos(yaw), -distance * math.sin(yaw), 0.6 * distance])
            elif np.allclose(last, target):
                continue
            else:
                offset = np.asarray(client.camera.position) - np.asarray(client.camera.look_at)
            with client.atomic():  # position first: viser moves look_at with it, so look_at is set after
                client.camera.position = target + offset
                client.camera.look_at = target
            self._targets[client_id] = target
