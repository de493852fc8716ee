"""Colour-blob detection as the SVS cameras' firmware does it: threshold, label, keep the largest.

Thresholds are on RGB differences, so they hold under the renderer's shading: the ball is orange
(red well above green, green above blue); the field, the pillar and the sky are not.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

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


def orange_mask(rgb: np.ndarray) -> np.ndarray:
    """Boolean mask of the orange pixels of an ``h x w x 3`` uint8 image."""
    r, g, b = (rgb[:, :, i].astype(np.int16) for i in range(3))
    return (r >= ORANGE_MIN_RED) & (r - g >= ORANGE_MIN_RED_MINUS_GREEN) & (g - b >= ORANGE_MIN_GREEN_MINUS_BLUE)


def largest_blob(mask: np.ndarray) -> PixelBlob | None:
    """The largest 8-connected component of ``mask``, or None if it has fewer than :data:`MIN_BLOB_PIXELS`."""
    if not mask.any():
        return None
    labels, n = ndimage.label(mask, structure=np.ones((3, 3), dtype=bool))
    counts = np.bincount(labels.ravel(), minlength=n + 1)
    counts[0] = 0
    best = int(np.argmax(counts))
    if counts[best] < MIN_BLOB_PIXELS:
        return None
    rows, cols = ndimage.find_objects(labels)[best - 1]
    return PixelBlob(cols.start, rows.start, cols.stop, rows.stop, int(counts[best]))
