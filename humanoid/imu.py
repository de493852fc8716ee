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

import numpy as np

GRAVITY_M_S2 = 9.81


class Imu:
    """Gyro and accelerometer readings from the torso's simulated motion.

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
        self._attitude = np.eye(3) if R_world_torso is None else np.array(R_world_torso, float)
        self.gyro_rad_s = np.zeros(3)
        self.accel_m_s2 = np.array([0.0, 0.0, GRAVITY_M_S2])
        self._accel_lowpass = self.accel_m_s2.copy()
        self._last_velocity = None

    def update(self, R_world_torso: np.ndarray, velocity_m_s: np.ndarray, angular_velocity_rad_s: np.ndarray) -> None:
        """New readings from the torso's orientation and world-frame linear and angular velocity."""
        if self._last_velocity is None:
            self._last_velocity = velocity_m_s
        accel_world = (velocity_m_s - self._last_velocity) / self.dt_s + np.array([0.0, 0.0, GRAVITY_M_S2])
        self._last_velocity = velocity_m_s
        R_torso_world = R_world_torso.T
        self.gyro_rad_s = R_torso_world @ angular_velocity_rad_s
        self.accel_m_s2 = R_torso_world @ accel_world
        if self.noise:
            self.gyro_rad_s = self.gyro_rad_s + self._rng.normal(0.0, self.gyro_noise_rad_s, 3)
            self.accel_m_s2 = self.accel_m_s2 + self._rng.normal(0.0, self.accel_noise_m_s2, 3)
        self._accel_lowpass += self._alpha * (self.accel_m_s2 - self._accel_lowpass)
        self._attitude = self._attitude @ _rotation_from_rates(self.gyro_rad_s * self.dt_s)

    @property
    def heading_rad(self) -> float:
        """Yaw of the attitude integrated from the gyros since the last reset."""
        return float(np.arctan2(self._attitude[1, 0], self._attitude[0, 0]))

    @property
    def tilt_rad(self) -> float:
        """Angle between the torso's up axis and the (low-passed) measured up direction."""
        a = self._accel_lowpass
        return float(np.arccos(np.clip(a[2] / max(np.linalg.norm(a), 1e-9), -1.0, 1.0)))

    @property
    def fallen(self) -> bool:
        """Whether the torso leans further than ``fall_tilt_rad``."""
        return self.tilt_rad > self.fall_tilt_rad


def _rotation_from_rates(rotation_vector: np.ndarray) -> np.ndarray:
    """Rodrigues: the rotation by ``rotation_vector`` (axis times angle)."""
    angle = float(np.linalg.norm(rotation_vector))
    if angle < 1e-12:
        return np.eye(3)
    x, y, z = rotation_vector / angle
    K = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * (K @ K)
