import numpy as np
import pybullet as p
import pytest

from hfa.world import Motion
from humanoid import Robot


def _robot_on_plane(**kwargs):
    client = p.connect(p.DIRECT)
    p.createMultiBody(0, p.createCollisionShape(p.GEOM_PLANE, physicsClientId=client), physicsClientId=client)
    return client, Robot(client, **kwargs)


def _run(client, robot, seconds):
    for _ in range(round(seconds / robot.physics_dt)):
        robot.step()
        p.stepSimulation(physicsClientId=client)


def test_reset_pose_stands_the_robot_there():
    client, robot = _robot_on_plane(seed=0)
    try:
        robot.reset_pose(0.5, -0.3, 1.0)
        _run(client, robot, 1.0)
        x, y, yaw = robot.base_pose()
        assert (x, y, yaw) == pytest.approx((0.5, -0.3, 1.0), abs=0.02)
        gyro = []
        for _ in range(500):
            _run(client, robot, robot.physics_dt)
            gyro.append(robot.imu.gyro_rad_s)
        assert not robot.fallen()
        assert robot.imu.accel_m_s2[2] == pytest.approx(9.81, abs=0.5)
        assert np.linalg.norm(np.mean(gyro, axis=0)) < 0.05  # still on average; single readings jitter (~0.2 rad/s) with the contact solver
        for pos, quat in robot.camera_poses().values():
            assert 0.3 < pos[2] < 0.4
            assert abs(np.linalg.norm(quat) - 1) < 1e-6
    finally:
        p.disconnect(client)


def test_walking_goes_forward_and_turning_turns_the_right_way():
    client, robot = _robot_on_plane(seed=0)
    try:
        robot.locomote(Motion.FORWARD)
        _run(client, robot, 4.0)
        x, y, yaw = robot.base_pose()
        assert x > 0.15 and abs(y) < 0.1
        robot.reset_pose(0, 0, 0)
        robot.locomote(Motion.LEFT)
        _run(client, robot, 3.0)
        assert robot.base_pose()[2] > 0.5
        robot.reset_pose(0, 0, 0)
        robot.locomote(Motion.RIGHT)
        _run(client, robot, 3.0)
        assert robot.base_pose()[2] < -0.5
        assert not robot.fallen()
    finally:
        p.disconnect(client)


@pytest.mark.parametrize("motion, sign", [(Motion.FORWARD_LEFT, 1), (Motion.FORWARD_RIGHT, -1)])
def test_an_arc_walks_forward_while_turning_the_right_way(motion, sign):
    client, robot = _robot_on_plane(seed=0)
    try:
        robot.locomote(motion)
        _run(client, robot, 5.0)
        x, y, yaw = robot.base_pose()
        # Started at the origin facing +x: an arc of about 0.1 m/s and 14 deg/s after the ramp.
        assert 0.2 < x < 0.45 and 0.1 < sign * y < 0.3 and 0.7 < sign * yaw < 1.3, (x, y, yaw)
        assert not robot.fallen()
    finally:
        p.disconnect(client)


def test_a_short_soak_of_random_switches_among_all_motions_does_not_fall():
    client, robot = _robot_on_plane(seed=1)
    rng = np.random.default_rng(7)
    try:
        t = 0.0
        while t < 20.0:
            robot.locomote(list(Motion)[rng.integers(len(Motion))])
            dwell = rng.uniform(0.5, 5.0)
            _run(client, robot, dwell)
            t += dwell
            assert not robot.fallen(), f"fell at {t:.1f} s"
    finally:
        p.disconnect(client)


def test_a_tipped_robot_is_reported_fallen():
    client, robot = _robot_on_plane(seed=0)
    try:
        position, _ = robot.link_pose("torso")
        p.resetBasePositionAndOrientation(robot.body_id, [0, 0, 0.1], p.getQuaternionFromEuler([1.57, 0, 0]),
                                          physicsClientId=client)
        _run(client, robot, 1.0)
        assert robot.fallen()
        robot.reset_pose(0, 0, 0)
        _run(client, robot, 0.5)
        assert not robot.fallen()
    finally:
        p.disconnect(client)


def _trajectory(seed):
    client, robot = _robot_on_plane(seed=seed, servo_noise=True)
    try:
        poses = []
        for motion in (Motion.FORWARD, Motion.LEFT, Motion.STOP):
            robot.locomote(motion)
            _run(client, robot, 1.0)
            poses.append(robot.base_pose())
        return np.array(poses)
    finally:
        p.disconnect(client)


def test_the_same_seed_gives_the_same_trajectory():
    np.testing.assert_array_equal(_trajectory(5), _trajectory(5))
    assert not np.array_equal(_trajectory(5), _trajectory(6))


def test_bad_commands_and_poses_are_refused():
    client, robot = _robot_on_plane(seed=0)
    try:
        with pytest.raises(ValueError, match="finite"):
            robot.reset_pose(float("nan"), 0.0, 0.0)
        with pytest.raises(ValueError, match="fly"):
            robot.locomote("fly")
    finally:
        p.disconnect(client)
