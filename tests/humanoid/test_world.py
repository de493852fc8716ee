import math

import pytest

from hfa.features import check_vector
from hfa.world import Motion
from humanoid.vision import StereoVision
from humanoid.world import HumanoidWorld


@pytest.fixture(scope="module")
def world():
    w = HumanoidWorld(seed=0)
    yield w
    w.close()


def test_the_three_start_poses_give_very_different_views(world):
    seen = {}
    for start in (1, 2, 3):
        world.reset(seed=0, options={"start": start})
        features = world.observe()
        check_vector(world.features, features)
        seen[start] = features
        assert world.ball_distance_m() == pytest.approx(1.40, abs=0.02)
        assert not world.reached() and world.time_s == 0.0
    assert seen[1]["camera"] == "master" and seen[1]["ball_x"] < 280
    assert seen[2]["camera"] == "none" and not seen[2]["ball_visible"]
    assert seen[3]["camera"] == "master" and seen[3]["ball_x"] > 450


def test_a_tick_runs_the_physics_and_refreshes_the_vision(world):
    world.reset(seed=0, options={"start": 1})
    world.body.locomote(Motion.LEFT)
    before, pose_before = world.sighting, world.robot.base_pose()
    for _ in range(10):
        world.tick()
    assert world.time_s == pytest.approx(1.0)
    assert world.sighting is not before
    assert world.robot.base_pose() != pose_before


def test_the_ball_is_at_the_robots_eye_level(world):
    world.reset(seed=0, options={"start": 1})
    camera_z = world.robot.camera_poses()["left"][0][2]
    assert world.field.ball_height_m == pytest.approx(camera_z)
    assert 0.25 <= camera_z <= 0.45


def test_the_same_seed_gives_the_same_run_with_noise():
    def run(seed):
        w = HumanoidWorld(vision=StereoVision(noise_sd=15.0), servo_noise=True)
        try:
            w.reset(seed=seed, options={"start": 3})
            out = []
            for k in range(15):
                w.body.locomote(Motion.RIGHT if k < 8 else Motion.FORWARD)
                w.tick()
                out.append((w.observe(), w.robot.base_pose()))
            return out
        finally:
            w.close()

    assert run(5) == run(5)


def test_reached_near_the_ball(world):
    world.reset(seed=0, options={"start": (-0.13, 0.0, 0.0)})
    assert world.reached() and world.ball_distance_m() < 0.15
    world.reset(seed=0, options={"start": (-0.5, 0.0, math.pi)})
    assert not world.reached()


def test_bad_options_are_refused(world):
    with pytest.raises(ValueError, match="options"):
        world.reset(options={"begin": 1})
    with pytest.raises(ValueError, match="start"):
        world.reset(options={"start": 7})
    with pytest.raises(ValueError, match="tick_s"):
        HumanoidWorld(tick_s=0)
    with pytest.raises(ValueError, match="whole number of physics steps"):
        HumanoidWorld(tick_s=0.0123)


def test_close_is_safe_twice_and_a_closed_world_refuses_to_tick():
    w = HumanoidWorld(seed=1)
    w.close()
    w.close()
    with pytest.raises(RuntimeError, match="closed"):
        w.tick()
