"""The Chase world's geometry and the RP-Chase trainer."""

import math

import numpy as np
import pytest

from shaping import ParameterError, message_string
from shaping.chase import AHEAD, LEFT, NOT_SEEN, RIGHT, ChaseTrainer, ChaseWorld, light_region


@pytest.mark.parametrize("bearing_deg, code", [
    (0, AHEAD), (44, AHEAD), (-44, AHEAD), (46, LEFT), (134, LEFT), (-46, RIGHT), (-134, RIGHT),
    (136, NOT_SEEN), (180, NOT_SEEN), (-179, NOT_SEEN), (360, AHEAD),
])
def test_two_eyes_make_four_regions(bearing_deg, code):
    assert light_region(math.radians(bearing_deg)) == code


def place(world, mouse, heading_deg, light):
    world.mouse_x_px, world.mouse_y_px = mouse
    world.heading_rad = math.radians(heading_deg)
    world.light_x_px, world.light_y_px = light


def test_sensor_message_is_tagged_and_padded():
    world = ChaseWorld(random_state=0)
    place(world, (100, 100), 0, (200, 150))  # ~27 degrees to the left: ahead
    assert message_string(world.sense(), 6) == "001100"
    place(world, (100, 100), 0, (100, 200))  # 90 degrees to the left
    assert message_string(world.sense(), 6) == "001000"


@pytest.mark.parametrize("command, advance_px, turn_deg", [
    (0b1111, 6.0, 0.0), (0b0101, 0.0, 0.0), (0b0000, -3.0, 0.0),
    (0b1011, 4.5, 45.0), (0b1110, 4.5, -45.0), (0b0011, 1.5, 135.0), (0b0110, 1.5, 0.0 + 45.0),
])
def test_differential_drive(command, advance_px, turn_deg):
    world = ChaseWorld(random_state=0)
    place(world, (300, 200), 0, (0, 0))
    world.move(command)
    assert math.degrees(world.heading_rad) == pytest.approx(turn_deg)
    assert math.hypot(world.mouse_x_px - 300, world.mouse_y_px - 200) == pytest.approx(abs(advance_px))


def test_walls_stop_the_mouse_and_bounce_the_light():
    world = ChaseWorld(random_state=0)
    place(world, (639, 240), 0, (638, 240))
    world.light_vx_px, world.light_vy_px = 6.0, 0.0
    world.move(0b1111)
    assert world.mouse_x_px == 640.0
    world.tick()
    assert world.light_x_px == pytest.approx(636.0) and world.light_vx_px == -6.0


def test_light_moves_at_the_mouse_top_speed():
    world = ChaseWorld(random_state=4)
    assert math.hypot(world.light_vx_px, world.light_vy_px) == pytest.approx(6.0)


def test_trainer_rewards_approach_and_punishes_retreat_and_standing_still():
    trainer = ChaseTrainer()
    world = ChaseWorld(random_state=0)
    place(world, (100, 100), 0, (300, 100))
    assert trainer.cycle(world, 0b1111) == 10.0
    place(world, (100, 100), 0, (300, 100))
    assert trainer.cycle(world, 0b0000) == -15.0
    place(world, (100, 100), 0, (300, 100))
    assert trainer.cycle(world, 0b0101) == -15.0
    assert ChaseTrainer(punishment=0.0).judge(5.0, 6.0, True) == 0.0


def test_three_of_eight_directions_are_correct_for_a_distant_light():
    """Fig. 4.10: chasing accepts 3 of the 8 directions."""
    trainer = ChaseTrainer()
    correct = 0
    for k in range(8):
        world = ChaseWorld(random_state=0)
        place(world, (320, 240), 45 * k, (320 + 1000, 240))
        world.width_px = 5000.0
        correct += trainer.cycle(world, 0b1111) > 0
    assert correct == 3


def test_world_seeds_and_validation():
    a, b = ChaseWorld(random_state=7), ChaseWorld(random_state=7)
    assert (a.mouse_x_px, a.light_vx_px) == (b.mouse_x_px, b.light_vx_px)
    with pytest.raises(ParameterError, match="step_px"):
        ChaseWorld(step_px=0)
    with pytest.raises(ParameterError, match="command"):
        a.move(16)
    rng = np.random.default_rng(0)
    for _ in range(500):
        a.move(int(rng.integers(16)))
        a.tick()
        assert 0 <= a.mouse_x_px <= 640 and 0 <= a.light_y_px <= 480
