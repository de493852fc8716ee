"""The one parameter file of the simulated KHR-3HV: every length, mass and servo figure lives here.

The URDF (:mod:`humanoid.urdf`), the servo model and the gait read these values; nothing else
hard-codes a dimension. Lengths in metres, masses in kilograms, angles in radians. The kit's
published totals (about 40 cm, about 1.5 kg) are met by :func:`check`; link lengths and masses
are not published and are modelling choices (docs/humanoid.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

KG_CM_TO_NM = 0.0980665
"""1 kg·cm in N·m."""


@dataclass(frozen=True)
class ServoSpec:
    """Figures of one servo type, from its data sheet (the paper's table)."""

    name: str
    stall_torque_nm: float
    no_load_speed_rad_s: float
    mass_kg: float
    range_rad: float = math.radians(270.0)
    """Mechanical range; the ICS position units (3500..11500) span it."""
    position_units: int = 8000

    @property
    def resolution_rad(self) -> float:
        """Smallest commandable step: the range over the ICS position units."""
        return self.range_rad / self.position_units


KRS_2555HV = ServoSpec("KRS-2555HV", 14.0 * KG_CM_TO_NM, (math.pi / 3) / 0.14, 0.0415)
KRS_788HV = ServoSpec("KRS-788HV", 10.0 * KG_CM_TO_NM, (math.pi / 3) / 0.14, 0.0405)


@dataclass(frozen=True)
class BodyParams:
    """Dimensions and masses of the modified KHR-3HV (hip-yaw legs without hip roll, pan/tilt head)."""

    torso_size_m: tuple[float, float, float] = (0.075, 0.115, 0.11)
    torso_mass_kg: float = 0.50
    """Frame, RCB-4 board and battery; the servos are counted in their links."""
    hip_spacing_y_m: float = 0.054
    """Distance between the two hip-yaw axes."""
    hip_z_m: float = -0.06
    """Hip-yaw joints below the torso origin (the torso box centre)."""
    hip_yaw_to_pitch_m: float = 0.025
    """From the hip-yaw joint down to the hip-pitch axis."""
    thigh_length_m: float = 0.075
    shin_length_m: float = 0.075
    ankle_height_m: float = 0.03
    """Ankle-pitch axis above the sole."""
    foot_size_m: tuple[float, float, float] = (0.105, 0.056, 0.012)
    foot_forward_offset_m: float = 0.008
    """Foot box centre ahead of the ankle axis."""
    foot_plate_mass_kg: float = 0.03
    leg_bracket_mass_kg: float = 0.02
    """Aluminium brackets of a thigh or a shin."""
    shoulder_y_m: float = 0.0725
    shoulder_z_m: float = 0.035
    upper_arm_length_m: float = 0.06
    forearm_length_m: float = 0.07
    arm_bracket_mass_kg: float = 0.015
    neck_length_m: float = 0.03
    """From the pan joint (on top of the torso) up to the tilt axis."""
    head_size_m: tuple[float, float, float] = (0.04, 0.14, 0.05)
    head_board_mass_kg: float = 0.06
    """Surveyor SVS: two camera boards and the radio."""
    camera_baseline_m: float = 0.105
    camera_forward_m: float = 0.022
    camera_up_m: float = 0.01
    """Camera frames relative to the tilt axis."""
    limb_servo: ServoSpec = KRS_2555HV
    neck_servo: ServoSpec = KRS_788HV
    foot_friction: float = 0.9
    joint_limit_rad: float = math.radians(135.0)

    @property
    def leg_length_m(self) -> float:
        """Hip-pitch axis to sole with the leg straight."""
        return self.thigh_length_m + self.shin_length_m + self.ankle_height_m


KHR3HV = BodyParams()
"""The default robot."""


def check(params: BodyParams) -> None:
    """Refuse parameters that cannot make a body: non-positive lengths, masses or servo figures."""
    if not isinstance(params, BodyParams):
        raise TypeError(f"expected BodyParams, got {type(params).__name__}")
    positive = {"torso_mass_kg", "thigh_length_m", "shin_length_m", "ankle_height_m", "hip_spacing_y_m",
                "upper_arm_length_m", "forearm_length_m", "neck_length_m", "camera_baseline_m",
                "foot_plate_mass_kg", "head_board_mass_kg", "foot_friction"}
    for f in fields(params):
        value = getattr(params, f.name)
        if f.name.endswith("size_m") and (len(value) != 3 or min(value) <= 0):
            raise ValueError(f"BodyParams.{f.name} must be three positive lengths, got {value!r}")
        if f.name in positive and not value > 0:
            raise ValueError(f"BodyParams.{f.name} must be > 0, got {value!r}")
    for servo_field in ("limb_servo", "neck_servo"):
        servo = getattr(params, servo_field)
        if not (servo.stall_torque_nm > 0 and servo.no_load_speed_rad_s > 0 and servo.mass_kg > 0):
            raise ValueError(f"BodyParams.{servo_field} ({servo.name}) needs positive torque, speed and mass")


__all__ = ["KG_CM_TO_NM", "KHR3HV", "KRS_2555HV", "KRS_788HV", "BodyParams", "ServoSpec", "check"]
