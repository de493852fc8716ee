"""pybullet, imported without its ``pybullet build time: ...`` banner (it tells a user nothing).

The banner is printed by pybullet's C code at import, so file descriptors 1 and 2 point at
/dev/null for the import, and C's buffers are flushed before they are given back. Every
module of the package imports pybullet from here; the first import is the one that prints.
"""

import ctypes
import os
import sys

sys.stdout.flush()
sys.stderr.flush()
_saved, _null = (os.dup(1), os.dup(2)), os.open(os.devnull, os.O_WRONLY)
os.dup2(_null, 1)
os.dup2(_null, 2)
try:
    import pybullet
finally:
    ctypes.CDLL(None).fflush(None)
    for _fd, _copy in zip((1, 2), _saved):
        os.dup2(_copy, _fd)
        os.close(_copy)
    os.close(_null)

__all__ = ["pybullet"]
