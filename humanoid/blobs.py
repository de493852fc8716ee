"""Colour-blob detection as the SVS cameras' firmware does it: threshold, label, keep the largest.

Thresholds are on RGB differences, so they hold under the renderer's shading: the ball is orange
(red well above green, green above blue); the field, the pillar and the sky are not.

Threshold, 8-connected labelling and the choice of the largest component are one compiled pass
(numba) over the rendered pixels: as NumPy masks and ``scipy.ndimage.label`` with its bincount
and ``find_objects`` they cost about as much as rendering the frame (126 against 9 us for a
48x48 window, docs/humanoid-vision.md). The result is the same: the largest component, the one found first in raster order among
equal sizes (``ndimage.label`` numbers components in that order and ``argmax`` takes the first),
checked against ndimage in ``tests/humanoid/test_blobs.py``. Integer arithmetic only; ``cache=True``
keeps the compiled code in ``__pycache__`` (the first use on a machine compiles, about 1 s).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

ORANGE_MIN_RED = 110
ORANGE_MIN_RED_MINUS_GREEN = 60
ORANGE_MIN_GREEN_MINUS_BLUE = 25
MIN_BLOB_PIXELS = 2


@dataclass(frozen=True)
class PixelBlob:
    """The largest orange blob of one image, in that image's pixels (end-exclusive bounds)."""

    col0: int
    row0: int
    col1: int
    row1: int
    n_pixels: int


def largest_orange_blob(rgb: np.ndarray) -> PixelBlob | None:
    """The largest 8-connected component of the orange pixels of an ``h x w x 3`` (or RGBA) uint8
    image, or None if it has fewer than :data:`MIN_BLOB_PIXELS`."""
    if rgb.ndim != 3 or rgb.shape[2] < 3 or rgb.dtype != np.uint8:
        raise ValueError(f"expected an h x w x 3 uint8 image, got shape {rgb.shape} of {rgb.dtype}")
    n, col0, row0, col1, row1 = _largest_component(rgb, ORANGE_MIN_RED, ORANGE_MIN_RED_MINUS_GREEN, ORANGE_MIN_GREEN_MINUS_BLUE)
    if n < MIN_BLOB_PIXELS:
        return None
    return PixelBlob(col0, row0, col1, row1, n)


@njit(cache=True)
def _root(parent, i):
    while parent[i] != i:
        parent[i] = parent[parent[i]]
        i = parent[i]
    return i


@njit(cache=True)
def _largest_component(rgb, min_red, min_red_minus_green, min_green_minus_blue):
    """``(n_pixels, col0, row0, col1, row1)`` of the largest orange component (0 pixels if none).

    One raster pass gives each orange pixel the label of an orange neighbour already passed (west,
    north-west, north, north-east) and joins the labels it touches (union-find; a root is the
    smallest label, so the label order is the order in which components are first met); a second
    pass adds up each root's pixels and bounds.
    """
    h, w = rgb.shape[0], rgb.shape[1]
    labels = np.zeros((h + 1, w + 2), np.int32)  # a border row above and a column either side stay 0
    parent = np.zeros(h * w // 2 + 2, np.int32)
    n_labels = 0
    for r in range(h):
        for c in range(w):
            red, green, blue = np.int32(rgb[r, c, 0]), np.int32(rgb[r, c, 1]), np.int32(rgb[r, c, 2])
            if red < min_red or red - green < min_red_minus_green or green - blue < min_green_minus_blue:
                continue
            best = 0
            for neighbour in (labels[r + 1, c], labels[r, c], labels[r, c + 1], labels[r, c + 2]):
                if neighbour:
                    k = _root(parent, neighbour)
                    if best == 0:
                        best = k
                    elif k != best:
                        low, high = min(k, best), max(k, best)
                        parent[high] = low
                        best = low
            if best == 0:
                n_labels += 1
                if n_labels >= parent.shape[0]:
                    grown = np.zeros(2 * parent.shape[0], np.int32)
                    grown[: parent.shape[0]] = parent
                    parent = grown
                parent[n_labels] = n_labels
                best = n_labels
            labels[r + 1, c + 1] = best
    if n_labels == 0:
        return 0, 0, 0, 0, 0
    count = np.zeros(n_labels + 1, np.int64)
    col0 = np.full(n_labels + 1, w, np.int64)
    row0 = np.full(n_labels + 1, h, np.int64)
    col1 = np.zeros(n_labels + 1, np.int64)
    row1 = np.zeros(n_labels + 1, np.int64)
    for r in range(h):
        for c in range(w):
            label = labels[r + 1, c + 1]
            if label:
                k = _root(parent, label)
                count[k] += 1
                col0[k] = min(col0[k], c)
                row0[k] = min(row0[k], r)
                col1[k] = max(col1[k], c + 1)
                row1[k] = max(row1[k], r + 1)
    best = 0
    for k in range(1, n_labels + 1):
        if count[k] > count[best]:  # strictly: among equal sizes the smallest root, met first
            best = k
    return count[best], col0[best], row0[best], col1[best], row1[best]
