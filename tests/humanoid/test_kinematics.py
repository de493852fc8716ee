from importlib.metadata import distribution

import numpy as np
import pybullet as p
import pytest

from humanoid import Kinematics, Robot, joint_names, urdf_path
from humanoid.errors import KinematicsError
from humanoid.quat import rotation_matrix


def _same_rotation(q1_wxyz, q2_wxyz):
    return np.allclose(rotation_matrix(q1_wxyz), rotation_matrix(q2_wxyz), atol=1e-6)


def test_pinocchio_and_pybullet_agree_on_feet_and_cameras():
    client = p.connect(p.DIRECT)
    try:
        robot = Robot(client, seed=0)
        kin = robot.kinematics
        rng = np.random.default_rng(3)
        for _ in range(10):
            angles = rng.uniform(-0.8, 0.8, len(joint_names()))
            base = rng.uniform(-1, 1, 3)
            quat = rng.normal(size=4)
            quat /= np.linalg.norm(quat)
            p.resetBasePositionAndOrientation(robot.body_id, base, (quat[1], quat[2], quat[3], quat[0]),
                                              physicsClientId=client)
            for j, a in zip(robot.servos.joint_indices, angles):
                p.resetJointState(robot.body_id, j, a, physicsClientId=client)
            q = kin.configuration(dict(zip(joint_names(), angles)), base, quat)
            for frame in ("l_sole", "r_sole", "camera_left", "camera_right", "head"):
                pb_pos, pb_quat = robot.link_pose(frame)
                pin_pos, pin_quat = kin.frame_pose(q, frame)
                np.testing.assert_allclose(pb_pos, pin_pos, atol=1e-6)
                assert _same_rotation(pb_quat, pin_quat), frame
    finally:
        p.disconnect(client)


def test_leg_ik_reaches_a_reachable_pose_and_keeps_other_joints():
    kin = Kinematics(urdf_path())
    rng = np.random.default_rng(1)
    leg = ["l_hip_yaw", "l_hip_pitch", "l_knee", "l_ankle_pitch", "l_ankle_roll"]
    start = kin.configuration({"l_knee": 0.6, "l_hip_pitch": -0.3, "l_ankle_pitch": -0.3, "r_knee": 0.4})
    for _ in range(5):
        goal = start.copy()
        for name in leg:
            goal[kin.joint_q_index(name)] += rng.uniform(-0.2, 0.2)
        position, quat = kin.frame_pose(goal, "l_sole")
        solved = kin.solve_ik(start, {"l_sole": (position, rotation_matrix(quat))}, leg, max_iterations=50)
        reached, reached_quat = kin.frame_pose(solved, "l_sole")
        np.testing.assert_allclose(reached, position, atol=1e-5)
        assert _same_rotation(reached_quat, quat)
        assert solved[kin.joint_q_index("r_knee")] == 0.4


def test_centre_of_mass_is_the_mass_weighted_mean_of_links():
    client = p.connect(p.DIRECT)
    try:
        robot = Robot(client, seed=0)
        total, weighted = 0.0, np.zeros(3)
        for link in [-1, *robot.link_index.values()]:
            mass = p.getDynamicsInfo(robot.body_id, link, physicsClientId=client)[0]
            if link == -1:
                pos = p.getBasePositionAndOrientation(robot.body_id, physicsClientId=client)[0]
            else:
                pos = p.getLinkState(robot.body_id, link, computeForwardKinematics=True, physicsClientId=client)[0]
            total += mass
            weighted += mass * np.array(pos)
        position, quat = robot.link_pose("torso")
        q = robot.kinematics.configuration(robot.joint_positions_rad(), position, quat)
        np.testing.assert_allclose(robot.kinematics.centre_of_mass(q), weighted / total, atol=1e-6)
    finally:
        p.disconnect(client)


def _example_robot(relative: str) -> str:
    path = distribution("example-robot-data").locate_file(f"cmeel.prefix/share/example-robot-data/robots/{relative}")
    if not path.exists():
        pytest.skip(f"example-robot-data has no {relative}")
    return str(path)


def test_the_kinematics_serve_another_humanoid_talos():
    kin = Kinematics(_example_robot("talos_data/robots/talos_reduced.urdf"))
    leg = [f"leg_left_{i}_joint" for i in range(1, 7)]
    q0 = kin.configuration({"leg_left_4_joint": 0.6, "leg_left_3_joint": -0.3, "leg_left_5_joint": -0.3})
    position, quat = kin.frame_pose(q0, "left_sole_link")
    goal = position + np.array([0.05, 0.02, 0.04])
    solved = kin.solve_ik(q0, {"left_sole_link": (goal, rotation_matrix(quat))}, leg, max_iterations=50)
    reached, reached_quat = kin.frame_pose(solved, "left_sole_link")
    np.testing.assert_allclose(reached, goal, atol=1e-5)
    assert _same_rotation(reached_quat, quat)
    assert 80 < kin.mass_kg < 110


def test_unknown_names_raise_kinematics_errors():
    kin = Kinematics(urdf_path())
    with pytest.raises(KinematicsError, match="nose"):
        kin.frame_pose(kin.configuration(), "nose")
    with pytest.raises(KinematicsError, match="l_wing"):
        kin.configuration({"l_wing": 0.1})
    with pytest.raises(KinematicsError, match="no URDF"):
        Kinematics("/nonexistent/robot.urdf")
