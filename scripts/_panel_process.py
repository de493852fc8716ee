"""Start ``python -m teleop.panel`` in a subprocess and read the address it prints (token included)."""

from __future__ import annotations

import re
import subprocess
import sys
import time
from pathlib import Path

CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 "--no-first-run"]


def start_panel(*, world: str, port: int, library: Path, journal: Path, log: Path, timeout_s: float = 120.0) -> tuple[subprocess.Popen, str, float]:
    """The panel process, the address to open, and the wall seconds from the command to that address being printed."""
    t0 = time.monotonic()
    out = open(log, "w")
    proc = subprocess.Popen([sys.executable, "-m", "teleop.panel", "--world", world, "--port", str(port), "--library", str(library),
                             "--journal", str(journal)], stdout=out, stderr=subprocess.STDOUT)
    while time.monotonic() - t0 < timeout_s:
        if proc.poll() is not None:
            raise RuntimeError(f"the panel exited with {proc.returncode}: {log.read_text()}")
        printed = re.search(r"hfa panel: open (\S+)", log.read_text())
        if printed:
            return proc, printed.group(1), time.monotonic() - t0
        time.sleep(0.1)
    proc.terminate()
    raise RuntimeError(f"the panel printed no address within {timeout_s} s")


def stop_panel(proc: subprocess.Popen) -> None:
    proc.terminate()
    proc.wait(timeout=30)
