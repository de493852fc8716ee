"""The simulated AutonoMouse in the Chase environment of *Robot Shaping* Ch. 4 (§4.2), and its trainer.

A 640 x 480 pixel arena holds the mouse and a light that moves along a straight line at the
mouse's top speed (2 steps of 3 px per cycle) and bounces off the walls, from a random start
(L237, L264, L338). The mouse has two eyes of 180 degrees overlapping by 90 degrees ahead, which cut
its surroundings into four regions coded on two bits: ``00`` not seen (behind), ``01`` right,
``10`` left, ``11`` ahead (L240-L242, L362). Its motor message drives two wheels with two bits
each: ``00`` one step back, ``01`` still, ``10`` one step forward, ``11`` two steps forward
(Fig. 4.2). The wheel geometry is not in the book: a wheel base of 12/pi px makes a one-wheel step
turn the mouse by 45 degrees, so headings fall on the book's eight directions (notes §4.1).

The trainer RP-Chase rewards a move that does not increase the distance to the light and punishes
one that does (L363). One cycle is sense -> act -> judge the move against the light's position ->
the light moves.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shaping.errors import ParameterError
from shaping.messages import ENVIRONMENT_TAG, encode_message

MOTOR_STEPS = (-1, 0, 1, 2)
"""Steps per cycle of a wheel for its two-bit code 00, 01, 10, 11 (Fig. 4.2)."""

NOT_SEEN, RIGHT, LEFT, AHEAD = 0b00, 0b01, 0b10, 0b11
"""The two-bit codes of where an eye pair sees an object."""


def light_region(bearing_rad: float) -> int:
    """The two-eye code of an object at ``bearing_rad`` from the heading (positive = to the left).

    Each eye covers 180 degrees and they overlap by 90 degrees ahead, so the regions are: ahead
    (|bearing| <= 45 deg, both eyes), left (45..135 deg), right (-135..-45 deg), behind (neither).
    """
    b = math.remainder(bearing_rad, math.tau)
    if abs(b) <= math.pi / 4:
        return AHEAD
    if abs(b) > 3 * math.pi / 4:
        return NOT_SEEN
    return LEFT if b > 0 else RIGHT


@dataclass
class ChaseWorld:
    """The Chase environment: the mouse, a bouncing light, eyes and two-wheel motors.

    Args:
        width_px: Arena width (640, L237).
        height_px: Arena height (480).
        step_px: Length of one wheel step (3 px, L237).
        light_speed_steps: Light speed in steps per cycle, equal to the mouse's top speed (2, L264).
        wheel_base_px: Distance between the wheels; 12/pi px turns a one-wheel step by 45 degrees.
        message_length: Length k of the sensor message built by :meth:`sense` (tag + 2 light bits,
            right-padded with 0).
        random_state: Seed of the start positions, the mouse's heading and the light's direction.
    """

    width_px: float = 640.0
    height_px: float = 480.0
    step_px: float = 3.0
    light_speed_steps: float = 2.0
    wheel_base_px: float = 12.0 / math.pi
    message_length: int = 6
    random_state: int | np.random.Generator | None = None

    def __post_init__(self) -> None:
        for name in ("width_px", "height_px", "step_px", "wheel_base_px"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and value > 0 and math.isfinite(value)):
                raise ParameterError(f"ChaseWorld: {name}={value!r} must be a positive number")
        if not (isinstance(self.light_speed_steps, (int, float)) and self.light_speed_steps >= 0):
            raise ParameterError(f"ChaseWorld: light_speed_steps={self.light_speed_steps!r} must be >= 0")
        if not isinstance(self.message_length, int) or self.message_length < 4:
            raise ParameterError(f"ChaseWorld: message_length={self.message_length!r} must be an int >= 4")
        self._messages = [encode_message(ENVIRONMENT_TAG, code, payload_length=2, message_length=self.message_length)
                          for code in range(4)]
        self.reset()

    def reset(self, *, seed: int | None = None) -> int:
        """Random mouse pose and light position/direction; returns the first sensor message."""
        rng = np.random.default_rng(self.random_state if seed is None else seed)
        self.mouse_x_px, self.mouse_y_px = float(rng.uniform(0, self.width_px)), float(rng.uniform(0, self.height_px))
        self.heading_rad = float(rng.uniform(-math.pi, math.pi))
        self.light_x_px, self.light_y_px = float(rng.uniform(0, self.width_px)), float(rng.uniform(0, self.height_px))
        direction = float(rng.uniform(-math.pi, math.pi))
        speed = self.light_speed_steps * self.step_px
        self.light_vx_px, self.light_vy_px = speed * math.cos(direction), speed * math.sin(direction)
        self.n_cycles = 0
        return self.sense()

    def light_distance_px(self) -> float:
        """Distance from the mouse to the light."""
        return math.hypot(self.light_x_px - self.mouse_x_px, self.light_y_px - self.mouse_y_px)

    def light_code(self) -> int:
        """Where the eyes see the light: NOT_SEEN, RIGHT, LEFT or AHEAD."""
        bearing = math.atan2(self.light_y_px - self.mouse_y_px, self.light_x_px - self.mouse_x_px) - self.heading_rad
        return light_region(bearing)

    def sense(self) -> int:
        """The tagged sensor message ``00 | light(2) | padding`` (Table 4.1: 2 bits for Chase)."""
        return self._messages[self.light_code()]

    def move(self, command: int | None) -> None:
        """Drive the wheels by a 4-bit motor command (left wheel's two bits first); None = stay.

        Differential drive: the heading turns by (right - left) * step / wheel base and the mouse
        advances by the mean wheel travel along the mid-turn heading; walls stop it.
        """
        if command is None:
            return
        if not 0 <= command < 16:
            raise ParameterError(f"ChaseWorld.move: command={command!r} must be a 4-bit motor code")
        left, right = MOTOR_STEPS[command >> 2], MOTOR_STEPS[command & 0b11]
        turn = (right - left) * self.step_px / self.wheel_base_px
        heading = self.heading_rad + turn / 2
        advance = (left + right) * self.step_px / 2
        self.mouse_x_px = min(max(self.mouse_x_px + advance * math.cos(heading), 0.0), self.width_px)
        self.mouse_y_px = min(max(self.mouse_y_px + advance * math.sin(heading), 0.0), self.height_px)
        self.heading_rad = math.remainder(self.heading_rad + turn, math.tau)

    def tick(self) -> None:
        """Move the light one cycle along its line, bouncing off the walls (L338)."""
        x, y = self.light_x_px + self.light_vx_px, self.light_y_px + self.light_vy_px
        if not 0.0 <= x <= self.width_px:
            self.light_vx_px = -self.light_vx_px
            x = -x if x < 0 else 2 * self.width_px - x
        if not 0.0 <= y <= self.height_px:
            self.light_vy_px = -self.light_vy_px
            y = -y if y < 0 else 2 * self.height_px - y
        self.light_x_px, self.light_y_px = x, y
        self.n_cycles += 1


@dataclass(frozen=True)
class ChaseTrainer:
    """RP-Chase (L363): reward a move that does not increase the distance to the light, else punish.

    The move is judged against the light where it is when the mouse moves (the light moves
    afterwards), so a move is correct iff it heads less than 90 degrees away from the light: 3 of
    the 8 directions, as in Fig. 4.10 (L390). Standing still is not a move and is punished;
    judging over the whole cycle instead (light motion included) caps even a perfect chaser near
    0.3, far from the book's 0.9 (see docs/shaping.md).

    Args:
        reward: Reinforcement of a correct move (+10, L465).
        punishment: Reinforcement of a wrong move (-15, L465); 0 gives the "only rewards" trainer
            of Table 4.2.
    """

    reward: float = 10.0
    punishment: float = -15.0

    def judge(self, distance_before_px: float, distance_after_px: float, moved: bool) -> float:
        """The reinforcement of a move that changed the light distance from before to after."""
        return self.reward if moved and distance_after_px <= distance_before_px else self.punishment

    def cycle(self, world: ChaseWorld, command: int | None) -> float:
        """Execute ``command`` in ``world``, judge the move, then let the light move."""
        before = world.light_distance_px()
        x, y = world.mouse_x_px, world.mouse_y_px
        world.move(command)
        moved = world.mouse_x_px != x or world.mouse_y_px != y
        reinforcement = self.judge(before, world.light_distance_px(), moved)
        world.tick()
        return reinforcement
