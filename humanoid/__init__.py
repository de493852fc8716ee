"""The simulated KHR-3HV humanoid: URDF from one parameter file, servos, IMU, kinematics and gait."""

from humanoid.errors import DependencyNotInstalled, Error
from humanoid.gait import Gait, GaitParams
from humanoid.imu import Imu
from humanoid.kinematics import Kinematics
from humanoid.params import KHR3HV, BodyParams
from humanoid.robot import Robot
from humanoid.servo import Lesion, SerialLink, ServoBank
from humanoid.urdf import joint_names, urdf_path, write_urdf

__all__ = [
    "BodyParams",
    "DependencyNotInstalled",
    "Error",
    "Gait",
    "GaitParams",
    "Imu",
    "KHR3HV",
    "Kinematics",
    "Lesion",
    "Robot",
    "SerialLink",
    "ServoBank",
    "joint_names",
    "urdf_path",
    "write_urdf",
]
