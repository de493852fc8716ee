"""The toy ball-servoing world and the scripted forwardL/forwardR demonstrator."""

import math

import pytest

from hfa.behaviors import make_atomic
from hfa.demonstrators import ForwardLRDemonstrator
from hfa.features import check_vector
from hfa.testing import check_behaviour
from hfa.toy import NOT_VISIBLE_X, ToyWorld
from hfa.world import Motion


def test_the_same_seed_gives_the_same_start_and_run():
    a, b = ToyWorld(), ToyWorld()
    for w in (a, b):
        w.reset(seed=42)
        w.body.locomote(Motion.FORWARD)
        for _ in range(30):
            w.tick()
    assert (a.x, a.y, a.yaw, a.time_s) == (b.x, b.y, b.yaw, b.time_s)
    b.reset(seed=43)
    assert (a.x, a.y) != (b.x, b.y)


def test_side_starts_have_the_ball_in_view_20_to_40_degrees_off_centre():
    sides = set()
    for seed in range(30):
        w = ToyWorld()
        w.reset(seed=seed, options={"start": "side"})
        assert 20 <= abs(math.degrees(w.bearing())) <= 40 + 1e-9
        assert 0.8 <= w.distance() <= 1.6
        obs = w.observe()
        check_vector(w.features, obs)
        assert obs["ball_visible"]
        sides.add(obs["ball_x"] < 320)
    assert sides == {True, False}


def test_the_camera_reports_the_ball_like_the_humanoid_does():
    w = ToyWorld()
    w.reset(options={"pose": (1.0, 0.0, math.pi)})  # facing the ball, 1 m away
    obs = w.observe()
    assert obs["ball_x"] == pytest.approx(320) and obs["ball_visible"]
    assert obs["ball_size"] == pytest.approx((2 * 320 * 0.05 / 1.0) ** 2)
    w.reset(options={"pose": (1.0, 0.0, math.pi - math.radians(20))})  # ball 20° to the left
    assert w.observe()["ball_x"] < 320
    w.reset(options={"pose": (1.0, 0.0, 0.0)})  # facing away
    assert w.observe() == {"ball_x": NOT_VISIBLE_X, "ball_size": 0.0, "ball_visible": False}


def test_motions_move_and_turn_the_robot():
    w = ToyWorld(drift_deg_s=0.0)
    w.reset(options={"pose": (1.0, 0.0, math.pi)})
    w.body.locomote(Motion.FORWARD)
    for _ in range(10):
        w.tick()
    assert w.distance() == pytest.approx(1.0 - 0.08 * 1.0)
    w.body.locomote(Motion.LEFT)
    w.tick()
    assert w.bearing() == pytest.approx(-math.radians(3))
    w.body.locomote(Motion.RIGHT)
    w.tick()
    w.tick()
    assert w.bearing() == pytest.approx(math.radians(3))
    w.body.locomote(Motion.STOP)
    before = (w.x, w.y, w.yaw)
    w.tick()
    assert (w.x, w.y, w.yaw) == before and w.time_s == pytest.approx(1.4)
    w.reset(options={"pose": (0.1, 0.0, 0.0)})
    assert w.reached()
    with pytest.raises(ValueError, match="does not walk on arcs"):
        w.body.locomote(Motion.FORWARD_LEFT)
    assert "walk_forward_left" not in w.behaviors


@pytest.mark.parametrize("name", ToyWorld().behaviors)
def test_the_atomic_behaviours_keep_the_contract_in_the_toy_world(name):
    check_behaviour(make_atomic(name), ToyWorld())


def test_the_demonstrator_follows_the_forward_l_r_protocol():
    d = ForwardLRDemonstrator()
    lost = {"ball_x": NOT_VISIBLE_X, "ball_size": 0.0, "ball_visible": False}
    seen = lambda x: {"ball_x": x, "ball_size": 100.0, "ball_visible": True}  # noqa: E731
    assert d.choose("forwardL", seen(100)) == "forwardL"
    assert d.choose("forwardL", seen(400)) == "forwardR"
    assert d.choose("forwardL", lost) == "left"
    assert d.choose("forwardR", lost) == "right"
    assert d.choose("right", lost) == "right"
    assert d.choose("start", lost) == "left"
    assert d.choose("left", seen(100)) == "left"  # still far from the centre: keep turning
    assert d.choose("left", seen(300)) == "forwardL"
    assert ForwardLRDemonstrator(turn_beyond_px=100).choose("forwardR", seen(600)) == "right"
