"""The PRIVILEGED ground-truth ball-servo controller reaches the ball from every pose the studies use."""

import math

import pytest

from hfa.world import Motion
from humanoid.oracle import ArcServoOracle, BallServoOracle, bearing_to_ball_rad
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


def test_the_arc_oracle_walks_straight_arcs_or_turns_on_the_spot_by_the_bearing():
    oracle = ArcServoOracle()
    assert oracle.privileged is True and oracle.name == "arc_servo_oracle"
    assert [oracle.choose(math.radians(d)) for d in (3, 30, 90, -3, -30, -90)] == [
        Motion.FORWARD, Motion.FORWARD_LEFT, Motion.LEFT, Motion.FORWARD, Motion.FORWARD_RIGHT, Motion.RIGHT]
    with pytest.raises(ValueError, match="arc_within_rad"):
        ArcServoOracle(arc_within_rad=0.1, aim_within_rad=0.2)


@pytest.mark.humanoid
def test_both_reach_the_ball_from_every_pose_and_the_arcs_are_faster():
    world = worlds.make_world({"kind": "humanoid", "params": {}})
    total = {}
    try:
        for oracle in (BallServoOracle, ArcServoOracle):
            total[oracle] = 0.0
            for start in POSES:
                worlds.reset(world, seed=0, start=start)
                assert abs(bearing_to_ball_rad(world)) <= math.pi
                result = run_episode(oracle(), world, time_limit_s=60.0)
                assert result["success"] and not result["fell"], (oracle, start, result)
                assert result["time_s"] < 40.0, (oracle, start, result)
                total[oracle] += result["time_s"]
    finally:
        world.close()
    assert total[ArcServoOracle] < 0.95 * total[BallServoOracle], total  # 0.92 measured (docs/studies.md)
