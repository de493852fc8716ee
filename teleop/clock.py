"""A real-time clock for a person at the panel: ticks a session at the world's pace from a thread.

Scripts call :meth:`teleop.session.Session.step` directly, as fast as the machine goes; a person
needs simulated time to pass as wall time does. If a tick takes longer than ``tick_s`` the clock
falls behind and does not try to catch up in a burst (a person would see the robot jump).
"""

from __future__ import annotations

import threading
import time

from teleop.session import Session


class RealtimeClock:
    """Step ``session`` every ``tick_s / speed`` wall seconds between :meth:`start` and :meth:`stop`.

    Args:
        session: The session to tick.
        speed: Simulated seconds per wall second (1: real time).
    """

    def __init__(self, session: Session, *, speed: float = 1.0) -> None:
        if isinstance(speed, bool) or not isinstance(speed, (int, float)) or not 0 < speed <= 100:
            raise ValueError(f"speed must be a number in (0, 100], got {speed!r}")
        self.session = session
        self.speed = speed
        self.error: BaseException | None = None
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    @property
    def running(self) -> bool:
        """True while the clock's thread ticks."""
        return self._thread is not None and self._thread.is_alive()

    def start(self) -> None:
        """Start ticking (no-op if already running)."""
        if self.running:
            return
        self._stop.clear()
        self.error = None
        self._thread = threading.Thread(target=self._loop, name="teleop-clock", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        """Stop ticking and wait for the thread; safe to call twice."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
            self._thread = None

    def _loop(self) -> None:
        period_s = self.session.tick_s / self.speed
        due = time.monotonic()
        while not self._stop.is_set():
            try:
                self.session.step()
            except BaseException as exc:  # kept for the GUI to show; the clock stops
                self.error = exc
                return
            due = max(due + period_s, time.monotonic())
            self._stop.wait(max(0.0, due - time.monotonic()))
