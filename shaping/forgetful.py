"""The forgetful environments of Ch. 6: two objects A and B, a microphone, and transition signals.

:class:`ForgetfulWorld` is Figure 6.1: an empty plane with two static objects about 100 forward
steps apart (L608), an agent whose two eyes tell A from B (each seen in one of the three 90°
areas ahead, or not at all, L610, L616), and a one-bit microphone that hears the transition
signal. Touching an object leaves no trace: nothing outside the agent tells which object comes
next (L596, L608). :class:`RailWorld` is its 1-D counterpart (Fig. 6.6): the agent moves left or
right on a rail between A and B, so every move approaches exactly one of them.

The transition signal lasts one cycle and says *when* to change phase, never which phase is next
(L602, L611):

- ``transitions="external"``: produced at random, independently of what the agent does, on
  average once every ``1 / signal_rate`` cycles (one every 50, L631, L679);
- ``transitions="result"``: produced when the agent enters the signal area (the dashed circle of
  Fig. 6.1, radius ``SIGNAL_RADIUS_PX``) of the object the task needs next (``goal``), which then
  becomes the other one (L608, L668). The book leaves open what the wrong object's circle does
  (notes §2.8.3); here it is silent, so the signal keeps Table 6.1's trainer phase.

Both worlds are :class:`hfa.world.World`\\ s, like the Chase worlds: the features ``a_position``,
``b_position`` and ``microphone``, and the parameterised ``position(target)`` and
``near(target)`` over the targets ``"A"`` and ``"B"``, so an automaton can be taught the same task
by demonstration. The trainer's view is :class:`Scene`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

from hfa.behaviors.base import Behavior
from hfa.features import Feature, boolean, categorical
from hfa.registry import Param
from hfa.world import Motion, Shape
from shaping import autonomouse as am
from shaping.autonomouse import AutonoMouse, Pose
from shaping.worlds import SCENE_M_PER_PX, AutonoMouseWorld, Sensor

OBJECTS_XY = {"A": (170.0, 240.0), "B": (470.0, 240.0)}
"""A and B, 300 px = 100 forward steps apart (L608), mid-arena."""
SIGNAL_RADIUS_PX = 45.0
"""Radius of the signal areas around the objects (15 steps; the book gives none, notes §2.3)."""
SIGNAL_RATE = 1.0 / 50.0
"""External signals: chance per cycle (geometric intervals, mean 50 cycles, L679)."""
TRANSITIONS = ("external", "result")
PARAMS = (
    Param("transitions", "str", "external", choices=TRANSITIONS,
          doc="'external': signals at random; 'result': a signal on reaching the object the task needs next"),
    Param("signal_rate", "float", SIGNAL_RATE, 0.0001, 1.0, doc="external signals: chance per cycle"),
)
"""The parameters of shaping/Forgetful-v0 and shaping/Rail-v0 with their ranges, checked by the
registry and the constructor."""
_POSITION = tuple(am.POSITION_NAMES.values())


@dataclass(frozen=True)
class Scene:
    """What the trainer sees: the agent's exact pose and the objects (L442)."""

    agent: Pose
    objects: Mapping[str, tuple[float, float]]

    def distance(self, target: str) -> float:
        return am.distance(self.agent.xy, self.objects[target])


def other(target: str) -> str:
    """The other object (phase): A <-> B."""
    return "B" if target == "A" else "A"


class ForgetfulWorld(AutonoMouseWorld):
    """The 2-D forgetful environment of Figure 6.1.

    Args:
        transitions: ``"external"`` or ``"result"`` (module docstring).
        signal_rate: Chance per cycle of an external signal, in [0.0001, 1].

    Attributes:
        signal: Whether the transition signal sounded during the last tick (what the microphone
            hears now).
        goal: The object the result-based task needs next (``"A"`` at reset).
    """

    SENSORS = (Sensor("a_position", 2, "eyes2"), Sensor("b_position", 2, "eyes2"), Sensor("microphone", 1, "flag"))

    def __init__(self, *, transitions: str = "external", signal_rate: float = SIGNAL_RATE) -> None:
        given = {"transitions": transitions, "signal_rate": signal_rate}
        for param in PARAMS:  # the ranges the registry declares, so a world built directly is held to them too
            given[param.name] = param.check(given[param.name])
        self.transitions = transitions
        self.signal_rate = given["signal_rate"]
        super().__init__()

    # ------------------------------------------------------------------ hfa world interface

    @property
    def features(self) -> tuple[Feature, ...]:
        return (*super().features, categorical("position", _POSITION, parameters=("target",)),
                boolean("near", parameters=("target",)))

    @property
    def targets(self) -> tuple[str, ...]:
        return tuple(OBJECTS_XY)

    def measure(self, name: str, bindings: Mapping[str, str]) -> Any:
        """``position(target)``: where the eyes see the object; ``near(target)``: inside its signal area."""
        target = bindings.get("target")
        if name not in ("position", "near") or target not in OBJECTS_XY:
            raise KeyError(f"{type(self).__name__} measures position(target) and near(target) for targets "
                           f"{list(OBJECTS_XY)}, not {name}({dict(bindings)})")
        if name == "near":
            return self.near(target)
        return am.POSITION_NAMES[self.eye_code(target)]

    # ------------------------------------------------------------------ dynamics

    def _place(self, options: dict[str, Any]) -> None:
        self.signal = False
        self.goal = "A"
        self.n_signals = 0
        super()._place(options)

    def _advance_objects(self) -> None:
        """The objects stay put; only the transition signal happens (after the agent moved)."""
        if self.transitions == "external":  # one cycle long, so never two cycles running: each has its rising edge
            self.signal = bool(self.rng.random() < self.signal_rate) and not self.signal
        else:
            self.signal = self.near(self.goal) and not self._was_near_goal
            if self.signal:
                self.goal = other(self.goal)
        self.n_signals += self.signal

    def tick(self) -> None:
        self._was_near_goal = self.near(self.goal)
        super().tick()

    def set_goal(self, target: str) -> None:
        """Restart the result-based task at ``target`` (a new session starts in phase α, L631)."""
        if target not in OBJECTS_XY:
            raise ValueError(f"{type(self).__name__}.set_goal: target={target!r} must be one of {list(OBJECTS_XY)}")
        self.goal = target

    def near(self, target: str, pose: Pose | None = None) -> bool:
        """Whether the agent is inside ``target``'s signal area."""
        return am.distance((pose or self.body.pose).xy, OBJECTS_XY[target]) < SIGNAL_RADIUS_PX

    def eye_code(self, target: str) -> int:
        return am.two_eye_code(am.bearing(self.body.pose, OBJECTS_XY[target]))

    def sensors(self) -> dict[str, int]:
        return {"a_position": self.eye_code("A"), "b_position": self.eye_code("B"), "microphone": int(self.signal)}

    def geometry(self, pose: Pose | None = None) -> Scene:
        return Scene(pose or self.body.pose, OBJECTS_XY)

    def scene(self) -> tuple[Shape, ...]:
        """The arena, the mouse, A (orange) and B (green) with their signal areas (for people only)."""
        k, shapes = SCENE_M_PER_PX, self._arena_scene()
        for name, (x, y), rgba in (("A", OBJECTS_XY["A"], (0.95, 0.55, 0.1, 1.0)), ("B", OBJECTS_XY["B"], (0.2, 0.7, 0.3, 1.0))):
            shapes += [Shape(f"signal area {name}", "cylinder", (SIGNAL_RADIUS_PX * k, 0.004), (x * k, y * k, 0.003), rgba=(*rgba[:3], 0.3)),
                       Shape(name, "sphere", (0.08,), (x * k, y * k, 0.08), rgba=rgba)]
        return tuple(shapes)


class BackUp(Behavior):
    """Both wheels one step back (motor code 0000, Fig. 4.2): an atomic behaviour of AutonoMouse
    bodies, which the toolkit's four locomotion commands lack. An object behind is approached at
    once by backing up, as the LCS's approach rules learn to (L610). Not registered with
    :func:`hfa.behaviors.atomic.register_atomic`: it needs an AutonoMouse body (``drive``), and
    the registry's behaviours work on any body."""

    name = "back_up"

    def on_start(self, world: ForgetfulWorld) -> None:
        world.body.drive(am.BACKWARD)

    def on_pulse(self, world: ForgetfulWorld) -> None:
        world.body.drive(am.BACKWARD)

    def on_stop(self, world: ForgetfulWorld) -> None:
        world.body.locomote(Motion.STOP)


class RailMouse(AutonoMouse):
    """The AutonoMouse on the rail of Fig. 6.6: it always faces B and moves by its wheels' mean
    travel; the rail ends at A and B. ``moved`` is the commanded move (the ideal kinematics the
    trainer judges, L474), ``advance`` stops at the ends."""

    def moved(self, pose: Pose | None = None) -> Pose:
        pose = self.pose if pose is None else pose
        left, right = self.wheels(self.command)
        return Pose(pose.x_px + (left + right) / 2.0 * am.STEP_PX, pose.y_px, 0.0)

    def advance(self) -> None:
        x = min(max(self.moved().x_px, OBJECTS_XY["A"][0]), OBJECTS_XY["B"][0])
        self.pose = Pose(x, self.pose.y_px, 0.0)


class RailWorld(ForgetfulWorld):
    """The 1-D counterpart of Figure 6.1 (Fig. 6.6): the same sensors, signals and motor code on a
    rail from A to B. The agent faces B, so B is seen ahead and A behind (not seen) except at A;
    a move toward one object is a move away from the other, so no move is ambiguous as a curved
    approach is in 2-D (Fig. 6.4, L695); inside a signal area, where the object counts as reached,
    a move toward the other object is seen as either phase, in both worlds."""

    def __init__(self, *, transitions: str = "external", signal_rate: float = SIGNAL_RATE) -> None:
        super().__init__(transitions=transitions, signal_rate=signal_rate)
        self.body = RailMouse(self.body.pose, wheels=self._wheels, motions=self.MOTIONS)
        self.reset(seed=0)

    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None) -> None:
        """A seeded start at a random point of the rail; ``options["start"] = (x, y, heading)`` (or
        ``"pose"``, the older name) is projected onto the rail."""
        options = dict(options or {})
        pose = options.pop("start", options.pop("pose", None))
        super().reset(seed=seed, options=options)
        if pose is not None:
            x = float(pose[0])
        else:
            x = float(self.rng.uniform(OBJECTS_XY["A"][0], OBJECTS_XY["B"][0]))
        self.body.pose = Pose(min(max(x, OBJECTS_XY["A"][0]), OBJECTS_XY["B"][0]), OBJECTS_XY["A"][1], 0.0)

    def stands_still(self, command: int | None) -> bool:
        left, right = self._wheels(command)
        return left + right == 0
