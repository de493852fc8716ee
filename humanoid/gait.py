"""An inverse-kinematics walk in the style of kid-size RoboCup teams (IKWalk), with two IMU feedbacks.

Each foot's pose is a function of the gait phase, in a "level" frame at the hip centre: on the
ground a foot slides back (and turns) linearly relative to the hips, in the air it swings forward
on a smooth arc. The legs have hip yaw and ankle roll but no hip roll, so the weight shifts
sideways by leaning the whole body over the ankles (the ankle rolls keep the soles flat), following
the linear inverted pendulum whose zero-moment point steps from sole to sole. Turning comes from
the hip yaws: the feet turn relative to the hips while on the ground, the way a step is taken.
The arcs (:attr:`Motion.FORWARD_LEFT`, :attr:`Motion.FORWARD_RIGHT`) take full forward steps
with ``arc_turn_step_rad`` of turn in each. Step length, turn and stepping amplitude move toward the
command's values at bounded rates, so any command can follow any other at any tick. Foot poses
go through the legs' closed-form inverse kinematics (:class:`humanoid.leg_ik.LegIK`) to joint targets; the
robot moves only through those targets.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hfa.world import Motion
from humanoid.kinematics import Kinematics
from humanoid.leg_ik import LegIK
from humanoid.urdf import NECK_JOINTS, SIDES, joint_names


_FORWARD = (Motion.FORWARD, Motion.FORWARD_LEFT, Motion.FORWARD_RIGHT)


def _wrapped(angle_rad: float) -> float:
    """``angle_rad`` wrapped to (-pi, pi], by the C library's trigonometry (NumPy's differs by CPU)."""
    return math.atan2(math.sin(angle_rad), math.cos(angle_rad))


@dataclass(frozen=True)
class GaitParams:
    """Tuning of the walk. Lengths in metres, angles in radians, times in seconds."""

    step_period_s: float = 0.2
    """One step (half a cycle)."""
    double_support: float = 0.2
    """Fraction of each step with both feet on the ground."""
    lift_m: float = 0.014
    height_m: float = 0.155
    """Hip-pitch axis above the soles."""
    foot_x_m: float = 0.0
    trunk_pitch_rad: float = 0.06
    zmp_y_m: float = 0.022
    """Where the sideways sway puts the zero-moment point: this far out from the hip centre, over the supporting sole."""
    step_length_m: float = 0.025
    """Forward travel of a sole relative to the hips during one ground phase."""
    turn_step_rad: float = 0.13
    """Turn of a sole relative to the hips during one ground phase (positive: the robot turns left)."""
    arc_turn_step_rad: float = 0.065
    """The same while walking on an arc (with a full step length)."""
    ramp_s: float = 0.6
    """Time for the amplitude, step length or turn to go from zero to full."""
    gyro_roll_gain: float = 0.05
    """Ankle-roll target offset per torso roll rate (rad per rad/s): damps rocking."""
    heading_gain: float = 0.5
    """While walking forward: turn per step (rad) per radian of heading lost since the walk began
    (the IMU's gyro-integrated heading); holds the walk straight."""
    heading_turn_limit_rad: float = 0.04
    arm_pitch_rad: float = 0.0
    arm_roll_rad: float = 0.15
    elbow_rad: float = -0.3


class Gait:
    """Joint targets for walking, turning and standing, from the latest :class:`Motion`.

    Args:
        kinematics: the robot's kinematics (feet frames ``l_sole``/``r_sole``, base ``torso``).
        hip_centre_m: the point between the hip-pitch axes, in the torso frame.
        hip_spacing_m: distance between the hip-yaw axes (the legs swing in planes this far apart).
        params: tuning.
    """

    def __init__(self, kinematics: Kinematics, hip_centre_m, hip_spacing_m: float, params: GaitParams = GaitParams()):
        self.kinematics = kinematics
        self.hip_centre_m = np.asarray(hip_centre_m, float)
        self.hip_spacing_m = float(hip_spacing_m)
        self.params = params
        self.names = joint_names()
        self._legs = {s: LegIK(kinematics, s) for s in SIDES}
        self._q_index = np.array([kinematics.joint_q_index(n) for n in self.names])
        self._roll_joints = [self.names.index(f"{s}_ankle_roll") for s in SIDES]
        self.motion = Motion.STOP
        self.reset()

    def reset(self) -> None:
        """Stand still at phase zero."""
        self.phase = 0.0
        self.amplitude = 0.0
        self.step_length_m = 0.0
        self.turn_rad = 0.0
        self.motion = Motion.STOP
        self._heading_ref_rad: float | None = None
        self._heading_error_rad = 0.0
        self._omega, self._com_height_m = 0.0, 1.0
        self._q = self._solve(self.kinematics.configuration(self._fixed_joints()))
        com_height_m = self.kinematics.centre_of_mass(self._q)[2] - self.kinematics.frame_pose(self._q, "l_sole")[0][2]
        self._com_height_m = float(com_height_m)
        self._omega = float(np.sqrt(9.81 / com_height_m))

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
        motion = Motion(motion)
        if motion != self.motion:
            self._heading_ref_rad = None
        self.motion = motion

    def _approach(self, value: float, goal: float, full: float, dt: float) -> float:
        rate = abs(full) * dt / self.params.ramp_s
        return value + min(max(goal - value, -rate), rate)

    def _update_command(self, dt: float) -> None:
        p = self.params
        goal_length = p.step_length_m if self.motion in _FORWARD else 0.0
        goal_turn = {Motion.LEFT: p.turn_step_rad, Motion.RIGHT: -p.turn_step_rad,
                     Motion.FORWARD_LEFT: p.arc_turn_step_rad, Motion.FORWARD_RIGHT: -p.arc_turn_step_rad}.get(self.motion, 0.0)
        if self.motion == Motion.FORWARD:
            limit = p.heading_turn_limit_rad
            goal_turn = min(max(-p.heading_gain * self._heading_error_rad, -limit), limit)
        moving = self.motion != Motion.STOP
        if moving or self.step_length_m or self.turn_rad:
            self.amplitude = self._approach(self.amplitude, 1.0, 1.0, dt)
        else:
            self.amplitude = self._approach(self.amplitude, 0.0, 1.0, dt)
        if self.amplitude >= 1.0 or not moving:
            self.step_length_m = self._approach(self.step_length_m, goal_length, p.step_length_m, dt)
            self.turn_rad = self._approach(self.turn_rad, goal_turn, p.turn_step_rad, dt)

    def _foot(self, leg_phase: float) -> tuple[float, float]:
        """Step coordinate in [-1, 1] and lift fraction of a foot whose swing starts at phase 0."""
        ground = (1.0 + self.params.double_support) / 2.0
        swing = 1.0 - ground
        if leg_phase < swing:
            u = leg_phase / swing
            return -math.cos(math.pi * u), math.sin(math.pi * u)
        return 1.0 - 2.0 * (leg_phase - swing) / ground, 0.0

    def _lateral_com_m(self) -> float:
        """Sideways centre of mass of the linear inverted pendulum whose ZMP steps between the soles.

        The ZMP moves to the right sole in the middle of the double support before the left foot
        swings, and back half a cycle later; in between the pendulum's periodic solution is
        ``y_zmp * (1 - cosh(w (t - T/2)) / cosh(w T/2))`` with ``w = sqrt(g / com_height)``.
        """
        p = self.params
        switch = (self.phase + p.double_support / 4.0) % 1.0
        side = -1.0 if switch < 0.5 else 1.0
        t = (switch % 0.5) * 2.0 * p.step_period_s
        half = p.step_period_s / 2.0
        return side * p.zmp_y_m * (1.0 - math.cosh(self._omega * (t - half)) / math.cosh(self._omega * half))

    def _targets(self) -> dict[str, tuple[tuple[float, ...], tuple[tuple[float, ...], ...]]]:
        """Each sole's pose in the torso frame: ``{side: (position, 3x3 rotation as rows)}``.

        Plain floats: the gait runs 50 times a simulated second and NumPy's per-call overhead on
        3-vectors cost more than the arithmetic.
        """
        p = self.params
        com_y = self.amplitude * self._lateral_com_m()
        lean = -math.asin(min(max(com_y / self._com_height_m, -0.5), 0.5))
        cl, sl = math.cos(lean), math.sin(lean)
        cp, sp = math.cos(p.trunk_pitch_rad), math.sin(p.trunk_pitch_rad)
        # R_torso_level = (R_x(lean) R_y(trunk pitch))^T, by rows.
        m = ((cp, sl * sp, -cl * sp), (0.0, cl, sl), (sp, -sl * cp, cl * cp))
        centre = self.hip_centre_m.tolist()
        targets = {}
        swing_start = {"l": 0.0, "r": 0.5}
        for s, sign in SIDES.items():
            step, lift = self._foot((self.phase - swing_start[s]) % 1.0)
            # The leg hangs from its hip in the leaning torso's sagittal plane down to the ground.
            hip_y, hip_z = sign * self.hip_spacing_m / 2 * cl, sign * self.hip_spacing_m / 2 * sl
            leg = (p.height_m + hip_z) / cl
            yaw = step * self.turn_rad / 2.0
            cy, sy = math.cos(yaw), math.sin(yaw)
            nx, ny = p.foot_x_m, hip_y + leg * sl
            level = (cy * nx - sy * ny + step * self.step_length_m / 2.0, sy * nx + cy * ny,
                     -p.height_m + lift * p.lift_m * self.amplitude)
            position = tuple(c + row[0] * level[0] + row[1] * level[1] + row[2] * level[2] for c, row in zip(centre, m))
            rotation = tuple((row[0] * cy + row[1] * sy, row[1] * cy - row[0] * sy, row[2]) for row in m)
            targets[s] = (position, rotation)
        return targets

    def _solve(self, q: np.ndarray) -> np.ndarray:
        q = q.copy()
        for s, (position, rotation) in self._targets().items():
            leg = self._legs[s]
            q[leg.q_index] = leg.solve(position, rotation)
        return q

    def tick(self, dt: float, gyro_rad_s=None, heading_rad: float | None = None) -> np.ndarray:
        """Advance the gait by ``dt`` seconds; joint targets in :func:`humanoid.urdf.joint_names` order.

        ``gyro_rad_s`` (the IMU's torso rates) adds the damping offsets and ``heading_rad`` (the
        IMU's heading) the heading hold; without them the walk is open loop.
        """
        if heading_rad is not None:
            if self._heading_ref_rad is None:
                self._heading_ref_rad = heading_rad
            self._heading_error_rad = _wrapped(heading_rad - self._heading_ref_rad)
        self._update_command(dt)
        if self.amplitude > 0.0:
            self.phase = (self.phase + dt / (2.0 * self.params.step_period_s)) % 1.0
        self._q = self._solve(self._q)
        targets = self.joint_targets()
        if gyro_rad_s is not None:
            offset = self.params.gyro_roll_gain * gyro_rad_s[0]
            for i in self._roll_joints:  # two scalar additions: fancy indexing cost 4-14 us here
                targets[i] += offset
        return targets

    def joint_targets(self) -> np.ndarray:
        """The latest joint targets, in :func:`humanoid.urdf.joint_names` order."""
        return self._q[self._q_index]  # a copy: fancy indexing always copies

    @property
    def trunk_pitch_rad(self) -> float:
        """Forward lean of the torso the gait assumes when standing."""
        return self.params.trunk_pitch_rad


__all__ = ["Gait", "GaitParams"]
