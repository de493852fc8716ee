"""The Chase task of *Robot Shaping* §4.2 reduced to what one classifier system needs, for speed.

It has the dynamics and eyes of :class:`shaping.worlds.ChaseWorld` (both from
:mod:`shaping.autonomouse`) and the rule of :class:`shaping.trainers.ChaseTrainer`, with a start
drawn its own way (the mouse anywhere in the arena) and without the feature, geometry and move
objects the architectures and the ``hfa`` world interface use: a cycle costs 3.6 µs here against
15 µs there, and Table 4.2, the ICS experiments and ``hfa bench shaping`` run hundreds of
thousands of cycles through one LCS.

One cycle is sense -> act -> judge the move against the light where it is when the mouse moves
(the "intention", L474) -> the light moves.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shaping import autonomouse as am
from shaping.errors import ParameterError
from shaping.messages import ENVIRONMENT_TAG, encode_message
from shaping.trainers import not_farther


class ChaseTask:
    """The mouse and a light bouncing at the mouse's top speed in the 640 x 480 arena (L237, L264).

    Args:
        message_length: Length k of the sensor message built by :meth:`sense` (tag + 2 light bits,
            right-padded with 0).
        random_state: Seed of the start positions, the mouse's heading and the light's direction.

    Attributes:
        pose: The mouse (:class:`shaping.autonomouse.Pose`).
        light: The light (:class:`shaping.autonomouse.MovingObject`).
    """

    def __init__(self, *, message_length: int = 6, random_state: int | np.random.Generator | None = None) -> None:
        if not isinstance(message_length, int) or isinstance(message_length, bool) or message_length < 4:
            raise ParameterError(f"ChaseTask: message_length={message_length!r} must be an int >= 4")
        self.message_length = message_length
        self.random_state = random_state
        self._messages = [encode_message(ENVIRONMENT_TAG, code, payload_length=2, message_length=message_length)
                          for code in range(4)]
        self.reset()

    def reset(self, *, seed: int | None = None) -> int:
        """Random mouse pose and light position/direction; returns the first sensor message."""
        rng = np.random.default_rng(self.random_state if seed is None else seed)
        x, y = float(rng.uniform(0, am.ARENA_WIDTH_PX)), float(rng.uniform(0, am.ARENA_HEIGHT_PX))
        self.pose = am.Pose(x, y, float(rng.uniform(-math.pi, math.pi)))
        x, y = float(rng.uniform(0, am.ARENA_WIDTH_PX)), float(rng.uniform(0, am.ARENA_HEIGHT_PX))
        direction = float(rng.uniform(-math.pi, math.pi))
        self.light = am.MovingObject(x, y, am.MAX_SPEED_PX * math.cos(direction), am.MAX_SPEED_PX * math.sin(direction))
        self.n_cycles = 0
        return self.sense()

    def light_distance_px(self) -> float:
        """Distance from the mouse to the light."""
        return am.distance(self.pose.xy, self.light.xy)

    def sense(self) -> int:
        """The tagged sensor message ``00 | light(2) | padding`` (Table 4.1: 2 bits for Chase)."""
        return self._messages[am.two_eye_code(am.bearing(self.pose, self.light.xy))]

    def move(self, command: int | None) -> None:
        """Drive the wheels by a 4-bit motor command (Fig. 4.2); None = stay."""
        if command is None:
            return
        if not 0 <= command < 16:
            raise ParameterError(f"ChaseTask.move: command={command!r} must be a 4-bit motor code")
        self.pose = am.move(self.pose, *am.wheel_steps(command))

    def tick(self) -> None:
        """Move the light one cycle along its line, bouncing off the walls (L338)."""
        self.light.advance()
        self.n_cycles += 1


@dataclass(frozen=True)
class RPChase:
    """RP-Chase (L363) on a :class:`ChaseTask`: reward a move that does not increase the distance
    to the light, else punish. Standing still is not a move and is punished.

    Args:
        reward: Reinforcement of a correct move (+10, L465).
        punishment: Reinforcement of a wrong move (-15, L465); 0 gives the "only rewards" trainer
            of Table 4.2.
    """

    reward: float = 10.0
    punishment: float = -15.0

    def judge(self, distance_before_px: float, distance_after_px: float, moved: bool) -> float:
        """The reinforcement of a move that changed the light distance from before to after."""
        return self.reward if not_farther(distance_before_px, distance_after_px, moved) else self.punishment

    def cycle(self, task: ChaseTask, command: int | None) -> float:
        """Execute ``command``, judge the move against the light held still, then let the light move."""
        before, xy = task.light_distance_px(), task.pose.xy
        task.move(command)
        reinforcement = self.judge(before, task.light_distance_px(), task.pose.xy != xy)
        task.tick()
        return reinforcement
