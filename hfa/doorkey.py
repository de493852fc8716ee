"""MiniGrid DoorKey as an ``hfa`` world, through the Gymnasium adapter (Farama's ``minigrid``).

The task is a natural hierarchy: get the key, open the door, reach the goal. The world declares
the targets ``key``, ``door`` and ``goal`` and parameterised features of the agent's own
observation, so that one automaton ``go_to(target)`` serves all three:

* ``facing(T)``: the cell ahead holds T;
* ``ahead_cells(T)``, ``right_cells(T)``: where T is in the agent's frame (cells ahead, cells to
  the right; 0 when T is not in view);
* ``visible(T)``: T is in view (the key leaves the grid once it is carried);

and two plain ones: ``ahead`` (what the cell ahead holds) and ``door_open``.

The observation is the fully observable one (``minigrid.wrappers.FullyObsWrapper``): the agent
sees the whole grid, still from its own position and heading. The partial 7x7 view would make
``go_to`` a search with memory, which the paper's go-to never needed (docs/decisions.md).

Starts: ``"key"`` (the environment's own layout, the default), ``"door"`` (the key already in
hand) and ``"goal"`` (key in hand, the door open, the agent in front of it): the situations in
which each of the three uses of ``go_to`` begins, so that it can be taught in each.

As a Gymnasium environment (for datasets) its observation is MiniGrid's ``image`` and
``direction``, without the ``mission``: one constant sentence for DoorKey, in a space of MiniGrid's
own (``MissionSpace``) that dataset formats cannot store.

Version history: v0, DoorKey-NxN-v0 of minigrid 3 with the fully observable wrapper.
"""

from __future__ import annotations

import math
import warnings
from typing import Any, Mapping

import numpy as np

from hfa.behaviors.atomic import action
from hfa.errors import DependencyNotInstalled
from hfa.features import boolean, categorical, continuous
from hfa.gym import GymWorld
from hfa.registry import Param, register
from hfa.world import Focus, Shape, Truth, Views

TARGETS = ("key", "door", "goal")
AHEAD = ("empty", "wall", "key", "door_locked", "door_closed", "door_open", "goal", "other")
ACTION_NAMES = ("left", "right", "forward", "pickup", "drop", "toggle")
"""MiniGrid's own action names, without ``done`` (a no-op, and the name of a flag state)."""
ACTIONS = tuple(action(name) for name in ACTION_NAMES)
"""The atomic behaviours of the DoorKey body (entry point of the ``hfa.behaviors`` group)."""
FEATURES = (
    boolean("facing", parameters=("target",)),
    continuous("ahead_cells", parameters=("target",)),
    continuous("right_cells", parameters=("target",)),
    boolean("visible", parameters=("target",)),
    categorical("ahead", AHEAD),
    boolean("door_open"),
)
SIZES = (5, 6, 8, 16)
_OBJECT = {"empty": 1, "wall": 2, "door": 4, "key": 5, "goal": 8, "agent": 10}
_DIRECTION = ((1, 0), (0, 1), (-1, 0), (0, -1))
"""MiniGrid's headings: east, south, west, north (x to the right, y down)."""


def _find(image: np.ndarray, kind: str) -> tuple[int, int] | None:
    cells = np.argwhere(image[:, :, 0] == _OBJECT[kind])
    return (int(cells[0][0]), int(cells[0][1])) if len(cells) else None


def _cell(image: np.ndarray, x: int, y: int) -> str:
    obj, _, state = (int(v) for v in image[x, y])
    if obj == _OBJECT["door"]:
        return ("door_open", "door_closed", "door_locked")[state]
    return {1: "empty", 2: "wall", 5: "key", 8: "goal"}.get(obj, "other")


def features_of(observation: Mapping[str, Any]) -> dict[str, Any]:
    """The DoorKey features from the agent's fully observable observation (grid and heading) alone."""
    image = observation["image"]
    ax, ay = _find(image, "agent")
    fx, fy = _DIRECTION[int(observation["direction"])]
    rx, ry = -fy, fx  # the agent's right, a quarter turn clockwise on a y-down grid
    out: dict[str, Any] = {"facing": {}, "ahead_cells": {}, "right_cells": {}, "visible": {}}
    for target in TARGETS:
        where = _find(image, target)
        dx, dy = (where[0] - ax, where[1] - ay) if where else (0, 0)
        out["visible"][target] = where is not None
        out["ahead_cells"][target] = float(dx * fx + dy * fy)
        out["right_cells"][target] = float(dx * rx + dy * ry)
        out["facing"][target] = where == (ax + fx, ay + fy)
    out["ahead"] = _cell(image, ax + fx, ay + fy)
    door = _find(image, "door")
    out["door_open"] = door is None or _cell(image, *door) == "door_open"  # hidden: the agent stands in the open door
    return out


class DoorKeyWorld(GymWorld, Views):
    """MiniGrid's ``MiniGrid-DoorKey-{size}x{size}-v0``, fully observed, as a world.

    Args:
        size: Grid size, walls included (5, 6, 8 or 16).
        tick_s: Simulated seconds per step.
    """

    def __init__(self, *, size: int = 6, tick_s: float = 0.1) -> None:
        try:
            import gymnasium
            from minigrid.wrappers import FullyObsWrapper
        except ImportError as exc:
            raise DependencyNotInstalled(f"the DoorKey world needs minigrid ({exc}); pip install 'hfa-toolkit[minigrid]'") from None
        if size not in SIZES:
            raise ValueError(f"size must be one of {SIZES}, got {size!r}")
        self.size = size
        with warnings.catch_warnings():  # importing minigrid and gymnasium's plugin loading both register its ids
            warnings.filterwarnings("ignore", message=".*Overriding environment")
            env = FullyObsWrapper(gymnasium.make(f"MiniGrid-DoorKey-{size}x{size}-v0", render_mode="rgb_array"))
        super().__init__(env, features=FEATURES, feature_fn=features_of, actions={n: i for i, n in enumerate(ACTION_NAMES)},
                         targets=TARGETS, tick_s=tick_s)

    @property
    def starts(self) -> dict[str, Any]:
        return {"key": "the environment's layout (the default)", "door": "the key already in hand",
                "goal": "key in hand, the door open, the agent in front of it facing it"}

    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None) -> None:
        """The seed's layout; ``options["start"]`` is ``"key"`` (default), ``"door"`` or ``"goal"`` (see :attr:`starts`)."""
        options = dict(options or {})
        start = options.pop("start", None)
        if start not in (None, *self.starts):
            raise ValueError(f"start: must be one of {list(self.starts)}, got {start!r}")
        super().reset(seed=seed, options=options)
        if start in (None, "key"):
            return
        env = self.env.unwrapped
        key = next(obj for obj in env.grid.grid if obj is not None and obj.type == "key")
        env.grid.set(*key.cur_pos, None)
        key.cur_pos = np.array([-1, -1])
        env.carrying = key
        if start == "goal":
            door = next(obj for obj in env.grid.grid if obj is not None and obj.type == "door")
            door.is_locked, door.is_open = False, True
            env.agent_pos, env.agent_dir = (int(door.cur_pos[0]) - 1, int(door.cur_pos[1])), 0
        self._read(self.env.observation(env.gen_obs()))

    @property
    def observation_space(self) -> Any:
        """MiniGrid's observation space without ``mission`` (see the module docstring)."""
        from gymnasium.spaces import Dict

        return Dict({k: v for k, v in self.env.observation_space.spaces.items() if k != "mission"})

    def env_observation(self) -> dict[str, Any]:
        return {k: v for k, v in self.observation.items() if k != "mission"}

    def truth(self) -> Truth:
        """Success (the goal entered) or failure (out of steps), the steps to the goal, the agent's cell and heading."""
        truth = super().truth()
        env = self.env.unwrapped
        gx, gy = env.width - 2, env.height - 2
        ax, ay = (int(v) for v in env.agent_pos)
        return Truth(success=truth.success, failure=truth.failure, progress=float(abs(gx - ax) + abs(gy - ay)),
                     pose=(float(ax), float(ay), float(env.agent_dir)))

    def frames(self) -> dict[str, np.ndarray]:
        """MiniGrid's own top view of the whole grid."""
        return {"grid": np.asarray(self.env.render(), dtype=np.uint8)}

    def scene(self) -> tuple[Shape, ...]:
        """Walls, door, key, goal and agent as boxes one cell wide (x right, y up = -grid y)."""
        colours = {"wall": (0.4, 0.4, 0.4, 1.0), "door": (0.8, 0.7, 0.1, 1.0), "key": (0.9, 0.8, 0.0, 1.0), "goal": (0.1, 0.7, 0.2, 1.0)}
        env = self.env.unwrapped
        shapes = []
        for i, obj in enumerate(env.grid.grid):
            if obj is not None and obj.type in colours:
                x, y = i % env.width, i // env.width
                height = 0.1 if obj.type == "door" and obj.is_open else (0.3 if obj.type == "key" else 1.0)
                shapes.append(Shape(obj.type, "box", (0.9, 0.9, height), (float(x), -float(y), height / 2), rgba=colours[obj.type]))
        ax, ay = (int(v) for v in env.agent_pos)
        yaw = -float(env.agent_dir) * math.pi / 2
        shapes.append(Shape("agent", "box", (0.6, 0.4, 0.5), (float(ax), -float(ay), 0.25), yaw=yaw, rgba=(0.9, 0.1, 0.1, 1.0)))
        return tuple(shapes)


    def focus(self) -> Focus:
        """The agent's cell, seen from four cells behind."""
        env = self.env.unwrapped
        return Focus(float(env.agent_pos[0]), -float(env.agent_pos[1]), -float(env.agent_dir) * math.pi / 2, distance=4.0)


def register_worlds() -> None:
    """Entry point of the ``hfa.worlds`` group: the DoorKey world's id."""
    register("hfa/DoorKey-v0", "hfa.doorkey:DoorKeyWorld", doc="MiniGrid DoorKey, fully observed: get the key, open the door, reach the goal.",
             params=(Param("size", "int", 6, choices=SIZES, doc="grid size, walls included"),
                     Param("tick_s", "float", 0.1, 0.001, 10.0, doc="simulated seconds per step")))
