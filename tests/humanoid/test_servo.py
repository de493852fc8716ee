import numpy as np
import pybullet as p
import pytest

from humanoid import Lesion, Robot, SerialLink
from humanoid.params import KRS_788HV, KRS_2555HV


def _held_robot(**kwargs):
    """A robot whose torso is fixed in the air, without gravity: a servo test bench."""
    client = p.connect(p.DIRECT)
    robot = Robot(client, seed=0, **kwargs)
    p.setGravity(0, 0, 0, physicsClientId=client)
    position, orientation = p.getBasePositionAndOrientation(robot.body_id, physicsClientId=client)
    p.createConstraint(robot.body_id, -1, -1, -1, p.JOINT_FIXED, [0, 0, 0], [0, 0, 0], position,
                       childFrameOrientation=orientation, physicsClientId=client)
    return client, robot


def _run_servos(client, robot, targets, n_steps):
    robot.servos.set_targets(targets)
    speeds = []
    for _ in range(n_steps):
        robot.servos.apply()
        p.stepSimulation(physicsClientId=client)
        speeds.append(robot.servos.joint_state()[1])
    return np.array(speeds)


def test_datasheet_figures_in_si():
    assert KRS_2555HV.stall_torque_nm == pytest.approx(1.373, abs=1e-3)
    assert KRS_2555HV.no_load_speed_rad_s == pytest.approx(7.48, abs=0.01)
    assert KRS_788HV.stall_torque_nm == pytest.approx(0.981, abs=1e-3)


def test_no_load_speed_matches_the_datasheet():
    client, robot = _held_robot()
    try:
        i = robot.joint_names.index("l_elbow")
        targets = robot.servos.targets_rad.copy()
        targets[i] -= 1.5
        speeds = _run_servos(client, robot, targets, 60)[:, i]
        assert np.max(np.abs(speeds)) == pytest.approx(KRS_2555HV.no_load_speed_rad_s, rel=0.03)
        moving = np.abs(speeds) > 0.5 * KRS_2555HV.no_load_speed_rad_s
        travel_s = moving.sum() * robot.physics_dt
        assert 1.5 / travel_s == pytest.approx(KRS_2555HV.no_load_speed_rad_s, rel=0.1)
    finally:
        p.disconnect(client)


def _gravity_torque_nm(robot, client, joint_index):
    """Gravity torque about a joint of everything beyond it, from the simulator's link states."""
    body = robot.body_id
    subtree = {joint_index}
    for j in range(p.getNumJoints(body, physicsClientId=client)):
        if p.getJointInfo(body, j, physicsClientId=client)[16] in subtree:
            subtree.add(j)
    state = p.getLinkState(body, joint_index, computeForwardKinematics=True, physicsClientId=client)
    origin, frame = np.array(state[4]), np.array(p.getMatrixFromQuaternion(state[5])).reshape(3, 3)
    axis = frame @ np.array(p.getJointInfo(body, joint_index, physicsClientId=client)[13])
    torque = 0.0
    for j in subtree:
        mass = p.getDynamicsInfo(body, j, physicsClientId=client)[0]
        com = np.array(p.getLinkState(body, j, computeForwardKinematics=True, physicsClientId=client)[0])
        torque += np.cross(com - origin, [0.0, 0.0, -9.81 * mass]) @ axis
    return torque


@pytest.mark.parametrize("joint, bend, load_link, spec", [
    ("r_knee", 1.5708, "r_foot", KRS_2555HV), ("neck_tilt", 1.5708, "head", KRS_788HV)])
def test_a_servo_holds_loads_up_to_its_stall_torque_and_no_more(joint, bend, load_link, spec):
    sagged = {}
    for fraction in (0.85, 1.2):
        client, robot = _held_robot()
        try:
            p.setGravity(0, 0, -9.81, physicsClientId=client)
            i = robot.joint_names.index(joint)
            j = robot.servos.joint_indices[i]
            load = robot.link_index[load_link]
            targets = robot.servos.targets_rad.copy()
            targets[i] = bend
            targets[robot.joint_names.index("r_hip_pitch")] = 0.0  # thigh straight down, shin level
            for k, value in zip(robot.servos.joint_indices, targets):
                p.resetJointState(robot.body_id, k, value, physicsClientId=client)
            # Scale the load link's mass so gravity pulls with the wanted fraction of the stall torque.
            mass = p.getDynamicsInfo(robot.body_id, load, physicsClientId=client)[0]
            base = _gravity_torque_nm(robot, client, j)
            p.changeDynamics(robot.body_id, load, mass=2 * mass, physicsClientId=client)
            per_kg = (_gravity_torque_nm(robot, client, j) - base) / mass
            p.changeDynamics(robot.body_id, load, mass=mass + (fraction * spec.stall_torque_nm - abs(base)) / abs(per_kg),
                             physicsClientId=client)
            assert abs(_gravity_torque_nm(robot, client, j)) == pytest.approx(fraction * spec.stall_torque_nm, rel=1e-3)
            _run_servos(client, robot, targets, 100)
            sagged[fraction] = abs(robot.servos.joint_state()[0][i] - bend)
        finally:
            p.disconnect(client)
    assert sagged[0.85] < 0.02
    assert sagged[1.2] > 0.3


def test_servos_hold_position_to_their_resolution_and_deadband():
    client, robot = _held_robot()
    try:
        targets = robot.servos.targets_rad + 0.2
        _run_servos(client, robot, targets, 100)
        q, _ = robot.servos.joint_state()
        error = np.abs(robot.servos.targets_rad - q)
        assert np.all(error <= robot.servos.deadband_rad + 1e-4)
        steps = robot.servos.targets_rad / robot.servos.resolution_rad
        np.testing.assert_allclose(steps, np.round(steps), atol=1e-6)
    finally:
        p.disconnect(client)


def test_lesions_kill_weaken_and_offset_servos():
    lesions = {"l_elbow": Lesion(dead=True), "r_elbow": Lesion(torque_scale=0.5), "l_knee": Lesion(offset_rad=0.1)}
    client, robot = _held_robot(lesions=lesions)
    try:
        names = robot.joint_names
        targets = robot.servos.targets_rad.copy()
        targets[names.index("l_elbow")] -= 1.0
        start = robot.servos.joint_state()[0]
        _run_servos(client, robot, targets, 100)
        q, _ = robot.servos.joint_state()
        assert q[names.index("l_elbow")] == pytest.approx(start[names.index("l_elbow")], abs=1e-3)
        assert q[names.index("l_knee")] - targets[names.index("l_knee")] == pytest.approx(0.1, abs=2e-3)
        assert robot.servos.torque_scale[names.index("r_elbow")] == 0.5
    finally:
        p.disconnect(client)
    with pytest.raises(ValueError, match="l_wing"):
        _held_robot(lesions={"l_wing": Lesion(dead=True)})
    with pytest.raises(ValueError, match="torque_scale"):
        Lesion(torque_scale=2.0)


def test_the_serial_link_budget():
    link = SerialLink()
    assert link.bytes_per_s == 11520
    assert link.frame_bytes == 8 + 2 * 18 + 1
    assert link.latency_s == pytest.approx(45 / 11520)
    assert link.max_rate_hz == pytest.approx(11520 / 49)
