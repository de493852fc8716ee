"""Closed-form inverse kinematics of an in-line five-joint leg: hip yaw, hip pitch, knee, ankle pitch, ankle roll.

The KHR-3HV's legs (and many kid-size humanoids') have every joint offset along the leg's own axis
and the two ankle axes crossing, so a sole pose gives the angles directly, as RoboCup walks
compute them: the sole's yaw, pitch and roll (Z-Y-X angles) are the hip yaw, the sum of the three
pitches and the ankle roll; the ankle's position in the hip-yaw frame's sagittal plane gives the
knee by the law of cosines and then the hip pitch. With no hip roll the leg cannot move the ankle
sideways in that frame; the gait asks only for poses where it need not (a residual of about 1 mm
is dropped), so this agrees with the iterative :meth:`humanoid.kinematics.Kinematics.solve_ik` to
a few tenths of a milliradian at a few percent of its cost, which matters 50 times a simulated
second. The geometry is read from the kinematics model, and a leg of another shape is refused.
"""

from __future__ import annotations

import math

import numpy as np

from humanoid.errors import KinematicsError
from humanoid.kinematics import Kinematics
from humanoid.urdf import LEG_JOINTS

_AXES = ("z", "y", "y", "y", "x")


class LegIK:
    """Joint angles of one leg (``{side}_hip_yaw`` ... ``{side}_ankle_roll``) for a sole pose.

    Args:
        kinematics: the robot's model; poses are in its base (torso) frame.
        side: ``"l"`` or ``"r"``, the prefix of the leg's joints and of its ``{side}_sole`` frame.
    """

    def __init__(self, kinematics: Kinematics, side: str):
        model = kinematics.model
        names = [f"{side}_{j}" for j in LEG_JOINTS]
        ids = [model.getJointId(n) if model.existJointName(n) else None for n in names]
        if None in ids or not model.existFrame(f"{side}_sole"):
            raise KinematicsError(f"LegIK: the model has no {side!r} leg with joints {names} and frame {side}_sole")
        offsets = [model.jointPlacements[i].translation for i in ids[1:]]
        offsets.append(model.frames[model.getFrameId(f"{side}_sole")].placement.translation)
        rotated = [not np.allclose(model.jointPlacements[i].rotation, np.eye(3)) for i in ids]
        axes = [model.joints[i].shortname()[-1].lower() for i in ids]
        if any(rotated) or axes != list(_AXES) or any(np.abs(o[:2]).max() > 1e-9 for o in offsets) or abs(offsets[3][2]) > 1e-9:
            raise KinematicsError(f"LegIK: the {side!r} leg is not in line (axes {axes}, offsets {[o.tolist() for o in offsets]})")
        self.hip_m = tuple(float(v) for v in model.jointPlacements[ids[0]].translation)
        self.hip_yaw_to_pitch_m, self.thigh_m, self.shin_m = (-float(o[2]) for o in offsets[:3])
        self.ankle_to_sole_m = -float(offsets[4][2])
        q_index = [model.joints[i].idx_q for i in ids]
        self.q_index = np.array(q_index)
        """Where the five angles go in a configuration vector."""
        self._low = model.lowerPositionLimit[q_index].tolist()
        self._high = model.upperPositionLimit[q_index].tolist()

    def solve(self, position_m, rotation) -> list[float]:
        """The five angles (hip yaw first) putting the sole at ``position_m`` with ``rotation`` (3x3), within the joint limits.

        The knee bends forward (positive) and the sole is pitched less than 90 degrees, as in walking.
        """
        (r00, _, r02), (r10, _, r12), (r20, r21, r22) = rotation.tolist() if isinstance(rotation, np.ndarray) else rotation
        yaw = math.atan2(r10, r00)
        pitch = math.atan2(-r20, math.hypot(r21, r22))
        roll = math.atan2(r21, r22)
        h, (hx, hy, hz) = self.ankle_to_sole_m, self.hip_m
        px, py, pz = (float(v) for v in position_m)
        # The ankle, relative to the hip-pitch axis, in the hip-yaw frame's sagittal (x-z) plane.
        dx, dy, dz = px + h * r02 - hx, py + h * r12 - hy, pz + h * r22 - (hz - self.hip_yaw_to_pitch_m)
        forward = math.cos(yaw) * dx + math.sin(yaw) * dy
        l1, l2 = self.thigh_m, self.shin_m
        cos_knee = (forward * forward + dz * dz - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
        knee = math.acos(min(max(cos_knee, -1.0), 1.0))
        hip_pitch = math.atan2(-forward, -dz) - math.atan2(l2 * math.sin(knee), l1 + l2 * math.cos(knee))
        angles = (yaw, hip_pitch, knee, pitch - hip_pitch - knee, roll)
        return [min(max(a, lo), hi) for a, lo, hi in zip(angles, self._low, self._high)]
