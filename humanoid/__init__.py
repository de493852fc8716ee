"""The simulated KHR-3HV humanoid: URDF from one parameter file, servos, IMU, kinematics and gait."""

import importlib

import gymnasium as _gymnasium

from humanoid.errors import DependencyNotInstalled, Error

_gymnasium.register(id="humanoid/BallServo-v0", entry_point="humanoid.env:BallServoEnv", kwargs={"arcs": False})
_gymnasium.register(id="humanoid/BallServo-v1", entry_point="humanoid.env:BallServoEnv")

EVAL_PIXEL_NOISE_SD = 12.0
"""The cameras' pixel noise (sd, 0..255 units) evaluations use unless told otherwise, so that trials
from one start differ: about what a real camera's sensor noise looks like in the blob thresholds."""


def register_worlds() -> None:
    """Entry point of the ``hfa.worlds`` group: the ball field, without loading the simulator.

    Version history: v1 is the world teleop files called ``{"kind": "humanoid"}`` (v0 was never
    an id); its parameters are the same.
    """
    from hfa.registry import Param, register

    register("humanoid/BallField-v1", "humanoid.world:ball_field", doc="The simulated KHR-3HV on the paper's ball field (pybullet).",
             seeded=False, evaluation={"pixel_noise_sd": EVAL_PIXEL_NOISE_SD}, demonstrators="humanoid.teachers:demonstrators",
             oracle="humanoid.oracle:BallServoOracle", params=(
        Param("tick_s", "float", 0.1, 0.001, 1.0, doc="seconds per tick, a whole number of physics steps"),
        Param("vision_hz", "float", 10.0, 0.1, 100.0, doc="vision frames per simulated second"),
        Param("servo_noise", "bool", False, doc="run-to-run variation of the servos", noise="body"),
        Param("ball_height_m", "float", None, 0.0, 2.0, doc="height of the ball's centre (default: the camera's height)"),
        Param("pixel_noise_sd", "float", 0.0, 0.0, 255.0, doc="the cameras' pixel noise, 0..255 units", noise="sensor"),
    ))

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
