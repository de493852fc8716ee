"""The panel's live views: the world's frames with their captions, and rolling feature plots.

Frames are the world's own pictures for people (:meth:`hfa.world.Views.frames`: camera images,
a top view, a grid), each with the world's caption below it, sent in one batch so that a caption
and its image always go together. A world without views shows none. Plots are uPlot charts of
the last ``window_s`` seconds; a categorical feature is plotted as the index of its value.
"""

from __future__ import annotations

from collections import deque

import numpy as np

from hfa.world import Views


class FrameViews:
    """One image per frame of the world, each with its caption below it, refreshed from the world's views."""

    def __init__(self, server, world) -> None:
        self.server, self.world = server, world
        self.images, self.captions, self._sent = {}, {}, {}
        frames, captions = world.frames(), world.captions()
        for name, image in frames.items():
            self.images[name] = server.gui.add_image(image, label=None, format="png")  # lossless: a box keeps its colour
            self.captions[name] = server.gui.add_markdown(captions.get(name, f"↑ {name}"))

    def update(self) -> None:
        frames, captions = self.world.frames(), self.world.captions()
        with self.server.atomic():
            for name, image in frames.items():
                if name not in self.images:
                    continue
                if not np.array_equal(self._sent.get(name), image):  # every send is a message to every tab
                    self.images[name].image, self._sent[name] = image, image
                text = captions.get(name, f"↑ {name}")
                if self.captions[name].content != text:
                    self.captions[name].content = text


def frame_views(server, world) -> FrameViews | None:
    """The frames of a world that offers views and has any, else None."""
    return FrameViews(server, world) if isinstance(world, Views) and world.frames() else None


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
