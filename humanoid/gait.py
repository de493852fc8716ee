"""An open-loop inverse-kinematics walk, in the style of kid-size RoboCup teams (IKWalk).

Each foot's pose is a function of the gait phase, in a "level" frame at the hip centre: on the
ground a foot slides back (and turns) linearly relative to the hips, in the air it swings forward
on a smooth arc. The torso rolls over the supporting foot (the legs have no ankle roll, so weight
shifts by leaning the trunk). Step length, turn per step and stepping amplitude move toward the
command's values at bounded rates, so any command can follow any other at any tick. Foot poses
go through :class:`humanoid.kinematics.Kinematics` inverse kinematics to joint targets; the
robot moves only through those targets.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hfa.world import Motion
from humanoid.kinematics import Kinematics
from humanoid.urdf import LEG_JOINTS, NECK_JOINTS, SIDES, joint_names


@dataclass(frozen=True)
class GaitParams:
    """Tuning of the walk. Lengths in metres, angles in radians, times in seconds."""

    step_period_s: float = 0.25
    """One step (half a cycle)."""
    double_support: float = 0.2
    """Fraction of each step with both feet on the ground."""
    lift_m: float = 0.018
    height_m: float = 0.155
    """Hip-pitch axis above the soles."""
    foot_x_m: float = 0.0
    foot_y_m: float = 0.027
    """Each sole's lateral distance from the hip centre."""
    trunk_pitch_rad: float = 0.06
    sway_roll_rad: float = 0.14
    sway_lead: float = 0.0
    """Fraction of a cycle by which the trunk's roll leads the steps."""
    step_length_m: float = 0.025
    """Forward travel of a sole relative to the hips during one ground phase."""
    turn_step_rad: float = 0.16
    ramp_s: float = 0.4
    """Time for the amplitude, step length or turn to go from zero to full."""
    arm_pitch_rad: float = 0.0
    arm_roll_rad: float = 0.15
    elbow_rad: float = -0.3


class Gait:
    """Joint targets for walking, turning and standing, from the latest :class:`Motion`.

    Args:
        kinematics: the robot's kinematics (feet frames ``l_sole``/``r_sole``, base ``torso``).
        hip_centre_m: the point between the hip-pitch axes, in the torso frame.
        params: tuning.
    """

    def __init__(self, kinematics: Kinematics, hip_centre_m, params: GaitParams = GaitParams()):
        self.kinematics = kinematics
        self.hip_centre_m = np.asarray(hip_centre_m, float)
        self.params = params
        self.names = joint_names()
        self._leg_joints = [f"{s}_{j}" for s in SIDES for j in LEG_JOINTS]
        self._q_index = np.array([kinematics.joint_q_index(n) for n in self.names])
        self.motion = Motion.STOP
        self.reset()

    def reset(self) -> None:
        """Stand still at phase zero."""
        self.phase = 0.0
        self.amplitude = 0.0
        self.step_length_m = 0.0
        self.turn_rad = 0.0
        self.motion = Motion.STOP
        self._q = self.kinematics.configuration(self._fixed_joints())
        self._q = self._solve(self._q)
        self._q = self._solve(self._q)

    def _fixed_joints(self) -> dict[str, float]:
        p = self.params
        joints = {}
        for s, sign in SIDES.items():
            joints[f"{s}_shoulder_pitch"] = p.arm_pitch_rad
            joints[f"{s}_shoulder_roll"] = sign * p.arm_roll_rad
            joints[f"{s}_elbow"] = p.elbow_rad
            joints[f"{s}_hip_pitch"] = -0.4
            joints[f"{s}_knee"] = 0.8
            joints[f"{s}_ankle_pitch"] = -0.4
        for j in NECK_JOINTS:
            joints[j] = 0.0
        joints["neck_tilt"] = -p.trunk_pitch_rad  # cameras level when the trunk leans
        return joints

    def command(self, motion: Motion) -> None:
        """Follow ``motion`` from now on."""
        self.motion = Motion(motion)

    def _approach(self, value: float, goal: float, full: float, dt: float) -> float:
        rate = abs(full) * dt / self.params.ramp_s
        return value + float(np.clip(goal - value, -rate, rate))

    def _update_command(self, dt: float) -> None:
        p = self.params
        goal_length = p.step_length_m if self.motion == Motion.FORWARD else 0.0
        goal_turn = {Motion.LEFT: p.turn_step_rad, Motion.RIGHT: -p.turn_step_rad}.get(self.motion, 0.0)
        moving = self.motion != Motion.STOP
        if moving or self.step_length_m or self.turn_rad:
            self.amplitude = self._approach(self.amplitude, 1.0, 1.0, dt)
        else:
            self.amplitude = self._approach(self.amplitude, 0.0, 1.0, dt)
        if self.amplitude >= 1.0 or not moving:
            self.step_length_m = self._approach(self.step_length_m, goal_length, p.step_length_m, dt)
            self.turn_rad = self._approach(self.turn_rad, goal_turn, p.turn_step_rad, dt)

    def _foot(self, leg_phase: float):
        """Step coordinate in [-1, 1] and lift fraction of a foot whose swing starts at phase 0."""
        ground = (1.0 + self.params.double_support) / 2.0
        swing = 1.0 - ground
        if leg_phase < swing:
            u = leg_phase / swing
            return -np.cos(np.pi * u), np.sin(np.pi * u)
        return 1.0 - 2.0 * (leg_phase - swing) / ground, 0.0

    def _targets(self) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        p = self.params
        roll = p.sway_roll_rad * self.amplitude * np.sin(2 * np.pi * (self.phase + p.sway_lead))
        R_level_torso = _rot_x(roll) @ _rot_y(p.trunk_pitch_rad)
        targets = {}
        swing_start = {"l": 0.0, "r": 0.5}
        for s, sign in SIDES.items():
            step, lift = self._foot((self.phase - swing_start[s]) % 1.0)
            yaw = step * self.turn_rad / 2.0
            neutral = np.array([p.foot_x_m, sign * p.foot_y_m, -p.height_m])
            position = _rot_z(yaw) @ neutral + np.array([step * self.step_length_m / 2.0, 0.0, 0.0])
            position[2] += lift * p.lift_m * self.amplitude
            targets[f"{s}_sole"] = (self.hip_centre_m + R_level_torso.T @ position, R_level_torso.T @ _rot_z(yaw))
        return targets

    def _solve(self, q: np.ndarray) -> np.ndarray:
        return self.kinematics.solve_ik(q, self._targets(), self._leg_joints, max_iterations=4, tolerance=1e-5)

    def tick(self, dt: float) -> np.ndarray:
        """Advance the gait by ``dt`` seconds; joint targets in :func:`humanoid.urdf.joint_names` order."""
        self._update_command(dt)
        if self.amplitude > 0.0:
            self.phase = (self.phase + dt / (2.0 * self.params.step_period_s)) % 1.0
        self._q = self._solve(self._q)
        return self.joint_targets()

    def joint_targets(self) -> np.ndarray:
        """The latest joint targets, in :func:`humanoid.urdf.joint_names` order."""
        return self._q[self._q_index].copy()

    @property
    def trunk_pitch_rad(self) -> float:
        """Forward lean of the torso the gait assumes when standing."""
        return self.params.trunk_pitch_rad


def _rot_x(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _rot_y(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rot_z(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


__all__ = ["Gait", "GaitParams"]
