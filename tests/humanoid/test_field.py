import math

import pybullet as p
import pytest

from humanoid.field import SUCCESS_RADIUS_M, START_POSES, build_field, start_pose


def _relative_bearing(pose):
    x, y, yaw = pose
    rel = math.atan2(-y, -x) - yaw
    return math.atan2(math.sin(rel), math.cos(rel))


def test_start_poses_are_140cm_from_the_ball_with_different_views():
    for pose in START_POSES.values():
        assert math.hypot(pose[0], pose[1]) == pytest.approx(1.40, abs=0.01)
    bearings = {k: _relative_bearing(v) for k, v in START_POSES.items()}
    assert 0.2 < bearings[1] < math.pi / 4  # in view, left of centre
    assert abs(bearings[2]) > 0.8 * math.pi  # facing away
    assert -math.pi / 4 < bearings[3] < -0.4  # in view, right of centre


def test_start_pose_parses_numbers_tuples_and_strings():
    assert start_pose(2) == START_POSES[2]
    assert start_pose("3") == START_POSES[3]
    assert start_pose("0.5,-1,0.25") == (0.5, -1.0, 0.25)
    assert start_pose((1, 2, 3)) == (1.0, 2.0, 3.0)


@pytest.mark.parametrize("bad", [0, 4, True, "a,b,c", "1,2", (1, 2), (0, 0, float("nan")), (9.0, 0.0, 0.0), None])
def test_start_pose_rejects_bad_input(bad):
    with pytest.raises(ValueError, match="start"):
        start_pose(bad)


def test_success_test_uses_the_horizontal_distance_to_the_ball():
    c = p.connect(p.DIRECT)
    try:
        field = build_field(c, ball_height_m=0.37)
        assert field.ball_position_m == (0.0, 0.0, 0.37)
        pos, _ = p.getBasePositionAndOrientation(field.ball_id, physicsClientId=c)
        assert pos == pytest.approx((0.0, 0.0, 0.37))
        assert field.reached(0.0, SUCCESS_RADIUS_M - 0.01)
        assert field.reached(-0.1, 0.1)
        assert not field.reached(SUCCESS_RADIUS_M + 0.01, 0.0)
        assert field.ball_distance_m(0.3, 0.4) == pytest.approx(0.5)
    finally:
        p.disconnect(c)


@pytest.mark.parametrize("bad", [0.05, 3.0, "0.36", None])
def test_build_field_rejects_a_bad_ball_height(bad):
    c = p.connect(p.DIRECT)
    try:
        with pytest.raises(ValueError, match="ball_height_m"):
            build_field(c, ball_height_m=bad)
    finally:
        p.disconnect(c)
