"""The lone-LCS Chase task: eyes, differential drive, the light, and RP-Chase."""

import math

import numpy as np
import pytest

from shaping import ParameterError, message_string
from shaping import autonomouse as am
from shaping.autonomouse import AHEAD, LEFT, NOT_SEEN, RIGHT, Pose
from shaping.chase import ChaseTask, RPChase
from shaping.trainers import ChaseTrainer
from shaping.worlds import ChaseWorld


@pytest.mark.parametrize("bearing_deg, code", [
    (0, AHEAD), (44, AHEAD), (-44, AHEAD), (46, LEFT), (134, LEFT), (-46, RIGHT), (-134, RIGHT),
    (136, NOT_SEEN), (180, NOT_SEEN), (-179, NOT_SEEN), (360, AHEAD),
])
def test_two_eyes_make_four_regions(bearing_deg, code):
    assert am.two_eye_code(math.radians(bearing_deg)) == code


def place(task, mouse, heading_deg, light):
    task.pose = Pose(*map(float, mouse), math.radians(heading_deg))
    task.light.x_px, task.light.y_px = map(float, light)


def test_sensor_message_is_tagged_and_padded():
    task = ChaseTask(random_state=0)
    place(task, (100, 100), 0, (200, 150))  # ~27 degrees to the left: ahead
    assert message_string(task.sense(), 6) == "001100"
    place(task, (100, 100), 0, (100, 200))  # 90 degrees to the left
    assert message_string(task.sense(), 6) == "001000"


@pytest.mark.parametrize("command, advance_px, turn_deg", [
    (0b1111, 6.0, 0.0), (0b0101, 0.0, 0.0), (0b0000, -3.0, 0.0),
    (0b1011, 4.5, 45.0), (0b1110, 4.5, -45.0), (0b0011, 1.5, 135.0), (0b0110, 1.5, 0.0 + 45.0),
])
def test_differential_drive(command, advance_px, turn_deg):
    task = ChaseTask(random_state=0)
    place(task, (300, 200), 0, (0, 0))
    task.move(command)
    assert math.degrees(task.pose.heading_rad) == pytest.approx(turn_deg)
    assert math.hypot(task.pose.x_px - 300, task.pose.y_px - 200) == pytest.approx(abs(advance_px))


def test_walls_stop_the_mouse_and_bounce_the_light():
    task = ChaseTask(random_state=0)
    place(task, (639, 240), 0, (638, 240))
    task.light.vx_px, task.light.vy_px = 6.0, 0.0
    task.move(0b1111)
    assert task.pose.x_px == 640.0
    task.tick()
    assert task.light.x_px == pytest.approx(636.0) and task.light.vx_px == -6.0


def test_light_moves_at_the_mouse_top_speed():
    task = ChaseTask(random_state=4)
    assert math.hypot(task.light.vx_px, task.light.vy_px) == pytest.approx(6.0)


def test_trainer_rewards_approach_and_punishes_retreat_and_standing_still():
    trainer = RPChase()
    task = ChaseTask(random_state=0)
    place(task, (100, 100), 0, (300, 100))
    assert trainer.cycle(task, 0b1111) == 10.0
    place(task, (100, 100), 0, (300, 100))
    assert trainer.cycle(task, 0b0000) == -15.0
    place(task, (100, 100), 0, (300, 100))
    assert trainer.cycle(task, 0b0101) == -15.0
    assert RPChase(punishment=0.0).judge(5.0, 6.0, True) == 0.0


def test_three_of_eight_directions_are_correct_for_a_distant_light():
    """Fig. 4.10: chasing accepts 3 of the 8 directions."""
    trainer = RPChase()
    correct = 0
    for k in range(8):
        task = ChaseTask(random_state=0)
        place(task, (320, 240), 45 * k, (320 + 1000, 240))
        correct += trainer.cycle(task, 0b1111) > 0
    assert correct == 3


def test_the_task_agrees_with_the_full_chase_world_and_trainer():
    """Same kinematics, eyes and verdicts as shaping.worlds.ChaseWorld judged by the intention."""
    rng = np.random.default_rng(3)
    task, trainer = ChaseTask(random_state=3), RPChase()
    world, program = ChaseWorld(), ChaseTrainer(judge="intention")
    world.reset(seed=0, options={"pose": (task.pose.x_px, task.pose.y_px, task.pose.heading_rad),
                                 "light": (task.light.x_px, task.light.y_px, task.light.vx_px, task.light.vy_px)})
    for command in rng.integers(0, 16, size=300).tolist():
        assert task.sense() & 0b1100 == world.sensors()["light_position"] << 2
        verdict = program.judge_move(world.execute(command)).correct
        assert (trainer.cycle(task, command) > 0) == verdict
        assert task.pose == world.body.pose and task.light.xy == world.light.xy


def test_task_seeds_and_validation():
    a, b = ChaseTask(random_state=7), ChaseTask(random_state=7)
    assert (a.pose, a.light) == (b.pose, b.light)
    with pytest.raises(ParameterError, match="message_length"):
        ChaseTask(message_length=3)
    with pytest.raises(ParameterError, match="command"):
        a.move(16)
    rng = np.random.default_rng(0)
    for _ in range(500):
        a.move(int(rng.integers(16)))
        a.tick()
        assert 0 <= a.pose.x_px <= 640 and 0 <= a.light.y_px <= 480
