"""Generate the URDF of the simulated KHR-3HV from :mod:`humanoid.params`.

Every link is a box (collision and visual) whose inertia is the solid box's for the link's mass,
so pybullet stays fast and pinocchio sees the same bodies. Frames: x forward, y left, z up; all
pitch joints turn about +y, rolls about +x, yaws about +z, on both sides. Fixed frames
``l_sole``/``r_sole`` (sole centre under the ankle) and ``camera_left``/``camera_right`` (looking
along their +x, y left, z up) are links too, so both simulators report them.

``python -m humanoid.urdf OUT.urdf`` writes the default robot.
"""

from __future__ import annotations

import hashlib
import os
import sys
import tempfile
from pathlib import Path

from hfa.files import write_atomic
from humanoid.params import KHR3HV, BodyParams, check

LEG_JOINTS = ("hip_yaw", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
ARM_JOINTS = ("shoulder_pitch", "shoulder_roll", "elbow")
NECK_JOINTS = ("neck_pan", "neck_tilt")
SIDES = {"l": 1.0, "r": -1.0}


def joint_names() -> tuple[str, ...]:
    """The 18 actuated joints in URDF order: left leg, right leg, left arm, right arm, neck."""
    legs = tuple(f"{s}_{j}" for s in SIDES for j in LEG_JOINTS)
    arms = tuple(f"{s}_{j}" for s in SIDES for j in ARM_JOINTS)
    return legs + arms + NECK_JOINTS


def _v(xyz) -> str:
    return " ".join(f"{float(c):.6g}" for c in xyz)


def _box_link(name: str, mass_kg: float, size_m, centre_m=(0.0, 0.0, 0.0)) -> str:
    sx, sy, sz = size_m
    ixx = mass_kg / 12.0 * (sy * sy + sz * sz)
    iyy = mass_kg / 12.0 * (sx * sx + sz * sz)
    izz = mass_kg / 12.0 * (sx * sx + sy * sy)
    geometry = f'<geometry><box size="{_v(size_m)}"/></geometry>'
    origin = f'<origin xyz="{_v(centre_m)}" rpy="0 0 0"/>'
    return (
        f'  <link name="{name}">\n'
        f'    <inertial>{origin}<mass value="{mass_kg:.6g}"/>'
        f'<inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/></inertial>\n'
        f"    <visual>{origin}{geometry}</visual>\n"
        f"    <collision>{origin}{geometry}</collision>\n"
        f"  </link>\n"
    )


def _frame_link(name: str) -> str:
    # A massless marker; tiny inertia because pybullet gives links without <inertial> 1 kg.
    return (
        f'  <link name="{name}"><inertial><origin xyz="0 0 0"/><mass value="1e-5"/>'
        f'<inertia ixx="1e-10" ixy="0" ixz="0" iyy="1e-10" iyz="0" izz="1e-10"/></inertial></link>\n'
    )


def _joint(name, parent, child, origin_m, axis=None, limit=None) -> str:
    kind = "fixed" if axis is None else "revolute"
    text = f'  <joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
    text += f'<origin xyz="{_v(origin_m)}" rpy="0 0 0"/>'
    if axis is not None:
        lower, upper, effort, velocity = limit
        text += f'<axis xyz="{_v(axis)}"/>'
        text += f'<limit lower="{lower:.6g}" upper="{upper:.6g}" effort="{effort:.6g}" velocity="{velocity:.6g}"/>'
    return text + "</joint>\n"


def urdf_xml(params: BodyParams = KHR3HV) -> str:
    """The URDF text of the robot described by ``params``."""
    check(params)
    p = params
    limb, neck = p.limb_servo, p.neck_servo
    servo_box = (0.032, 0.03, 0.025)
    lim = p.joint_limit_rad
    limb_limit = (-lim, lim, limb.stall_torque_nm, limb.no_load_speed_rad_s)
    knee_limit = (-0.05, lim, limb.stall_torque_nm, limb.no_load_speed_rad_s)
    neck_limit = (-lim, lim, neck.stall_torque_nm, neck.no_load_speed_rad_s)
    X, Y, Z = (1, 0, 0), (0, 1, 0), (0, 0, 1)
    # Servos mounted in the torso: two hip yaws, two shoulder pitches, the neck pan.
    torso_mass = p.torso_mass_kg + 4 * limb.mass_kg + neck.mass_kg
    parts = [f'<?xml version="1.0"?>\n<robot name="khr3hv">\n', _box_link("torso", torso_mass, p.torso_size_m)]
    for s, sign in SIDES.items():
        hip = (0.0, sign * p.hip_spacing_y_m / 2, p.hip_z_m)
        thigh_box = (0.03, 0.036, p.thigh_length_m)
        shin_box = (0.03, 0.036, p.shin_length_m)
        fz = p.foot_size_m[2]
        parts += [
            _joint(f"{s}_hip_yaw", "torso", f"{s}_hip_yaw_link", hip, Z, limb_limit),
            _box_link(f"{s}_hip_yaw_link", limb.mass_kg, servo_box, (0, 0, -p.hip_yaw_to_pitch_m / 2)),
            _joint(f"{s}_hip_pitch", f"{s}_hip_yaw_link", f"{s}_thigh", (0, 0, -p.hip_yaw_to_pitch_m), Y, limb_limit),
            _box_link(f"{s}_thigh", limb.mass_kg + p.leg_bracket_mass_kg, thigh_box, (0, 0, -p.thigh_length_m / 2)),
            _joint(f"{s}_knee", f"{s}_thigh", f"{s}_shin", (0, 0, -p.thigh_length_m), Y, knee_limit),
            _box_link(f"{s}_shin", limb.mass_kg + p.leg_bracket_mass_kg, shin_box, (0, 0, -p.shin_length_m / 2)),
            _joint(f"{s}_ankle_pitch", f"{s}_shin", f"{s}_ankle_link", (0, 0, -p.shin_length_m), Y, limb_limit),
            _box_link(f"{s}_ankle_link", limb.mass_kg, servo_box),
            _joint(f"{s}_ankle_roll", f"{s}_ankle_link", f"{s}_foot", (0, 0, 0), X, limb_limit),
            _box_link(f"{s}_foot", p.foot_plate_mass_kg, p.foot_size_m,
                      (p.foot_forward_offset_m, 0, -p.ankle_height_m + fz / 2)),
            _joint(f"{s}_sole_joint", f"{s}_foot", f"{s}_sole", (0, 0, -p.ankle_height_m)),
            _frame_link(f"{s}_sole"),
        ]
    for s, sign in SIDES.items():
        shoulder = (0.0, sign * p.shoulder_y_m, p.shoulder_z_m)
        parts += [
            _joint(f"{s}_shoulder_pitch", "torso", f"{s}_shoulder_link", shoulder, Y, limb_limit),
            _box_link(f"{s}_shoulder_link", limb.mass_kg, servo_box),
            _joint(f"{s}_shoulder_roll", f"{s}_shoulder_link", f"{s}_upper_arm", (0, 0, 0), X, limb_limit),
            _box_link(f"{s}_upper_arm", limb.mass_kg + p.arm_bracket_mass_kg, (0.03, 0.03, p.upper_arm_length_m),
                      (0, 0, -p.upper_arm_length_m / 2)),
            _joint(f"{s}_elbow", f"{s}_upper_arm", f"{s}_forearm", (0, 0, -p.upper_arm_length_m), Y, limb_limit),
            _box_link(f"{s}_forearm", p.arm_bracket_mass_kg, (0.025, 0.025, p.forearm_length_m),
                      (0, 0, -p.forearm_length_m / 2)),
        ]
    hx, hy, hz = p.head_size_m
    parts += [
        _joint("neck_pan", "torso", "neck_link", (0, 0, p.torso_size_m[2] / 2), Z, neck_limit),
        _box_link("neck_link", neck.mass_kg, (0.03, 0.03, p.neck_length_m), (0, 0, p.neck_length_m / 2)),
        _joint("neck_tilt", "neck_link", "head", (0, 0, p.neck_length_m), Y, neck_limit),
        _box_link("head", p.head_board_mass_kg, p.head_size_m, (0, 0, hz / 2 - 0.01)),
        _joint("camera_left_joint", "head", "camera_left", (p.camera_forward_m, p.camera_baseline_m / 2, p.camera_up_m)),
        _frame_link("camera_left"),
        _joint("camera_right_joint", "head", "camera_right", (p.camera_forward_m, -p.camera_baseline_m / 2, p.camera_up_m)),
        _frame_link("camera_right"),
        "</robot>\n",
    ]
    return "".join(parts)


def write_urdf(path: str | os.PathLike, params: BodyParams = KHR3HV) -> Path:
    """Write the URDF atomically (temporary file, fsync, rename) and return its path."""
    return write_atomic(path, urdf_xml(params))


def urdf_path(params: BodyParams = KHR3HV) -> Path:
    """A URDF file for ``params``, generated once into the temp directory (named by its content)."""
    digest = hashlib.sha1(urdf_xml(params).encode()).hexdigest()[:12]
    path = Path(tempfile.gettempdir()) / "hfa-humanoid" / f"khr3hv-{digest}.urdf"
    if not path.exists():
        write_urdf(path, params)
    return path


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python -m humanoid.urdf OUT.urdf")
    print(write_urdf(sys.argv[1]))
