"""Shaping policies (Ch. 3.4, §4.3-4.4): the order in which modules learn, and under which trainer.

A policy is a sequence of :class:`Phase`. Each phase names the modules that learn (the others are
frozen: they perform but do not learn, L207), whether they get the global reinforcement
(*holistic* shaping: one verdict on the whole behaviour for every module, L207) or their own
(*modular* shaping: each module its own trainer), and whether the architecture drives or each
learning basic module drives a world of its own (basic modules "can be trained in parallel",
L207, L377). A phase lasts a fixed number of cycles, or until a :class:`SteadyStateMonitor` says
performance has levelled off (L221), with the cycle count as a cap.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

from shaping.architectures import Architecture


class SteadyStateMonitor:
    """Detects that performance "has not significantly changed in the last k cycles" (L221).

    The book gives neither k nor the test (notes C.2 #13); here: the fraction of correct moves in
    the last ``window`` cycles differs from that of the ``window`` cycles before by less than
    ``tolerance``.

    Args:
        window: k, in cycles (>= 1).
        tolerance: Largest change of P that still counts as steady (in (0, 1)).
    """

    def __init__(self, *, window: int = 1000, tolerance: float = 0.01) -> None:
        if not isinstance(window, int) or isinstance(window, bool) or window < 1:
            raise ValueError(f"SteadyStateMonitor: window={window!r} must be an integer >= 1")
        if not 0 < tolerance < 1:
            raise ValueError(f"SteadyStateMonitor: tolerance={tolerance!r} must be in (0, 1)")
        self.window = window
        self.tolerance = tolerance
        self.reset()

    def reset(self) -> None:
        self._recent: deque[bool] = deque()
        self._older: deque[bool] = deque()
        self._n_recent = self._n_older = 0

    def update(self, correct: bool) -> bool:
        """Record one move; True once the last two windows' P differ by less than the tolerance."""
        self._recent.append(bool(correct))
        self._n_recent += bool(correct)
        if len(self._recent) > self.window:
            moved = self._recent.popleft()
            self._n_recent -= moved
            self._older.append(moved)
            self._n_older += moved
            if len(self._older) > self.window:
                self._n_older -= self._older.popleft()
        if len(self._older) < self.window:
            return False
        return abs(self._n_recent - self._n_older) / self.window < self.tolerance


@dataclass(frozen=True)
class Phase:
    """One phase of a shaping policy.

    Attributes:
        name: Label of the phase (in results and plots).
        learning: Modules that learn; every other module is frozen.
        reinforcement: ``"global"`` (holistic) or ``"own"`` (modular).
        drive: ``"architecture"`` (the whole architecture acts) or ``"alone"`` (each learning
            basic module drives its own copy of the world, one after the other).
        cycles: Length of the phase (per module when ``drive="alone"``); the cap with a monitor.
        until_steady: End the phase early when performance is steady.
        credit: Under global reinforcement, ``"chain"`` rewards the modules on the executed
            chain only (notes C.2 #16); ``"all"`` gives it to every learning module, as L207
            words holistic shaping.
    """

    name: str
    learning: tuple[str, ...]
    reinforcement: str
    drive: str
    cycles: int
    until_steady: SteadyStateMonitor | None = None
    credit: str = "chain"

    def __post_init__(self) -> None:
        if self.credit not in ("chain", "all"):
            raise ValueError(f"phase {self.name!r}: credit={self.credit!r} must be 'chain' or 'all'")
        if self.reinforcement not in ("global", "own"):
            raise ValueError(f"phase {self.name!r}: reinforcement={self.reinforcement!r} must be 'global' or 'own'")
        if self.drive not in ("architecture", "alone"):
            raise ValueError(f"phase {self.name!r}: drive={self.drive!r} must be 'architecture' or 'alone'")
        if not isinstance(self.cycles, int) or self.cycles < 1:
            raise ValueError(f"phase {self.name!r}: cycles={self.cycles!r} must be a positive integer")
        if not self.learning:
            raise ValueError(f"phase {self.name!r}: no module learns")


def holistic(architecture: Architecture, cycles: int, *, until_steady: SteadyStateMonitor | None = None,
             credit: str = "chain") -> tuple[Phase, ...]:
    """Every module learns at once from the global reinforcement (L207)."""
    return (Phase("holistic", tuple(architecture.order), "global", "architecture", cycles, until_steady, credit),)


def modular(architecture: Architecture, *, basic_cycles: int, switch_cycles: int, final_cycles: int = 0,
            three_phase: bool = False, until_steady: SteadyStateMonitor | None = None) -> tuple[Phase, ...]:
    """Basic modules first, each on its own; then, with them frozen, the switches; then optionally all.

    Args:
        basic_cycles: Cycles each basic module trains alone.
        switch_cycles: Cycles of coordinator training (per level with ``three_phase``).
        final_cycles: Cycles with every module learning its own trainer (0: no such phase; L209).
        three_phase: Train one switch level at a time (SW1, then SW2) instead of all switches
            together: the book's three-phase vs two-phase policy (L412).
        until_steady: A monitor ending each phase early (a fresh state per phase).
    """
    def monitor() -> SteadyStateMonitor | None:
        return None if until_steady is None else SteadyStateMonitor(window=until_steady.window, tolerance=until_steady.tolerance)

    phases = [Phase("basic", architecture.basic, "own", "alone", basic_cycles, monitor())]
    switches = architecture.switches
    if three_phase:
        for level in sorted({architecture.levels[s] for s in switches}):
            group = tuple(s for s in switches if architecture.levels[s] == level)
            phases.append(Phase("switch-" + "+".join(group), group, "own", "architecture", switch_cycles, monitor()))
    elif switches:
        phases.append(Phase("switches", switches, "own", "architecture", switch_cycles, monitor()))
    if final_cycles:
        phases.append(Phase("all", tuple(architecture.order), "own", "architecture", final_cycles, monitor()))
    return tuple(phases)
