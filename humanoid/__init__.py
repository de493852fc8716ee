"""The simulated KHR-3HV humanoid: URDF from one parameter file, servos, IMU, kinematics and gait."""

import importlib

import gymnasium as _gymnasium

from humanoid.errors import DependencyNotInstalled, Error

_gymnasium.register(id="humanoid/BallServo-v0", entry_point="humanoid.env:BallServoEnv")

# The simulator (pybullet, pinocchio) loads on first use, so ``hfa`` and its other commands start
# without it: each public name maps to the module that defines it.
_LAZY = {
    "Gait": "gait", "GaitParams": "gait", "Imu": "imu", "Kinematics": "kinematics", "KHR3HV": "params",
    "BodyParams": "params", "Robot": "robot", "Lesion": "servo", "SerialLink": "servo", "ServoBank": "servo",
    "joint_names": "urdf", "urdf_path": "urdf", "write_urdf": "urdf", "START_POSES": "field", "Field": "field",
    "build_field": "field", "start_pose": "field", "Sighting": "vision", "StereoVision": "vision",
    "HumanoidWorld": "world",
}


def __getattr__(name: str):
    if name in _LAZY:
        return getattr(importlib.import_module(f"humanoid.{_LAZY[name]}"), name)
    raise AttributeError(f"module 'humanoid' has no attribute {name!r}")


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
