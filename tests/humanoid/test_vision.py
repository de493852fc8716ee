import math

import numpy as np
import pybullet as p
import pytest

from hfa.features import check_vector
from humanoid.blobs import largest_orange_blob
from humanoid.camera import Window, project, render, sphere_may_be_seen, stereo_head_poses
from humanoid.field import BALL_RADIUS_M, START_POSES, build_field
from humanoid.vision import NOT_VISIBLE_X_PX, StereoVision

EYE_M = 0.36


@pytest.fixture
def field():
    c = p.connect(p.DIRECT)
    try:
        yield build_field(c, ball_height_m=EYE_M)
    finally:
        p.disconnect(c)


def _head_looking(distance_m, around_rad, offset_rad):
    """A head ``distance_m`` from the ball at ``around_rad``, turned ``offset_rad`` away from it."""
    x, y = -distance_m * math.cos(around_rad), -distance_m * math.sin(around_rad)
    return stereo_head_poses(x, y, around_rad + offset_rad, height_m=EYE_M)


@pytest.mark.parametrize("distance_m,offset_rad", [(0.5, 0.0), (1.0, 0.4), (1.4, -0.6), (2.0, 0.2)])
def test_ball_x_is_within_a_few_pixels_of_the_projected_centre(field, distance_m, offset_rad):
    poses = _head_looking(distance_m, 0.3, offset_rad)
    u, _ = project(field.ball_position_m, poses["left"])
    full = StereoVision(render_width_px=640, windowed=False)
    assert full.sense(field.client_id, poses).blob.x_px == pytest.approx(u, abs=4.0)
    windowed = StereoVision()
    first = windowed.sense(field.client_id, poses)
    second = windowed.sense(field.client_id, poses)  # from a window around the first sighting
    assert first.camera == second.camera == "master"
    assert first.blob.x_px == pytest.approx(u, abs=8.0)  # the full view is rendered coarsely
    assert second.blob.x_px == pytest.approx(u, abs=4.0)
    expected_diameter_px = 2 * 320 * 0.05 / distance_m
    assert math.sqrt(second.blob.bbox_area_px) == pytest.approx(expected_diameter_px, rel=0.3)


def test_the_default_resolution_finds_the_ball_from_2m_anywhere_in_view(field):
    vision = StereoVision(windowed=False)
    for offset_rad in np.linspace(-0.7, 0.7, 9):
        assert vision.sense(field.client_id, _head_looking(2.0, 1.0, offset_rad)).camera == "master"


def test_no_camera_sees_a_ball_behind_the_head(field):
    sighting = StereoVision().sense(field.client_id, stereo_head_poses(*START_POSES[2], height_m=EYE_M))
    assert sighting.camera == "none" and sighting.blob is None and sighting.n_frames == 2
    features = sighting.features()
    assert features == {"ball_x": NOT_VISIBLE_X_PX, "ball_size": 0.0, "ball_visible": False, "camera": "none"}


def test_the_slave_reports_when_the_master_is_blocked(field):
    poses = stereo_head_poses(*START_POSES[1], height_m=EYE_M)
    vision = StereoVision()
    assert vision.sense(field.client_id, poses).camera == "master"
    # a shoulder-like box just in front of the left (master) camera only
    (lx, ly, lz), _ = poses["left"]
    yaw = START_POSES[1][2]
    fwd = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    box = p.createVisualShape(p.GEOM_BOX, halfExtents=[0.005, 0.03, 0.03], rgbaColor=[0.3, 0.3, 0.3, 1], physicsClientId=field.client_id)
    p.createMultiBody(0, -1, box, basePosition=(np.array([lx, ly, lz]) + 0.03 * fwd).tolist(), physicsClientId=field.client_id)
    blocked = vision.sense(field.client_id, poses)
    assert blocked.camera == "slave"
    u_slave, _ = project(field.ball_position_m, poses["right"])
    assert blocked.blob.x_px == pytest.approx(u_slave, abs=8.0)
    assert blocked.features()["camera"] == "slave"


def test_a_ball_that_leaves_the_window_is_found_in_the_full_view(field):
    vision = StereoVision()
    vision.sense(field.client_id, _head_looking(1.4, 0.0, 0.0))
    turned = _head_looking(1.4, 0.0, 0.6)  # the ball jumps far to the right of the window
    sighting = vision.sense(field.client_id, turned)
    u, _ = project(field.ball_position_m, turned["left"])
    assert sighting.camera == "master" and sighting.n_frames == 2
    assert sighting.blob.x_px == pytest.approx(u, abs=8.0)


def test_stereo_distance_is_close_to_the_true_distance(field):
    vision = StereoVision(stereo=True, render_width_px=320)
    poses = _head_looking(1.0, 0.5, 0.1)
    for _ in range(2):
        sighting = vision.sense(field.client_id, poses)
    assert sighting.stereo_distance_m == pytest.approx(1.0, rel=0.15)
    features = sighting.features(stereo=True)
    check_vector(vision.features, features)
    assert features["ball_distance_m"] == sighting.stereo_distance_m


def test_the_same_seed_gives_the_same_features_and_noise_changes_them(field):
    def run(seed, noise_sd):
        vision = StereoVision(noise_sd=noise_sd, seed=seed)
        out = []
        for k in range(6):
            sighting = vision.sense(field.client_id, _head_looking(1.8, 0.2, 0.5 - 0.2 * k))
            check_vector(vision.features, sighting.features())
            out.append((sighting.features(), sighting.blob and sighting.blob.n_pixels))
        return out

    assert run(3, 40.0) == run(3, 40.0)
    assert run(3, 40.0) != run(4, 40.0)
    assert run(3, 40.0) != run(3, 0.0)


def test_render_gives_an_rgb_image_of_the_window_size(field):
    rgb = render(field.client_id, stereo_head_poses(*START_POSES[1], height_m=EYE_M)["left"], Window(100, 50, 200, 130, 50, 40))
    assert rgb.shape == (40, 50, 3) and rgb.dtype == np.uint8


@pytest.mark.parametrize("kwargs,match", [({"render_width_px": 90}, "render width"), ({"noise_sd": -1}, "noise_sd"), ({"window_px": 2}, "window_px")])
def test_bad_settings_are_refused(kwargs, match):
    with pytest.raises(ValueError, match=match):
        StereoVision(**kwargs).reset()


def test_missing_cameras_are_refused(field):
    with pytest.raises(ValueError, match="right"):
        StereoVision().sense(field.client_id, {"left": stereo_head_poses(0, 0, 0, height_m=EYE_M)["left"]})


@pytest.mark.parametrize("distance_m,offset_rad", [(0.5, 0.0), (1.4, -0.6), (2.0, 0.7), (1.0, 2.5)])
def test_leaving_the_ground_unrendered_finds_the_same_blobs(field, distance_m, offset_rad):
    poses = _head_looking(distance_m, 0.3, offset_rad)
    window = Window.full(96)
    with field.ground_unrendered():
        bare = render(field.client_id, poses["left"], window)
        hidden = [StereoVision(windowed=False).sense(field.client_id, poses) for _ in range(2)]
    shown = render(field.client_id, poses["left"], window)
    assert not np.array_equal(bare, shown)  # the ground really was left out, and is back
    assert [StereoVision(windowed=False).sense(field.client_id, poses) for _ in range(2)] == hidden


def test_a_frame_that_shows_orange_is_never_culled(field):
    rng = np.random.default_rng(1)
    ball = (field.ball_position_m, BALL_RADIUS_M)
    culled = shown = 0
    with field.ground_unrendered():
        for _ in range(300):
            distance_m, offset_rad = rng.uniform(0.15, 3.0), rng.uniform(-1.4, 1.4)
            pose = _head_looking(distance_m, rng.uniform(0, 2 * math.pi), offset_rad)["left"]
            u0, v0 = rng.uniform(0, 560), rng.uniform(0, 400)
            side = rng.uniform(40, min(640 - u0, 480 - v0))
            for window in (Window.full(96), Window(u0, v0, u0 + side, v0 + side, 48, 48)):
                orange = largest_orange_blob(render(field.client_id, pose, window)) is not None
                may_be_seen = sphere_may_be_seen(*ball, pose, window)
                assert may_be_seen or not orange, (distance_m, offset_rad, window)
                culled += not may_be_seen
                shown += orange
    assert culled > 100 and shown > 100  # both kinds of frame were tried


def test_culling_renders_fewer_frames_for_the_same_sightings(field):
    ball = (field.ball_position_m, BALL_RADIUS_M)
    culling, rendering = StereoVision(), StereoVision()
    n_culled = 0
    for k in range(40):  # the head turns once round, 1.4 m from the ball: in view, out, and back in
        poses = _head_looking(1.4, 0.3, 0.16 * k)
        a, b = culling.sense(field.client_id, poses, orange_sphere=ball), rendering.sense(field.client_id, poses)
        assert (a.camera, a.blob) == (b.camera, b.blob)
        n_culled += b.n_frames - a.n_frames
    assert n_culled >= 20


def test_noise_turns_culling_off(field):
    ball = (field.ball_position_m, BALL_RADIUS_M)
    poses = stereo_head_poses(*START_POSES[2], height_m=EYE_M)  # the ball behind the head
    assert StereoVision().sense(field.client_id, poses, orange_sphere=ball).n_frames == 0
    assert StereoVision(noise_sd=5.0).sense(field.client_id, poses, orange_sphere=ball).n_frames == 2
