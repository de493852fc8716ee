"""The AutonoMouse worlds of Ch. 4: Chase, Chase/Escape, Chase/Feed/Escape, Find Hidden, Search.

Each world is an :class:`hfa.world.World` (declared features, ``observe``, ``tick``, ``reset``, a
body that ``locomote``\\ s), so an automaton can be taught in it by demonstration, and it also gives
the two views the book's experiments need (L449, L544): the agent's sensor *bits*
(:meth:`AutonoMouseWorld.sensors`, a field -> int map) and the trainer's *geometry*
(:meth:`AutonoMouseWorld.geometry`). One cycle of a classifier system is
:meth:`AutonoMouseWorld.execute`: drive a motor command, tick, and hand the trainer a :class:`Move`.
Values the book does not give are module constants, documented in ``docs/shaping-reproduction.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from hfa.features import Feature, boolean, categorical
from hfa.world import Focus, Motion, Shape, Views, World
from shaping import autonomouse as am
from shaping.autonomouse import AutonoMouse, MovingObject, Pose

CLOSE_PX = 30.0
"""Below this distance the light is "very close" (close/far bit 0, L362)."""
LAIR_RADIUS_PX = 60.0
"""The lair is a disc of this radius centred in the upper-right corner (L338); inside it the
lair is "very close"."""
LAIR_XY = (am.ARENA_WIDTH_PX, am.ARENA_HEIGHT_PX)
FOOD_RANGE_PX = 45.0
"""Food is seen, and the mouse is hungry, within this distance (L237)."""
PREDATOR_ABSENT_CYCLES = (100, 300)
PREDATOR_PRESENT_CYCLES = (50, 150)
"""Uniform ranges of the predator's random absences and visits (L237: "random intervals")."""
CYCLE_S = 0.6
"""Simulated seconds per cycle: 100 cycles took about 60 s on the real robot (L846)."""


@dataclass(frozen=True)
class Sensor:
    """A field of the agent's input message: its name, width in bits and how it reads as a feature."""

    name: str
    width: int
    kind: str  # "eyes2", "eyes4", "flag" or "level"

    def feature(self) -> Feature:
        if self.kind == "eyes2":
            return categorical(self.name, tuple(am.POSITION_NAMES.values()))
        if self.kind == "eyes4":
            return categorical(self.name, ("none", "front", "left", "rear", "right"))
        if self.kind == "flag":
            return boolean(self.name)
        return categorical(self.name, tuple(range(1 << self.width)))

    def decode(self, value: int) -> Any:
        if self.kind == "eyes2":
            return am.POSITION_NAMES[value]
        if self.kind == "eyes4":
            return "none" if value == 0 else ("front", "left", "rear", "right")[4 - int(value).bit_length()]
        if self.kind == "flag":
            return bool(value)
        return int(value)


@dataclass(frozen=True)
class Geometry:
    """What the trainer sees: exact positions, from the simulator (L442)."""

    agent: Pose
    light: tuple[float, float] | None = None
    light_visible: bool = True
    lair: tuple[float, float] | None = None
    food: tuple[float, float] | None = None
    predator: tuple[float, float] | None = None
    """Position of a visible (Chase/Feed/Escape) predator when present."""
    predator_heard: bool = False
    sonar_px: float = math.inf
    bumpers: tuple[bool, bool] = (False, False)


@dataclass(frozen=True)
class Move:
    """One executed cycle as the trainer judges it.

    ``after`` is the world after the tick (both the mouse and the objects moved: reward the
    result); ``ideal`` is the world before it with only the mouse moved as commanded, in the ideal
    kinematics (reward the intention, L474).
    """

    before: Geometry
    after: Geometry
    ideal: Geometry
    command: int | None


SCENE_M_PER_PX = 0.01
"""The panel draws the arena at 1 px = 1 cm (a 6.4 m by 4.8 m floor)."""


class AutonoMouseWorld(World, Views):
    """Common loop of the AutonoMouse worlds: subclasses place objects, move them and read sensors.

    ``_wheels`` turns a motor command into wheel steps (default: the Fig. 4.2 two-motor code).
    ``OBSTACLES`` are the walls the world has (the arena's, and Find Hidden's hiding wall).
    """

    tick_s = CYCLE_S
    SENSORS: tuple[Sensor, ...] = ()
    OBSTACLES: tuple[am.Segment, ...] = am.ARENA_WALLS
    motor_bits = am.MOTOR_BITS
    MOTIONS = am.MOTION_COMMANDS

    def __init__(self) -> None:
        self.body = AutonoMouse(Pose(0.0, 0.0, 0.0), wheels=self._wheels, motions=self.MOTIONS)
        self.reset(seed=0)

    @staticmethod
    def _wheels(command: int | None) -> tuple[int, int]:
        return am.wheel_steps(command)

    @property
    def sensor_widths(self) -> dict[str, int]:
        """Bits of each input field, in message order."""
        return {s.name: s.width for s in self.SENSORS}

    @property
    def features(self) -> tuple[Feature, ...]:
        return tuple(s.feature() for s in self.SENSORS)

    def observe(self) -> dict[str, Any]:
        bits = self.sensors()
        return {s.name: s.decode(bits[s.name]) for s in self.SENSORS}

    @property
    def time_s(self) -> float:
        return self.n_cycles * self.tick_s

    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None) -> None:
        """A seeded random start; ``options["start"] = (x, y, heading)`` places the mouse (``"pose"``: the same, older name)."""
        self.rng = np.random.default_rng(seed)
        options = dict(options or {})
        pose = options.pop("start", options.pop("pose", None))
        self.body.pose = Pose(*map(float, pose)) if pose is not None else am.random_pose(self.rng)
        self.body.command = None
        self.n_cycles = 0
        self._place(options)

    def tick(self) -> None:
        self.body.advance()
        self._advance_objects()
        self.n_cycles += 1

    def stands_still(self, command: int | None) -> bool:
        """Whether a motor command leaves the mouse where it is and facing the same way."""
        return self._wheels(command) == (0, 0)

    def execute(self, command: int | None) -> Move:
        """One cycle of a learning agent: drive ``command``, tick, return what the trainer judges."""
        self.body.drive(command)
        before = self.geometry()
        ideal = self.geometry(self.body.moved())
        self.tick()
        return Move(before, self.geometry(), ideal, command)

    def frames(self) -> dict[str, np.ndarray]:
        """No camera: the panel shows the scene only."""
        return {}

    def scene(self) -> tuple[Shape, ...]:
        """The arena from the trainer's geometry (for people only): floor, walls, the mouse, light, lair, food, predator."""
        g, k = self.geometry(), SCENE_M_PER_PX
        shapes = self._arena_scene()
        if g.light is not None and g.light_visible:
            shapes.append(Shape("light", "sphere", (0.08,), (g.light[0] * k, g.light[1] * k, 0.15), rgba=(1.0, 0.85, 0.1, 1.0)))
        if g.lair is not None:
            shapes.append(Shape("lair", "cylinder", (LAIR_RADIUS_PX * k, 0.01), (g.lair[0] * k, g.lair[1] * k, 0.005), rgba=(0.5, 0.3, 0.1, 1.0)))
        if g.food is not None:
            shapes.append(Shape("food", "sphere", (0.06,), (g.food[0] * k, g.food[1] * k, 0.06), rgba=(0.2, 0.75, 0.2, 1.0)))
        if g.predator is not None:
            shapes.append(Shape("predator", "box", (0.3, 0.3, 0.3), (g.predator[0] * k, g.predator[1] * k, 0.15), rgba=(0.85, 0.1, 0.1, 1.0)))
        return tuple(shapes)

    def _arena_scene(self) -> list[Shape]:
        """The floor, the walls and the mouse: what every AutonoMouse world draws before its objects."""
        k = SCENE_M_PER_PX
        w, h = am.ARENA_WIDTH_PX * k, am.ARENA_HEIGHT_PX * k
        shapes = [Shape("floor", "box", (w, h, 0.002), (w / 2, h / 2, 0.0), rgba=(0.85, 0.85, 0.8, 1.0))]
        for (x0, y0), (x1, y1) in self.OBSTACLES:
            length = math.hypot(x1 - x0, y1 - y0) * k
            shapes.append(Shape("wall", "box", (length, 0.04, 0.2), ((x0 + x1) / 2 * k, (y0 + y1) / 2 * k, 0.1),
                                yaw=math.atan2(y1 - y0, x1 - x0), rgba=(0.35, 0.35, 0.4, 1.0)))
        a = self.body.pose
        shapes += [Shape("mouse", "box", (0.24, 0.16, 0.1), (a.x_px * k, a.y_px * k, 0.05), yaw=a.heading_rad, rgba=(0.16, 0.35, 0.9, 1.0)),
                   Shape("nose", "box", (0.05, 0.05, 0.05), ((a.x_px + 14 * math.cos(a.heading_rad)) * k,
                                                            (a.y_px + 14 * math.sin(a.heading_rad)) * k, 0.12),
                         yaw=a.heading_rad, rgba=(0.1, 0.1, 0.1, 1.0))]
        return shapes

    def focus(self) -> Focus:
        """The mouse, from 2.5 m behind (the arena is 6.4 m wide as drawn)."""
        a = self.body.pose
        return Focus(a.x_px * SCENE_M_PER_PX, a.y_px * SCENE_M_PER_PX, a.heading_rad, distance=2.5)

    # subclass hooks
    def _place(self, options: dict[str, Any]) -> None:
        if options:
            raise ValueError(f"{type(self).__name__}.reset: unknown options {sorted(options)}")

    def _advance_objects(self) -> None:
        pass

    def sensors(self) -> dict[str, int]:
        """The agent's input fields as integers (see ``SENSORS``)."""
        raise NotImplementedError

    def geometry(self, pose: Pose | None = None) -> Geometry:
        """The trainer's view, with the mouse at ``pose`` (default: where it is) and the objects as they are."""
        raise NotImplementedError


def _far(pose: Pose, xy: tuple[float, float], close_px: float = CLOSE_PX) -> int:
    return int(am.distance(pose.xy, xy) > close_px)


class ChaseWorld(AutonoMouseWorld):
    """One moving light (L234): two standard eyes, 2 bits."""

    SENSORS = (Sensor("light_position", 2, "eyes2"),)

    def _place(self, options: dict[str, Any]) -> None:
        light = options.pop("light", None)
        self.light = MovingObject(*map(float, light)) if light is not None else MovingObject.random(self.rng)
        super()._place(options)

    def _advance_objects(self) -> None:
        self.light.advance()

    def sensors(self) -> dict[str, int]:
        return {"light_position": am.two_eye_code(am.bearing(self.body.pose, self.light.xy))}

    def geometry(self, pose: Pose | None = None) -> Geometry:
        return Geometry(agent=pose or self.body.pose, light=self.light.xy)


class _Predator:
    """The random appearance schedule of a predator: absent for a while, then present for a while."""

    def __init__(self, rng: np.random.Generator, absent: tuple[int, int], present: tuple[int, int],
                 always: bool | None) -> None:
        self.rng, self.absent, self.present, self.always = rng, absent, present, always
        self.here = bool(always)
        self.left = self._draw()

    def _draw(self) -> int:
        low, high = self.present if self.here else self.absent
        return int(self.rng.integers(low, high + 1))

    def advance(self) -> bool:
        """Count a cycle down; True when the predator just appeared."""
        if self.always is not None:
            return False
        self.left -= 1
        if self.left > 0:
            return False
        self.here = not self.here
        self.left = self._draw()
        return self.here


class ChaseEscapeWorld(ChaseWorld):
    """Light, lair in the upper-right corner and a predator heard but never seen (L237, L338).

    Options of ``reset``: ``predator`` True/False keeps it always present/absent (for training
    Escape alone), ``light`` = (x, y, vx, vy).
    """

    SENSORS = (Sensor("light_position", 2, "eyes2"), Sensor("light_far", 1, "flag"),
               Sensor("lair_position", 2, "eyes2"), Sensor("lair_far", 1, "flag"),
               Sensor("predator_heard", 1, "flag"))

    def _place(self, options: dict[str, Any]) -> None:
        self.predator = _Predator(self.rng, PREDATOR_ABSENT_CYCLES, PREDATOR_PRESENT_CYCLES, options.pop("predator", None))
        super()._place(options)

    def _advance_objects(self) -> None:
        super()._advance_objects()
        self.predator.advance()

    def sensors(self) -> dict[str, int]:
        pose = self.body.pose
        return {"light_position": am.two_eye_code(am.bearing(pose, self.light.xy)), "light_far": _far(pose, self.light.xy),
                "lair_position": am.two_eye_code(am.bearing(pose, LAIR_XY)),
                "lair_far": _far(pose, LAIR_XY, LAIR_RADIUS_PX),
                "predator_heard": int(self.predator.here)}

    def geometry(self, pose: Pose | None = None) -> Geometry:
        return Geometry(agent=pose or self.body.pose, light=self.light.xy, lair=LAIR_XY, predator_heard=self.predator.here)


class ChaseFeedEscapeWorld(ChaseWorld):
    """Light, food seen within 45 px, and a predator that chases the mouse (L237, L240-L242).

    Four 90° eyes per object class, 12 bits. The predator appears at a random border point, runs
    at the mouse at top speed and vanishes after a random stay. Options: ``food`` = (x, y),
    ``predator`` True/False, ``predator_xy``.
    """

    SENSORS = (Sensor("light_eyes", 4, "eyes4"), Sensor("food_eyes", 4, "eyes4"), Sensor("predator_eyes", 4, "eyes4"))

    def _place(self, options: dict[str, Any]) -> None:
        food = options.pop("food", None)
        self.food = tuple(map(float, food)) if food is not None else (
            float(self.rng.uniform(60, am.ARENA_WIDTH_PX - 60)), float(self.rng.uniform(60, am.ARENA_HEIGHT_PX - 60)))
        self.schedule = _Predator(self.rng, PREDATOR_ABSENT_CYCLES, PREDATOR_PRESENT_CYCLES, options.pop("predator", None))
        xy = options.pop("predator_xy", None)
        self.predator_xy = tuple(map(float, xy)) if xy is not None else self._border_point()
        super()._place(options)

    def _border_point(self) -> tuple[float, float]:
        t = float(self.rng.uniform(0, 2 * (am.ARENA_WIDTH_PX + am.ARENA_HEIGHT_PX)))
        w, h = am.ARENA_WIDTH_PX, am.ARENA_HEIGHT_PX
        if t < w:
            return (t, 0.0)
        if t < w + h:
            return (w, t - w)
        if t < 2 * w + h:
            return (t - w - h, h)
        return (0.0, t - 2 * w - h)

    def _advance_objects(self) -> None:
        super()._advance_objects()
        if self.schedule.advance():
            self.predator_xy = self._border_point()
        elif self.schedule.here:
            px, py = self.predator_xy
            gap = am.distance(self.body.pose.xy, self.predator_xy)
            if gap > 0:
                step = min(am.MAX_SPEED_PX, gap)
                self.predator_xy = (px + step * (self.body.pose.x_px - px) / gap, py + step * (self.body.pose.y_px - py) / gap)

    def hungry(self, pose: Pose | None = None) -> bool:
        return am.distance((pose or self.body.pose).xy, self.food) < FOOD_RANGE_PX

    def sensors(self) -> dict[str, int]:
        pose = self.body.pose
        return {"light_eyes": am.four_eye_code(am.bearing(pose, self.light.xy)),
                "food_eyes": am.four_eye_code(am.bearing(pose, self.food)) if self.hungry() else 0,
                "predator_eyes": am.four_eye_code(am.bearing(pose, self.predator_xy)) if self.schedule.here else 0}

    def geometry(self, pose: Pose | None = None) -> Geometry:
        return Geometry(agent=pose or self.body.pose, light=self.light.xy, food=self.food,
                        predator=self.predator_xy if self.schedule.here else None, predator_heard=self.schedule.here)


HIDING_WALL: am.Segment = ((320.0, 160.0), (320.0, 320.0))
"""Find Hidden's fixed wall (L237; size and place not given): 160 px, upright, mid-arena."""
REACHED_PX = 15.0
SONAR_RANGE_PX = 150.0
"""The on/off sonar senses a distal obstacle within this range (1.5 m on AutonoMouse IV, L542)."""
FIND_HIDDEN_WHEELS = {0b00: (0, 0), 0b01: (2, 2), 0b10: (1, 2), 0b11: (2, 1)}
"""L264: still, straight ahead, ahead turning left, ahead turning right (speeds as L773)."""


class FindHiddenWorld(ChaseWorld):
    """A still light and a wall that can hide it (L237, L440); sonar and two side bumpers.

    The light hides behind the wall (a random point in the wall's shadow) each time the mouse
    reaches it. The motor code is 2 bits (L264). Option: ``light`` = (x, y).
    """

    SENSORS = (Sensor("light_position", 2, "eyes2"), Sensor("sonar", 1, "flag"),
               Sensor("bump_left", 1, "flag"), Sensor("bump_right", 1, "flag"))
    motor_bits = 2
    MOTIONS = {Motion.FORWARD: 0b01, Motion.LEFT: 0b10, Motion.RIGHT: 0b11, Motion.STOP: 0b00}
    OBSTACLES = am.ARENA_WALLS + (HIDING_WALL,)

    @staticmethod
    def _wheels(command: int | None) -> tuple[int, int]:
        if command is None:
            return (0, 0)
        if command not in FIND_HIDDEN_WHEELS:
            raise ValueError(f"Find Hidden motor command {command!r} must be a 2-bit integer")
        return FIND_HIDDEN_WHEELS[command]

    def _place(self, options: dict[str, Any]) -> None:
        light = options.pop("light", None)
        if light is not None:
            options["light"] = (*map(float, light), 0.0, 0.0)
        super()._place(options)
        if light is None:
            self._hide_light()

    def _hide_light(self) -> None:
        """Put the still light at a random point the wall hides from the mouse."""
        for _ in range(1000):
            xy = (float(self.rng.uniform(10, am.ARENA_WIDTH_PX - 10)), float(self.rng.uniform(10, am.ARENA_HEIGHT_PX - 10)))
            if am.segments_cross(self.body.pose.xy, xy, HIDING_WALL):
                break
        self.light = MovingObject(*xy, 0.0, 0.0)

    def _advance_objects(self) -> None:
        if am.distance(self.body.pose.xy, self.light.xy) <= REACHED_PX:
            self._hide_light()

    def light_visible(self, pose: Pose | None = None) -> bool:
        return not am.segments_cross((pose or self.body.pose).xy, self.light.xy, HIDING_WALL)

    def sensors(self) -> dict[str, int]:
        pose = self.body.pose
        left, right = am.bumpers(pose, self.OBSTACLES)
        return {"light_position": am.two_eye_code(am.bearing(pose, self.light.xy)) if self.light_visible() else am.NOT_SEEN,
                "sonar": int(am.sonar_px(pose, self.OBSTACLES) <= SONAR_RANGE_PX),
                "bump_left": int(left), "bump_right": int(right)}

    def geometry(self, pose: Pose | None = None) -> Geometry:
        pose = pose or self.body.pose
        return Geometry(agent=pose, light=self.light.xy, light_visible=self.light_visible(pose),
                        sonar_px=am.sonar_px(pose, self.OBSTACLES), bumpers=am.bumpers(pose, self.OBSTACLES))


SONAR_FULL_SCALE_PX = 400.0
"""The Search world's sonar reads 0..255 over 0..400 px (the trainer's 4 classes are 100 px each)."""


def sonar_reading(distance_px: float) -> int:
    """The 256-level sonar reading the trainer uses (L449): grows with distance, saturates at 255."""
    return int(min(255, distance_px * 256.0 / SONAR_FULL_SCALE_PX))


class SearchWorld(AutonoMouseWorld):
    """The sonar-granularity task (L443-L454): an empty arena and a sonar quantised to ``granularity`` levels.

    Args:
        granularity: Levels the agent's sonar reading is quantised to: 2, 4, ..., 256 (1-8 bits).
    """

    def __init__(self, *, granularity: int = 4) -> None:
        if granularity not in (2, 4, 8, 16, 32, 64, 128, 256):
            raise ValueError(f"SearchWorld: granularity={granularity!r} must be a power of two from 2 to 256")
        self.granularity = granularity
        self.SENSORS = (Sensor("sonar_level", granularity.bit_length() - 1, "level"),)
        super().__init__()

    def sonar_px(self, pose: Pose | None = None) -> float:
        return am.sonar_px(pose or self.body.pose, am.ARENA_WALLS)

    def sensors(self) -> dict[str, int]:
        return {"sonar_level": sonar_reading(self.sonar_px()) * self.granularity // 256}

    def geometry(self, pose: Pose | None = None) -> Geometry:
        return Geometry(agent=pose or self.body.pose, sonar_px=self.sonar_px(pose))


def register_worlds() -> None:
    """Entry point of the ``hfa.worlds`` group: the AutonoMouse worlds (Ch. 4-5, and Ch. 6's forgetful
    ones), for teaching by demonstration too."""
    from hfa.registry import Param, register

    for name, cls in (("Chase", ChaseWorld), ("ChaseEscape", ChaseEscapeWorld), ("ChaseFeedEscape", ChaseFeedEscapeWorld),
                      ("FindHidden", FindHiddenWorld)):
        register(f"shaping/{name}-v0", f"shaping.worlds:{cls.__name__}", doc=(cls.__doc__ or "").strip().splitlines()[0])
    register("shaping/Search-v0", "shaping.worlds:SearchWorld", doc=SearchWorld.__doc__.strip().splitlines()[0], params=(
        Param("granularity", "int", 4, choices=(2, 4, 8, 16, 32, 64, 128, 256), doc="levels of the sonar reading"),))
    from shaping import forgetful  # imported here: it builds on this module

    for name, cls, doc in (("Forgetful", "ForgetfulWorld", "The 2-D forgetful environment of Figure 6.1 (Ch. 6): reach A, then B, ..."),
                           ("Rail", "RailWorld", "The 1-D counterpart of Figure 6.1 (Fig. 6.6): a rail from A to B")):
        register(f"shaping/{name}-v0", f"shaping.forgetful:{cls}", doc=doc, params=forgetful.PARAMS)
