"""An IMU like the robot's: gyros and accelerometers on the torso, and fall detection from them.

The real robot has two single-axis KRG-3 gyros and two dual-axis RAS-2 accelerometers; the model
reports all three axes of each in the torso frame (x forward, y left, z up). The accelerometer
measures specific force (standing still it reads +9.81 m/s^2 along the torso's up axis). The
torso's tilt is estimated from the low-passed accelerometer, so a fall is what the robot itself
could tell, not ground truth. The heading is the yaw of the attitude integrated from the gyros
from the pose given at reset (integrating the body-frame yaw rate alone would drift as the walking
torso rocks).
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

GRAVITY_M_S2 = 9.81


class Imu:
    """Gyro and accelerometer readings from the torso's simulated motion.

    It updates every physics step, so it works on plain floats: NumPy's per-call overhead on
    3-vectors cost more than the arithmetic.

    Args:
        dt_s: time between updates.
        noise: add white noise of ``gyro_noise_rad_s`` and ``accel_noise_m_s2``.
        rng: generator for that noise.
        tilt_filter_s: time constant of the accelerometer low-pass used for tilt.
        fall_tilt_rad: tilt above which the robot counts as fallen.
    """

    def __init__(self, *, dt_s: float, noise: bool = False, rng: np.random.Generator | None = None,
                 gyro_noise_rad_s: float = 0.02, accel_noise_m_s2: float = 0.1,
                 tilt_filter_s: float = 0.1, fall_tilt_rad: float = 1.0):
        if dt_s <= 0 or tilt_filter_s <= 0 or not 0 < fall_tilt_rad < np.pi:
            raise ValueError("Imu: dt_s and tilt_filter_s must be > 0 and fall_tilt_rad in (0, pi)")
        self.dt_s = dt_s
        self.noise = noise
        self._rng = rng if rng is not None else np.random.default_rng(0)
        self.gyro_noise_rad_s = gyro_noise_rad_s
        self.accel_noise_m_s2 = accel_noise_m_s2
        self._alpha = dt_s / (tilt_filter_s + dt_s)
        self.fall_tilt_rad = fall_tilt_rad
        self.reset()

    def reset(self, R_world_torso: np.ndarray | None = None) -> None:
        """Back to standing still; the attitude integration starts from ``R_world_torso`` (default upright)."""
        attitude = np.eye(3) if R_world_torso is None else np.asarray(R_world_torso, float)
        self._attitude = [float(v) for v in attitude.ravel()]
        self._gyro = (0.0, 0.0, 0.0)
        self._accel = (0.0, 0.0, GRAVITY_M_S2)
        self._accel_lowpass = list(self._accel)
        self._last_velocity: Sequence[float] | None = None

    @property
    def gyro_rad_s(self) -> np.ndarray:
        """Angular rates about the torso's x, y, z axes."""
        return np.array(self._gyro)

    @property
    def accel_m_s2(self) -> np.ndarray:
        """Specific force along the torso's x, y, z axes."""
        return np.array(self._accel)

    def update(self, R_world_torso: Sequence[Sequence[float]], velocity_m_s: Sequence[float],
               angular_velocity_rad_s: Sequence[float]) -> None:
        """New readings from the torso's orientation (3x3, rows) and world-frame linear and angular velocity."""
        (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = R_world_torso
        vx, vy, vz = velocity_m_s
        lx, ly, lz = velocity_m_s if self._last_velocity is None else self._last_velocity
        self._last_velocity = velocity_m_s
        dt = self.dt_s
        ax, ay, az = (vx - lx) / dt, (vy - ly) / dt, (vz - lz) / dt + GRAVITY_M_S2
        wx, wy, wz = angular_velocity_rad_s
        # Torso frame = R_world_torso transposed times the world vector.
        gyro = (r00 * wx + r10 * wy + r20 * wz, r01 * wx + r11 * wy + r21 * wz, r02 * wx + r12 * wy + r22 * wz)
        accel = (r00 * ax + r10 * ay + r20 * az, r01 * ax + r11 * ay + r21 * az, r02 * ax + r12 * ay + r22 * az)
        if self.noise:
            gyro_noise = self._rng.normal(0.0, self.gyro_noise_rad_s, 3).tolist()
            accel_noise = self._rng.normal(0.0, self.accel_noise_m_s2, 3).tolist()
            gyro = tuple(g + n for g, n in zip(gyro, gyro_noise))
            accel = tuple(a + n for a, n in zip(accel, accel_noise))
        self._gyro, self._accel = gyro, accel
        lowpass, alpha = self._accel_lowpass, self._alpha
        for i in range(3):
            lowpass[i] += alpha * (accel[i] - lowpass[i])
        self._attitude = _rotate(self._attitude, gyro[0] * dt, gyro[1] * dt, gyro[2] * dt)

    @property
    def heading_rad(self) -> float:
        """Yaw of the attitude integrated from the gyros since the last reset."""
        return math.atan2(self._attitude[3], self._attitude[0])

    @property
    def tilt_rad(self) -> float:
        """Angle between the torso's up axis and the (low-passed) measured up direction."""
        x, y, z = self._accel_lowpass
        return math.acos(min(max(z / max(math.sqrt(x * x + y * y + z * z), 1e-9), -1.0), 1.0))

    @property
    def fallen(self) -> bool:
        """Whether the torso leans further than ``fall_tilt_rad``."""
        return self.tilt_rad > self.fall_tilt_rad


def _rotate(attitude: list[float], rx: float, ry: float, rz: float) -> list[float]:
    """``attitude`` (3x3, row-major) times the rotation by the vector (rx, ry, rz) (Rodrigues)."""
    angle = math.sqrt(rx * rx + ry * ry + rz * rz)
    if angle < 1e-12:
        return attitude
    x, y, z = rx / angle, ry / angle, rz / angle
    s, c = math.sin(angle), 1.0 - math.cos(angle)
    d0, d1, d2 = 1.0 - c * (y * y + z * z), c * x * y - s * z, c * x * z + s * y
    d3, d4, d5 = c * x * y + s * z, 1.0 - c * (x * x + z * z), c * y * z - s * x
    d6, d7, d8 = c * x * z - s * y, c * y * z + s * x, 1.0 - c * (x * x + y * y)
    a0, a1, a2, a3, a4, a5, a6, a7, a8 = attitude
    # The product written out: a comprehension over the indices took 2.5 times as long.
    return [a0 * d0 + a1 * d3 + a2 * d6, a0 * d1 + a1 * d4 + a2 * d7, a0 * d2 + a1 * d5 + a2 * d8,
            a3 * d0 + a4 * d3 + a5 * d6, a3 * d1 + a4 * d4 + a5 * d7, a3 * d2 + a4 * d5 + a5 * d8,
            a6 * d0 + a7 * d3 + a8 * d6, a6 * d1 + a7 * d4 + a8 * d7, a6 * d2 + a7 * d5 + a8 * d8]
