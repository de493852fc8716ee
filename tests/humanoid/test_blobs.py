import numpy as np
import pytest
from scipy import ndimage

from humanoid.blobs import (MIN_BLOB_PIXELS, ORANGE_MIN_GREEN_MINUS_BLUE, ORANGE_MIN_RED, ORANGE_MIN_RED_MINUS_GREEN,
                            PixelBlob, largest_orange_blob)

ORANGE = np.array([255, 115, 0], np.uint8)


def ndimage_blob(rgb):
    """The detector as it was before it was compiled: NumPy thresholds, ndimage labels, bincount, argmax."""
    r, g, b = (rgb[:, :, i].astype(np.int16) for i in range(3))
    mask = (r >= ORANGE_MIN_RED) & (r - g >= ORANGE_MIN_RED_MINUS_GREEN) & (g - b >= ORANGE_MIN_GREEN_MINUS_BLUE)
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


def test_the_compiled_detector_finds_what_ndimage_finds():
    rng = np.random.default_rng(0)
    for trial in range(3000):
        h, w = (int(v) for v in rng.integers(1, 30, 2))
        mask = rng.random((h, w)) < rng.uniform(0.0, 0.7)  # many components, ties among small ones
        rgb = np.where(mask[:, :, None], ORANGE, rng.integers(0, 256, (h, w, 3)).astype(np.uint8)).astype(np.uint8)
        if trial % 2:  # the RGB view of an RGBA image, as the renderer gives it
            rgb = np.concatenate([rgb, np.full((h, w, 1), 255, np.uint8)], axis=2)[:, :, :3]
        assert largest_orange_blob(rgb) == ndimage_blob(rgb), trial


def test_equal_blobs_go_to_the_first_in_raster_order_and_diagonals_connect():
    rgb = np.zeros((6, 8, 3), np.uint8)
    for r, c in ((1, 5), (2, 6), (4, 1), (5, 2)):  # two diagonal pairs of 2 pixels
        rgb[r, c] = ORANGE
    assert largest_orange_blob(rgb) == PixelBlob(5, 1, 7, 3, 2)


def test_a_lone_pixel_and_an_empty_image_are_no_blob():
    rgb = np.zeros((5, 5, 3), np.uint8)
    assert largest_orange_blob(rgb) is None
    rgb[2, 2] = ORANGE
    assert largest_orange_blob(rgb) is None


@pytest.mark.parametrize("image", [np.zeros((4, 4), np.uint8), np.zeros((4, 4, 3), np.float32), np.zeros((4, 4, 2), np.uint8)])
def test_other_arrays_are_refused(image):
    with pytest.raises(ValueError, match="uint8 image"):
        largest_orange_blob(image)
