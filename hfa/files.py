"""Reading user files strictly and writing them so that nothing is ever half-written."""

from __future__ import annotations

import ctypes
import io
import json
import os
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path


def write_atomic(path: str | os.PathLike, data: str | bytes) -> Path:
    """Write ``data`` to ``path`` so that a crash leaves either the old file or the new one.

    The data goes to a temporary file in the same folder, is fsynced, renamed over ``path``, and the
    folder is fsynced so the rename itself survives a power cut. Returns the path.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data.encode("utf-8") if isinstance(data, str) else data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    dir_fd = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(dir_fd)
    finally:
        os.close(dir_fd)
    return path


def save_figure(fig, path: str | os.PathLike, *, dpi: int = 100) -> Path:
    """Save a matplotlib figure as a PNG, atomically, and close it; returns the path."""
    import matplotlib.pyplot as plt

    buffer = io.BytesIO()
    try:
        fig.savefig(buffer, format="png", dpi=dpi)
    finally:
        plt.close(fig)
    return write_atomic(path, buffer.getvalue())


def _refuse_constant(name: str):
    raise ValueError(f"{name} is not a number JSON allows")


def _no_duplicates(pairs):
    out = {}
    for key, value in pairs:
        if key in out:
            raise ValueError(f"duplicate key {key!r}")
        out[key] = value
    return out


def loads_strict(text: str):
    """Parse JSON refusing what Python's parser lets through: duplicate keys, NaN and Infinity.

    Raises ValueError (json.JSONDecodeError for malformed text) with the reason.
    """
    return json.loads(text, object_pairs_hook=_no_duplicates, parse_constant=_refuse_constant)


@contextmanager
def quiet_stdout():
    """Send what the simulator's C code prints on file descriptor 1 to stderr, so stdout holds only our output.

    C's stdio buffers are flushed before fd 1 is given back, so a banner printed at import (and still
    buffered, as on a pipe) goes to stderr too instead of landing after our JSON at exit.
    """
    sys.stdout.flush()
    saved = os.dup(1)
    os.dup2(2, 1)
    try:
        yield
    finally:
        sys.stdout.flush()
        ctypes.CDLL(None).fflush(None)
        os.dup2(saved, 1)
        os.close(saved)
