"""The PRIVILEGED ground-truth ball-servo controller reaches the ball from every pose the studies use."""

import math

import pytest

from hfa.world import Motion
from humanoid.oracle import BallServoOracle, bearing_to_ball_rad
from teleop import worlds
from teleop.evaluation import run_episode
from teleop.studies.novices import STUDY_STARTS, TEST_STARTS

POSES = [*STUDY_STARTS, *TEST_STARTS[3:], [0.0, -0.8, 0.4]]


def test_it_is_marked_privileged_and_turns_toward_the_ball_with_hysteresis():
    oracle = BallServoOracle()
    assert oracle.privileged is True
    assert oracle.choose(math.radians(30)) == Motion.LEFT and oracle.choose(math.radians(-30)) == Motion.RIGHT
    oracle.motion = Motion.FORWARD
    assert oracle.choose(math.radians(8)) == Motion.FORWARD  # walking: turn only beyond 12 degrees
    oracle.motion = Motion.LEFT
    assert oracle.choose(math.radians(8)) == Motion.LEFT  # turning: walk only within 4 degrees
    with pytest.raises(ValueError, match="aim_within_rad"):
        BallServoOracle(turn_beyond_rad=0.1, aim_within_rad=0.2)


@pytest.mark.humanoid
def test_it_reaches_the_ball_from_every_pose():
    world = worlds.make_world({"kind": "humanoid", "params": {}})
    try:
        for start in POSES:
            worlds.reset(world, seed=0, start=start)
            assert abs(bearing_to_ball_rad(world)) <= math.pi
            result = run_episode(BallServoOracle(), world, time_limit_s=60.0)
            assert result["success"] and not result["fell"], (start, result)
            assert result["time_s"] < 40.0, (start, result)
    finally:
        world.close()
