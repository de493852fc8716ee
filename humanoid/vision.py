"""The SVS stereo head's ball detector, and the features the learner gets from it.

As on the robot, the master camera reports the ball's blob and the slave is asked only when the
master does not see it (a shoulder in the way, say); the report says which camera saw it. Each
camera renders the least it can: a small window around its last sighting, rendered through an
off-centre frustum, and the full view at ``render_width_px`` only when the ball is lost or leaves
the window. Every figure is in native 640x480 pixels whatever is rendered.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hfa.features import Feature, boolean, categorical, continuous
from humanoid.blobs import largest_orange_blob
from humanoid.camera import NATIVE_HEIGHT_PX, NATIVE_WIDTH_PX, FOCAL_PX, Window, render, sphere_may_be_seen

MASTER = "left"
SLAVE = "right"
NOT_VISIBLE_X_PX = -1.0
"""``ball_x`` when no camera sees the ball (``ball_size`` is then 0): outside 0..640, so one split separates it."""
NOT_MEASURED_M = -1.0
"""``ball_distance_m`` when the two cameras do not both see the ball."""

FEATURES: tuple[Feature, ...] = (
    continuous("ball_x"),
    continuous("ball_size"),
    boolean("ball_visible"),
    categorical("camera", ("master", "slave", "none")),
)
"""ball_x: centre of the ball's bounding box, native pixels from the left edge (0..640).
ball_size: area of the bounding box in native pixels. camera: which camera saw the ball."""
STEREO_FEATURE = continuous("ball_distance_m")


@dataclass(frozen=True)
class Blob:
    """A ball sighting in native pixels: bounding box ``[u0, u1) x [v0, v1)`` and its pixel count."""

    u0: float
    v0: float
    u1: float
    v1: float
    n_pixels: float

    @property
    def x_px(self) -> float:
        """Centre of the bounding box along the image's width."""
        return (self.u0 + self.u1) / 2

    @property
    def bbox_area_px(self) -> float:
        """Pixels in the bounding box (the paper's size feature)."""
        return (self.u1 - self.u0) * (self.v1 - self.v0)


@dataclass(frozen=True)
class Sighting:
    """What the head reports for one vision frame."""

    camera: str
    blob: Blob | None
    stereo_distance_m: float | None
    n_frames: int

    def features(self, *, stereo: bool = False) -> dict:
        """The feature vector; with ``stereo`` it includes ``ball_distance_m``."""
        seen = self.blob is not None
        out = {
            "ball_x": self.blob.x_px if seen else NOT_VISIBLE_X_PX,
            "ball_size": self.blob.bbox_area_px if seen else 0.0,
            "ball_visible": seen,
            "camera": self.camera,
        }
        if stereo:
            out["ball_distance_m"] = NOT_MEASURED_M if self.stereo_distance_m is None else self.stereo_distance_m
        return out


class StereoVision:
    """Blob detection on two rendered cameras.

    Args:
        render_width_px: Width of a full-view render (4:3); the lowest that still finds the ball
            from 2 m (see ``docs/humanoid-vision.md``).
        window_px: Largest side of a window render; windows are rendered at up to native scale.
        windowed: Render a window around the last sighting first (False: always the full view).
        stereo: Also look with the slave when the master sees the ball, and report the distance.
        noise_sd: Standard deviation of additive Gaussian pixel noise, in 0..255 intensity units.
        seed: Seed of the noise.
    """

    def __init__(self, *, render_width_px: int = 96, window_px: int = 48, windowed: bool = True, stereo: bool = False, noise_sd: float = 0.0, seed=None):
        self.render_width_px = render_width_px
        self.window_px = window_px
        self.windowed = windowed
        self.stereo = stereo
        self.noise_sd = noise_sd
        self.seed = seed
        self._rng: np.random.Generator | None = None

    @property
    def features(self) -> tuple[Feature, ...]:
        """The declared features (with ``ball_distance_m`` when ``stereo``)."""
        return FEATURES + ((STEREO_FEATURE,) if self.stereo else ())

    def reset(self, seed=None) -> None:
        """Forget past sightings and reseed the noise (``seed`` overrides the constructor's)."""
        if not isinstance(self.noise_sd, (int, float)) or not 0 <= self.noise_sd <= 128:
            raise ValueError(f"noise_sd must be a number in [0, 128], got {self.noise_sd!r}")
        if not isinstance(self.window_px, int) or not 8 <= self.window_px <= NATIVE_WIDTH_PX:
            raise ValueError(f"window_px must be an int in [8, {NATIVE_WIDTH_PX}], got {self.window_px!r}")
        self._full = Window.full(self.render_width_px)
        self._rng = np.random.default_rng(self.seed if seed is None else seed)
        self._last: dict[str, Blob | None] = {MASTER: None, SLAVE: None}
        self._n_frames = 0

    def sense(self, client_id: int, camera_poses, *, orange_sphere=None) -> Sighting:
        """Look for the ball: the master first, the slave only if the master does not see it.

        Args:
            camera_poses: ``{"left": (pos, quat_wxyz), "right": ...}`` as ``Robot.camera_poses()``.
            orange_sphere: ``(centre_m, radius_m)`` of the scene's only orange object, if the
                caller (the world that built the scene) knows it. A frame whose view the sphere
                cannot reach is then not rendered: it would hold no orange pixel, so the answer
                is the same. Not used with noise, which can turn any pixel orange.
        """
        if self._rng is None:
            self.reset()
        missing = {MASTER, SLAVE} - set(camera_poses)
        if missing:
            raise ValueError(f"camera_poses: missing cameras {sorted(missing)}")
        self._n_frames = 0
        cull = orange_sphere if self.noise_sd == 0 else None
        blob = self._look(client_id, MASTER, camera_poses[MASTER], cull)
        camera, distance = "master", None
        if blob is None or self.stereo:
            slave = self._look(client_id, SLAVE, camera_poses[SLAVE], cull)
            if blob is None:
                blob, camera = slave, "slave" if slave is not None else "none"
            elif slave is not None:
                dx, dy, dz = (float(a) - float(b) for a, b in zip(camera_poses[MASTER][0], camera_poses[SLAVE][0]))
                baseline_m = math.sqrt(dx * dx + dy * dy + dz * dz)  # not np.linalg.norm: BLAS differs by CPU
                disparity_px = blob.x_px - slave.x_px
                distance = FOCAL_PX * baseline_m / disparity_px if disparity_px > 0.5 else None
        return Sighting(camera=camera, blob=blob, stereo_distance_m=distance, n_frames=self._n_frames)

    def _look(self, client_id: int, name: str, pose, cull) -> Blob | None:
        last = self._last[name]
        blob = None
        if self.windowed and last is not None:
            window = self._window_around(last)
            if window is not None:
                blob = self._detect(client_id, pose, window, cull)
        if blob is None:
            blob = self._detect(client_id, pose, self._full, cull)
        self._last[name] = blob
        return blob

    def _window_around(self, blob: Blob) -> Window | None:
        """A square window centred on ``blob`` with room for a tenth of a second's motion, rendered
        at ``window_px`` across (at least the full view's scale, at most native), or None when the
        ball is so close that the window would be most of the image."""
        side = 3 * max(blob.u1 - blob.u0, blob.v1 - blob.v0) + 64
        scale = min(1.0, max(self.window_px / side, self._full.scale))
        n_px = max(4, round(side * scale))
        side = n_px / scale
        if side >= NATIVE_HEIGHT_PX:
            return None
        u0 = min(max(blob.x_px - side / 2, 0.0), NATIVE_WIDTH_PX - side)
        v0 = min(max((blob.v0 + blob.v1) / 2 - side / 2, 0.0), NATIVE_HEIGHT_PX - side)
        return Window(u0, v0, u0 + side, v0 + side, n_px, n_px)

    def _detect(self, client_id: int, pose, window: Window, cull) -> Blob | None:
        """The largest orange blob in ``window``; None if there is none or it may extend beyond it
        (or if ``cull``, an orange sphere, cannot be in view)."""
        if cull is not None and not sphere_may_be_seen(cull[0], cull[1], pose, window):
            return None
        rgb = render(client_id, pose, window)
        self._n_frames += 1
        if self.noise_sd > 0:
            noisy = rgb + self._rng.standard_normal(rgb.shape, dtype=np.float32) * np.float32(self.noise_sd)
            rgb = np.clip(noisy, 0, 255).astype(np.uint8)
        found = largest_orange_blob(rgb)
        if found is None or window.touches_inner_edge(found.col0, found.row0, found.col1, found.row1):
            return None
        k = 1.0 / window.scale
        return Blob(
            window.u0 + found.col0 * k,
            window.v0 + found.row0 * k,
            window.u0 + found.col1 * k,
            window.v0 + found.row1 * k,
            found.n_pixels * k * k,
        )

