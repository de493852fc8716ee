"""The panel's live views: both camera images with the detected blob boxed, and rolling feature plots.

Camera images are rendered for the panel (small, at the panel's frame rate), separately from
the detector's own renders, and the box drawn is the detector's report, in native pixels scaled
to the image. Worlds without cameras (the toy) show none. Plots are uPlot charts of the last
``window_s`` seconds; a categorical feature is plotted as the index of its value.
"""

from __future__ import annotations

from collections import deque

import numpy as np

BOX_RGB = (255, 0, 255)
CAMERAS = (("left", "master"), ("right", "slave"))
"""Camera names as the robot reports them, and the role each plays for the blob detector."""


def draw_box(image: np.ndarray, box_px, *, scale: float, rgb=BOX_RGB, width_px: int = 2) -> np.ndarray:
    """``image`` with the rectangle ``(u0, v0, u1, v1)`` (native pixels, times ``scale``) drawn on it."""
    h, w = image.shape[:2]
    u0, v0, u1, v1 = (int(round(c * scale)) for c in box_px)
    u0, u1 = max(0, min(u0, w - 1)), max(0, min(u1, w))
    v0, v1 = max(0, min(v0, h - 1)), max(0, min(v1, h))
    out = image.copy()
    out[v0:v0 + width_px, u0:u1] = rgb
    out[max(v1 - width_px, 0):v1, u0:u1] = rgb
    out[v0:v1, u0:u0 + width_px] = rgb
    out[v0:v1, max(u1 - width_px, 0):u1] = rgb
    return out


class CameraViews:
    """Two images, one per camera, each with its caption below it, refreshed from a pybullet world with a stereo head.

    The caption and the box come from the same report of the detector: a camera's caption says
    "ball boxed" exactly when its image has the box drawn.
    """

    def __init__(self, server, world, *, width_px: int = 160) -> None:
        from humanoid.camera import NATIVE_WIDTH_PX, Window

        gui = server.gui
        self.server, self.world, self.window, self.scale = server, world, Window.full(width_px), width_px / NATIVE_WIDTH_PX
        blank = np.zeros((self.window.height_px, self.window.width_px, 3), np.uint8)
        self.images, self.captions = {}, {}
        for name, role in CAMERAS:
            self.images[name] = gui.add_image(blank, label=None, format="png")  # lossless: the box keeps its colour
            self.captions[name] = gui.add_markdown(caption(name, role, None))

    def update(self) -> None:
        from humanoid.camera import render

        poses = self.world.robot.camera_poses()
        sighting = self.world.sighting
        frames = {}
        for name, role in CAMERAS:
            rgb = render(self.world.client_id, poses[name], self.window)
            blob = sighting.blob if sighting.camera == role else None
            if blob is not None:
                rgb = draw_box(rgb, (blob.u0, blob.v0, blob.u1, blob.v1), scale=self.scale)
            frames[name] = (rgb, caption(name, role, blob))
        with self.server.atomic():
            for name, (rgb, text) in frames.items():
                self.images[name].image = rgb
                if self.captions[name].content != text:
                    self.captions[name].content = text


def caption(name: str, role: str, blob) -> str:
    """What a camera's image shows: the ball boxed (and where), or no ball."""
    if blob is None:
        return f"↑ {name} camera ({role}): no ball detected"
    return f"↑ {name} camera ({role}): **ball boxed** at x = {blob.x_px:.0f} px (the features come from this camera)"


def has_cameras(world) -> bool:
    """True iff ``world`` is a pybullet world with a stereo head the panel can render."""
    return hasattr(world, "client_id") and hasattr(world, "robot") and hasattr(world, "sighting")


def _y_scale(feature):
    """A categorical feature's value indices on a fixed axis; a number's range follows its data."""
    if feature.kind == "categorical":
        return {"auto": False, "range": (-0.2, len(feature.values) - 0.8)}
    return {"auto": True}


class FeaturePlots:
    """One rolling uPlot chart per feature of the world."""

    def __init__(self, gui, features, *, window_s: float = 10.0, tick_s: float = 0.1) -> None:
        import viser.uplot as uplot

        self.features = tuple(features)
        n = max(2, int(round(window_s / tick_s)))
        self.t_s: deque[float] = deque(maxlen=n)
        self.values = {f.name: deque(maxlen=n) for f in self.features}
        self.latest: dict = {}
        self.readout = gui.add_markdown("")
        self.plots = {}
        for f in self.features:
            title = f.name if f.kind != "categorical" else f"{f.name} ({', '.join(map(str, f.values))} = 0..{len(f.values) - 1})"
            self.plots[f.name] = gui.add_uplot(
                data=(np.zeros(2), np.zeros(2)),
                series=(uplot.Series(label="t (s)"), uplot.Series(label=f.name, stroke="#1c7ed6", width=2)),
                title=title, aspect=3.0, legend=uplot.Legend(show=False),
                scales={"x": uplot.Scale(time=False, auto=True), "y": _y_scale(f)},
            )

    def add(self, t_s: float, vector) -> None:
        """Record one sample of every feature at simulated time ``t_s``."""
        if self.t_s and t_s < self.t_s[-1]:  # the world was reset: start the plots afresh
            self.t_s.clear()
            for v in self.values.values():
                v.clear()
        self.t_s.append(t_s)
        self.latest = dict(vector)
        for f in self.features:
            value = vector[f.name]
            self.values[f.name].append(float(f.values.index(value)) if f.kind == "categorical" else float(value))

    def update(self) -> None:
        """Show the latest values and redraw the charts."""
        self.readout.content = " · ".join(
            f"{k} = **{v:.0f}**" if isinstance(v, float) else f"{k} = **{v}**" for k, v in self.latest.items())
        if len(self.t_s) < 2:
            return
        t = np.asarray(self.t_s)
        for name, plot in self.plots.items():
            plot.data = (t, np.asarray(self.values[name]))
