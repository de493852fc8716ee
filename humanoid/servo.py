"""Servo model of the KRS-2555HV / KRS-788HV position servos and the RCB-4 serial link.

Each servo is a position servo whose motor follows the DC torque-speed line: while it drives in
the direction it moves it gives at most ``stall * (1 - |speed| / no_load_speed)``; braking it
gives up to the stall torque. Its controller is proportional: it asks for the speed
``stiffness * error`` (clipped to the no-load speed), with no drive inside the deadband, and
targets are rounded to the servo's position resolution. In pybullet the servo is a
``VELOCITY_CONTROL`` motor (solved implicitly, so stiff servos on light links stay stable) whose
target speed is that request and whose force limit is the torque-speed line at the current speed.

Targets reach the servos only through :class:`SerialLink`: one multi-servo frame at a time, each
arriving one frame-time after it was sent. Optional target noise and lesions (dead, weak or
offset servos) are off by default.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np

from humanoid.params import ServoSpec


@dataclass(frozen=True)
class SerialLink:
    """The host → RCB-4 serial link: 115200 bps, 8N1.

    Frame assumed (RCB-4 multi-servo position command): size byte, command byte, 5-byte servo
    selection mask, speed byte, 2 bytes per servo, checksum byte; then the RCB-4's 4-byte
    acknowledgement (size, command, ACK, checksum) before the next frame may be sent.
    """

    baud: int = 115200
    bits_per_byte: int = 10
    n_servos: int = 18
    header_bytes: int = 8
    """Size, command, five mask bytes, speed."""
    bytes_per_servo: int = 2
    checksum_bytes: int = 1
    reply_bytes: int = 4

    @property
    def bytes_per_s(self) -> float:
        """Bytes the line carries per second (11520 at 115200 bps, 8N1)."""
        return self.baud / self.bits_per_byte

    @property
    def frame_bytes(self) -> int:
        """Bytes of one position frame to every servo."""
        return self.header_bytes + self.bytes_per_servo * self.n_servos + self.checksum_bytes

    @property
    def latency_s(self) -> float:
        """From the first byte sent to the servos having the new targets: the frame's transmission."""
        return self.frame_bytes / self.bytes_per_s

    @property
    def frame_period_s(self) -> float:
        """Shortest time between frames: the frame plus its acknowledgement."""
        return (self.frame_bytes + self.reply_bytes) / self.bytes_per_s

    @property
    def max_rate_hz(self) -> float:
        """Most position frames per second the link allows."""
        return 1.0 / self.frame_period_s


@dataclass(frozen=True)
class Lesion:
    """A damaged servo: ``dead`` (limp, no torque), weak (``torque_scale`` < 1) or ``offset_rad``."""

    dead: bool = False
    torque_scale: float = 1.0
    offset_rad: float = 0.0

    def __post_init__(self) -> None:
        if not 0.0 <= self.torque_scale <= 1.0:
            raise ValueError(f"Lesion.torque_scale must be in [0, 1], got {self.torque_scale!r}")


class ServoBank:
    """The robot's servos, in one pybullet body, driven by latched position targets.

    Args:
        client_id: pybullet physics client.
        body_id: the robot's body in that client.
        joint_indices: pybullet joint index of each servo.
        names: joint name of each servo (for lesions and error messages).
        specs: servo type of each servo.
        stiffness_1_s: proportional gain, requested speed per radian of error (one or per servo).
        deadband_rad: no drive while the error is smaller (one or per servo).
        resolution_rad: position step (default: each servo's ICS resolution).
        noise_rad: standard deviation of Gaussian noise added to each new target (0: off).
        lesions: joint name → :class:`Lesion`.
        rng: generator for the noise.
    """

    def __init__(self, client_id: int, body_id: int, joint_indices: Sequence[int], names: Sequence[str],
                 specs: Sequence[ServoSpec], *, stiffness_1_s=60.0, deadband_rad=None, resolution_rad=None,
                 noise_rad: float = 0.0, lesions: Mapping[str, Lesion] | None = None,
                 rng: np.random.Generator | None = None):
        from humanoid._pybullet import pybullet as p

        n = len(joint_indices)
        if not (len(names) == len(specs) == n):
            raise ValueError(f"ServoBank: {n} joints, {len(names)} names and {len(specs)} specs differ")
        self._p, self.client_id, self.body_id = p, client_id, body_id
        self.joint_indices = list(joint_indices)
        self.names = tuple(names)
        self.stall_torque_nm = np.array([s.stall_torque_nm for s in specs])
        self.no_load_speed_rad_s = np.array([s.no_load_speed_rad_s for s in specs])
        resolution = [s.resolution_rad for s in specs] if resolution_rad is None else resolution_rad
        self.resolution_rad = np.broadcast_to(np.asarray(resolution, float), (n,)).copy()
        deadband = 2 * self.resolution_rad if deadband_rad is None else deadband_rad
        self.deadband_rad = np.broadcast_to(np.asarray(deadband, float), (n,)).copy()
        self.stiffness_1_s = np.broadcast_to(np.asarray(stiffness_1_s, float), (n,)).copy()
        if np.any(self.stiffness_1_s <= 0) or np.any(self.resolution_rad <= 0) or np.any(self.deadband_rad < 0):
            raise ValueError("ServoBank: stiffness and resolution must be > 0 and deadband >= 0")
        if noise_rad < 0:
            raise ValueError(f"ServoBank: noise_rad must be >= 0, got {noise_rad!r}")
        self.noise_rad = float(noise_rad)
        self._rng = rng if rng is not None else np.random.default_rng(0)
        self.torque_scale = np.ones(n)
        self.offset_rad = np.zeros(n)
        for name, lesion in (lesions or {}).items():
            if name not in self.names:
                raise ValueError(f"lesion on unknown servo {name!r}; servos: {list(self.names)}")
            if not isinstance(lesion, Lesion):
                raise TypeError(f"lesion for {name!r} must be a Lesion, got {type(lesion).__name__}")
            i = self.names.index(name)
            self.torque_scale[i] = 0.0 if lesion.dead else lesion.torque_scale
            self.offset_rad[i] = lesion.offset_rad
        self.targets_rad = np.zeros(n)
        self._targets = self.targets_rad.tolist()
        # Per servo, what apply() reads every physics step; the arrays above are the bank's settings,
        # fixed once it is built.
        self._constants = list(zip(self.offset_rad.tolist(), self.deadband_rad.tolist(), self.stiffness_1_s.tolist(),
                                   self.no_load_speed_rad_s.tolist(), self.stall_torque_nm.tolist(),
                                   self.torque_scale.tolist()))

    def set_targets(self, targets_rad) -> None:
        """Latch new position targets (what a frame from the RCB-4 delivers)."""
        targets = np.asarray(targets_rad, float)
        if targets.shape != self.targets_rad.shape:
            raise ValueError(f"expected {self.targets_rad.shape[0]} targets, got shape {targets.shape}")
        if self.noise_rad:
            targets = targets + self._rng.normal(0.0, self.noise_rad, targets.shape)
        self.targets_rad = np.round(targets / self.resolution_rad) * self.resolution_rad
        self._targets = self.targets_rad.tolist()

    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Joint positions (rad) and speeds (rad/s) of every servo, from the simulator."""
        states = self._p.getJointStates(self.body_id, self.joint_indices, physicsClientId=self.client_id)
        return np.array([s[0] for s in states]), np.array([s[1] for s in states])

    def apply(self) -> None:
        """Set this physics step's motor commands from the latched targets and the joint state.

        Plain Python over the servos: with 18 of them it costs half of the same arithmetic in
        NumPy, whose per-call overhead dominates arrays this small, and it runs every physics step.
        """
        states = self._p.getJointStates(self.body_id, self.joint_indices, physicsClientId=self.client_id)
        requests, forces = [], []
        for (q, speed, _, _), target, (offset, deadband, stiffness, w0, stall, scale) in zip(
                states, self._targets, self._constants):
            error = target + offset - q
            request = 0.0 if abs(error) < deadband else min(max(stiffness * error, -w0), w0)
            torque_nm = stall * max(1.0 - abs(speed) / w0, 0.0) if request * speed > 0 else stall
            requests.append(request)
            forces.append(torque_nm * scale)
        self._p.setJointMotorControlArray(
            self.body_id, self.joint_indices, self._p.VELOCITY_CONTROL,
            targetVelocities=requests, forces=forces, physicsClientId=self.client_id)

    def applied_torque_nm(self) -> np.ndarray:
        """Torque each motor applied in the last physics step."""
        states = self._p.getJointStates(self.body_id, self.joint_indices, physicsClientId=self.client_id)
        return np.array([s[3] for s in states])

