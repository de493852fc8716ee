"""The simulated KHR-3HV humanoid: URDF from one parameter file, servos, IMU, kinematics and gait."""

from humanoid.errors import DependencyNotInstalled, Error
from humanoid.gait import Gait, GaitParams
from humanoid.imu import Imu
from humanoid.kinematics import Kinematics
from humanoid.params import KHR3HV, BodyParams
from humanoid.robot import Robot
from humanoid.servo import Lesion, SerialLink, ServoBank
from humanoid.urdf import joint_names, urdf_path, write_urdf
from humanoid.field import START_POSES, Field, build_field, start_pose
from humanoid.vision import Sighting, StereoVision
from humanoid.world import HumanoidWorld

import gymnasium as _gymnasium

_gymnasium.register(id="humanoid/BallServo-v0", entry_point="humanoid.env:BallServoEnv")

__all__ = [
    "BodyParams",
    "DependencyNotInstalled",
    "Error",
    "Field",
    "Gait",
    "GaitParams",
    "HumanoidWorld",
    "Imu",
    "KHR3HV",
    "Kinematics",
    "Lesion",
    "Robot",
    "START_POSES",
    "SerialLink",
    "ServoBank",
    "Sighting",
    "StereoVision",
    "build_field",
    "joint_names",
    "start_pose",
    "urdf_path",
    "write_urdf",
]
