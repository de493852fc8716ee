"""The simulated KHR-3HV in a pybullet client owned by someone else (the field or world).

Usage::

    robot = Robot(client_id, seed=0)        # loads the URDF, sets the client's timestep
    robot.reset_pose(x, y, yaw)             # standing, servos at the standing posture
    robot.locomote(Motion.FORWARD)          # hfa Body protocol
    for _ in range(n):
        robot.step()                        # gait -> serial link -> servo motor commands
        p.stepSimulation(physicsClientId=client_id)
    robot.camera_poses()                    # {"left": (xyz, wxyz), "right": ...}
    robot.base_pose(); robot.fallen(); robot.imu.gyro_rad_s, robot.imu.accel_m_s2

Frames: world z up; the robot's forward axis is the torso's +x, left +y. Camera frames
``camera_left``/``camera_right`` sit 10.5 cm apart on the head and look along their own +x
(y left, z up in the image's sense: u grows toward -y, v toward -z). Quaternions are wxyz.

The robot sets the client's ``fixedTimeStep`` to :data:`PHYSICS_DT` and the solver iterations,
and gravity; the world must call ``p.stepSimulation`` once after every :meth:`Robot.step`.
"""

from __future__ import annotations

import contextlib
import math
import os
import sys
from typing import Mapping

import numpy as np

from hfa.world import Motion
from humanoid.errors import DependencyNotInstalled
from humanoid.gait import Gait, GaitParams
from humanoid.imu import Imu
from humanoid.kinematics import Kinematics
from humanoid.params import KHR3HV, BodyParams
from humanoid.quat import from_pybullet, multiply, pitch_quat_wxyz, rotation_matrix, to_pybullet, yaw_quat_wxyz
from humanoid.servo import Lesion, SerialLink, ServoBank
from humanoid.urdf import NECK_JOINTS, joint_names, urdf_path

PHYSICS_DT = 1.0 / 100.0
"""Physics timestep in seconds."""
SOLVER_ITERATIONS = 40
CONTACT_ERP = 0.6
"""Share of a contact's penetration the solver removes per step (pybullet's default 0.08 lets the
feet sink and rock at this timestep; see docs/humanoid.md, Physics)."""
GAIT_PERIOD_S = 0.02
"""The gait computes new targets this often (50 Hz), below the serial link's frame rate."""
SERVO_NOISE_RAD = 0.003
"""Target noise when ``servo_noise`` is on."""


def _pybullet():
    try:
        from humanoid._pybullet import pybullet
    except ImportError as exc:  # pragma: no cover - depends on the installation
        raise DependencyNotInstalled("humanoid.robot needs pybullet: pip install pybullet") from exc
    return pybullet


@contextlib.contextmanager
def _stdout_silenced():
    """Keep the C library's banner off stdout, which belongs to the commands' JSON."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), 1)
            yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


def configure_physics(client_id: int) -> None:
    """Timestep, solver iterations, contact error reduction and gravity the robot model is tuned for."""
    p = _pybullet()
    # The MLCP/PGS solver converges on the stiff servo motors where the default sequential-impulse one
    # (at the same iterations) leaves the ankles visibly soft.
    with _stdout_silenced():
        p.setPhysicsEngineParameter(fixedTimeStep=PHYSICS_DT, numSolverIterations=SOLVER_ITERATIONS,
                                    contactERP=CONTACT_ERP, constraintSolverType=p.CONSTRAINT_SOLVER_LCP_PGS,
                                    physicsClientId=client_id)
    p.setGravity(0.0, 0.0, -9.81, physicsClientId=client_id)


class Robot:
    """The KHR-3HV body: URDF, servos, serial link, IMU and gait in one pybullet client.

    Args:
        client_id: pybullet client to load into.
        seed: seeds servo and IMU noise.
        servo_noise: add noise to servo targets and IMU readings.
        lesions: joint name → :class:`humanoid.servo.Lesion`.
        params: body dimensions.
        gait_params: tuning of the walk.
    """

    physics_dt: float = PHYSICS_DT

    def __init__(self, client_id: int, *, seed: int | None = None, servo_noise: bool = False,
                 lesions: Mapping[str, Lesion] | None = None, params: BodyParams = KHR3HV,
                 gait_params: GaitParams = GaitParams()):
        p = _pybullet()
        self._p, self.client_id = p, client_id
        rng = np.random.default_rng(seed)
        configure_physics(client_id)
        self.urdf_path = urdf_path(params)
        self.body_id = p.loadURDF(str(self.urdf_path), physicsClientId=client_id)
        index = {p.getJointInfo(self.body_id, j, physicsClientId=client_id)[12].decode(): j
                 for j in range(p.getNumJoints(self.body_id, physicsClientId=client_id))}
        joint_index = {p.getJointInfo(self.body_id, j, physicsClientId=client_id)[1].decode(): j
                       for j in range(p.getNumJoints(self.body_id, physicsClientId=client_id))}
        self.link_index = index
        """Link name → pybullet link index (the torso is -1)."""
        self.joint_names = joint_names()
        joints = [joint_index[n] for n in self.joint_names]
        for j in index.values():
            p.setJointMotorControl2(self.body_id, j, p.VELOCITY_CONTROL, force=0.0, physicsClientId=client_id)
        for s in ("l", "r"):
            p.changeDynamics(self.body_id, index[f"{s}_foot"], lateralFriction=params.foot_friction,
                             physicsClientId=client_id)
        specs = [params.neck_servo if n in NECK_JOINTS else params.limb_servo for n in self.joint_names]
        self.servos = ServoBank(client_id, self.body_id, joints, self.joint_names, specs,
                                noise_rad=SERVO_NOISE_RAD if servo_noise else 0.0, lesions=lesions, rng=rng)
        self.link = SerialLink(n_servos=len(joints))
        self.imu = Imu(dt_s=PHYSICS_DT, noise=servo_noise, rng=rng)
        self.kinematics = Kinematics(self.urdf_path)
        hip_centre = (0.0, 0.0, params.hip_z_m - params.hip_yaw_to_pitch_m)
        self.gait = Gait(self.kinematics, hip_centre, params.hip_spacing_y_m, gait_params)
        self._gait_steps = max(1, round(max(GAIT_PERIOD_S, self.link.frame_period_s) / PHYSICS_DT))
        self._latency_steps = max(1, round(self.link.latency_s / PHYSICS_DT))
        self.reset_pose(0.0, 0.0, 0.0)

    def reset_pose(self, x: float, y: float, yaw: float) -> None:
        """Stand the robot at (x, y) facing ``yaw``, soles on the ground z = 0, servos at the standing posture."""
        if not all(np.isfinite(v) for v in (x, y, yaw)):
            raise ValueError(f"reset_pose needs finite x, y, yaw; got {(x, y, yaw)!r}")
        p = self._p
        self.gait.reset()
        targets = self.gait.joint_targets()
        q = self.kinematics.configuration(dict(zip(self.joint_names, targets)),
                                          base_quat_wxyz=pitch_quat_wxyz(self.gait.trunk_pitch_rad))
        sole_z = min(self.kinematics.frame_pose(q, f"{s}_sole")[0][2] for s in ("l", "r"))
        quat = multiply(yaw_quat_wxyz(yaw), pitch_quat_wxyz(self.gait.trunk_pitch_rad))
        p.resetBasePositionAndOrientation(self.body_id, [x, y, -sole_z + 1e-4], to_pybullet(quat),
                                          physicsClientId=self.client_id)
        p.resetBaseVelocity(self.body_id, [0, 0, 0], [0, 0, 0], physicsClientId=self.client_id)
        for j, value in zip(self.servos.joint_indices, targets):
            p.resetJointState(self.body_id, j, float(value), 0.0, physicsClientId=self.client_id)
        self.servos.set_targets(targets)
        self.imu.reset(rotation_matrix(quat))
        self._step_count = 0
        self._in_flight: list[tuple[int, np.ndarray]] = []

    def locomote(self, motion: Motion) -> None:
        """Walk forward, turn left, turn right or stop (the hfa Body protocol)."""
        self.gait.command(motion)

    def step(self) -> None:
        """One physics step of the robot side; the caller then runs ``p.stepSimulation``."""
        if self._step_count % self._gait_steps == 0:
            targets = self.gait.tick(self._gait_steps * PHYSICS_DT, self.imu.gyro_rad_s, self.imu.heading_rad)
            arrival = self._step_count + self._latency_steps
            self._in_flight.append((arrival, targets))
        while self._in_flight and self._in_flight[0][0] <= self._step_count:
            self.servos.set_targets(self._in_flight.pop(0)[1])
        self.servos.apply()
        _, orientation = self._p.getBasePositionAndOrientation(self.body_id, physicsClientId=self.client_id)
        velocity, angular = self._p.getBaseVelocity(self.body_id, physicsClientId=self.client_id)
        m = self._p.getMatrixFromQuaternion(orientation)
        self.imu.update((m[0:3], m[3:6], m[6:9]), velocity, angular)
        self._step_count += 1

    def link_pose(self, link: str) -> tuple[np.ndarray, np.ndarray]:
        """World position and wxyz quaternion of a link's URDF frame."""
        if link == "torso":
            position, orientation = self._p.getBasePositionAndOrientation(self.body_id, physicsClientId=self.client_id)
        else:
            if link not in self.link_index:
                raise KeyError(f"unknown link {link!r}; links: {sorted(self.link_index)}")
            state = self._p.getLinkState(self.body_id, self.link_index[link], computeForwardKinematics=True,
                                         physicsClientId=self.client_id)
            position, orientation = state[4], state[5]
        return np.array(position), from_pybullet(orientation)

    def camera_poses(self) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """World poses of the two camera frames; each camera looks along its local +x."""
        return {"left": self.link_pose("camera_left"), "right": self.link_pose("camera_right")}

    def base_pose(self) -> tuple[float, float, float]:
        """Ground-truth x, y and heading (yaw of the torso's forward axis), for evaluation only."""
        (x, y, _), (qx, qy, qz, qw) = self._p.getBasePositionAndOrientation(self.body_id, physicsClientId=self.client_id)
        # The torso's forward axis is the first column of its rotation matrix (humanoid.quat.rotation_matrix),
        # written out on floats: it runs every tick of every evaluation.
        return x, y, math.atan2(2 * (qx * qy + qz * qw), 1 - 2 * (qy * qy + qz * qz))

    def fallen(self) -> bool:
        """Whether the IMU says the torso has tipped over."""
        return self.imu.fallen

    def joint_positions_rad(self) -> dict[str, float]:
        """Current joint angles by name."""
        q, _ = self.servos.joint_state()
        return dict(zip(self.joint_names, q.tolist()))

