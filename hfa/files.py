"""Reading user files strictly and writing them so that nothing is ever half-written."""

from __future__ import annotations

import ctypes
import hashlib
import io
import json
import math
import os
import re
import secrets
import stat
import sys
from contextlib import contextmanager
from pathlib import Path

from hfa.errors import brief

NAME_MAX = 255
"""The longest file name (one path component, in bytes) Linux file systems allow."""
MAX_INT_DIGITS = 20
"""JSON integers with more digits are read as infinities (no field needs more, and 10**400 breaks float())."""


def check_path(path: str | os.PathLike, what: str = "path") -> Path:
    """``path`` as a :class:`Path`; ValueError names ``what`` if it is empty or holds a NUL byte."""
    text = os.fspath(path)
    if isinstance(text, bytes):
        text = os.fsdecode(text)
    if not text or "\0" in text:
        raise ValueError(f"{what}: {brief(text)} is not a usable path (empty, or holds a NUL byte)")
    return Path(text)


def sibling(path: Path, suffix: str) -> Path:
    """``path.name + suffix`` in the same folder, shortened with a digest if that name would be too long."""
    name = path.name + suffix
    if len(name.encode("utf-8", "surrogatepass")) <= NAME_MAX:
        return path.with_name(name)
    digest = hashlib.sha256(path.name.encode("utf-8", "surrogatepass")).hexdigest()[:16]
    return path.with_name(f"{path.name[:60]}.{digest}{suffix}")


def _temp_prefix(path: Path) -> str:
    digest = hashlib.sha256(path.name.encode("utf-8", "surrogatepass")).hexdigest()[:8]
    return f".{path.name[:60]}.{digest}."


_TEMP_TAIL = re.compile(r"[0-9a-f]{16}\.tmp")


def write_target(path: str | os.PathLike) -> Path:
    """Where writing ``path`` lands: its target if it is a symbolic link (written through), else itself."""
    path = Path(path)
    return Path(os.path.realpath(path)) if path.is_symlink() else path


def write_atomic(path: str | os.PathLike, data: str | bytes) -> Path:
    """Write ``data`` to ``path`` so that a crash leaves either the old file or the new one.

    The data goes to a temporary file in the same folder, is fsynced, renamed over ``path``, and the
    folder is fsynced so the rename itself survives a power cut. The file keeps its permission
    bits (a new one gets the umask's), and a symbolic link is written through, so its target is
    what changes. Returns the path written.
    """
    path = write_target(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        mode: int | None = stat.S_IMODE(os.stat(path).st_mode)
    except FileNotFoundError:
        mode = None
    tmp = path.with_name(_temp_prefix(path) + secrets.token_hex(8) + ".tmp")
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_CLOEXEC, 0o666)  # the umask applies
    try:
        with os.fdopen(fd, "wb") as f:
            if mode is not None:
                os.fchmod(f.fileno(), mode)
            f.write(data.encode("utf-8") if isinstance(data, str) else data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    dir_fd = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(dir_fd)
    finally:
        os.close(dir_fd)
    return path


def remove_stale_temporaries(path: str | os.PathLike) -> int:
    """Remove the temporary files :func:`write_atomic` left next to ``path`` when a process died
    between creating and renaming one; returns how many.

    Only call it while holding the lock that serialises every writer of ``path``: then no
    temporary file of ``path`` can belong to a write in progress.
    """
    path = write_target(path)
    prefix, removed = _temp_prefix(path), 0
    try:
        names = os.listdir(path.parent)
    except FileNotFoundError:
        return 0
    for name in names:
        if name.startswith(prefix) and _TEMP_TAIL.fullmatch(name, len(prefix)):
            try:
                os.unlink(path.parent / name)
                removed += 1
            except FileNotFoundError:
                pass
    return removed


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


def _int(text: str) -> int | float:
    # A longer integer becomes an infinity, as a too large float literal does: every numeric check
    # then refuses it naming its place, and none raises OverflowError converting it to a float.
    if len(text) > MAX_INT_DIGITS + 1:
        return -math.inf if text.startswith("-") else math.inf
    return int(text)


def _no_duplicates(pairs):
    out = {}
    for key, value in pairs:
        if key in out:
            raise ValueError(f"duplicate key {brief(key)}")
        out[key] = value
    return out


def loads_strict(text: str):
    """Parse JSON refusing what Python's parser lets through: duplicate keys, NaN, Infinity, and
    nesting too deep to parse. Numbers too large for a float (``1e400``, a 400-digit integer) are
    read as infinities, which the checks of every numeric field refuse.

    Raises ValueError (json.JSONDecodeError for malformed text) with the reason.
    """
    try:
        return json.loads(text, object_pairs_hook=_no_duplicates, parse_constant=_refuse_constant, parse_int=_int)
    except RecursionError:
        raise ValueError("the document is nested too deeply") from None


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
