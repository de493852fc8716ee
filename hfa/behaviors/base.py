"""The behaviour interface: start, pulse, stop, and readable done/failed flags.

The base class owns the life cycle (binding parameters, clearing and raising flags); atomic
behaviours fill in the ``on_start``/``on_pulse``/``on_stop`` hooks, and an automaton is a
behaviour too. Flags are cleared when a behaviour is started and at the beginning of every pulse,
so a raised flag is visible to the parent from the pulse that raised it until the next one.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Mapping

from hfa.errors import Error, UnboundParameter

if TYPE_CHECKING:
    from hfa.world import World


class Behavior:
    """Base class of atomic behaviours and automata.

    Attributes:
        name: The name the library refers to this behaviour by.
        parameters: Names of the behaviour's parameters (``go_to(target)``).
    """

    name: str = ""
    parameters: tuple[str, ...] = ()

    def __init__(self) -> None:
        self._done = False
        self._failed = False
        self._running = False
        self.bindings: dict[str, str] = {}

    @property
    def done(self) -> bool:
        """True iff this behaviour raised its done flag on its last pulse."""
        return self._done

    @property
    def failed(self) -> bool:
        """True iff this behaviour raised its failed flag on its last pulse."""
        return self._failed

    @property
    def running(self) -> bool:
        """True between :meth:`start` and :meth:`stop`."""
        return self._running

    def start(self, world: "World", bindings: Mapping[str, str] | None = None) -> None:
        """Begin running, with each parameter bound to a concrete target (a running behaviour restarts)."""
        bindings = dict(bindings or {})
        unbound = [p for p in self.parameters if p not in bindings]
        if unbound:
            raise UnboundParameter(f"behaviour {self.name!r}: parameters {unbound} are not bound to targets")
        self.stop(world)  # starting a running behaviour restarts it: the old run ends first
        self.bindings = bindings
        self._done = self._failed = False
        self._running = True
        try:
            self.on_start(world)
        except BaseException:  # a start that fails leaves the behaviour marked not running (e.g. an automaton's bad bindings)
            self._running = False
            raise

    def pulse(self, world: "World") -> None:
        """Progress the behaviour by one tick."""
        if not self._running:
            raise Error(f"behaviour {self.name!r} was pulsed before it was started")
        self._done = self._failed = False
        self.on_pulse(world)

    def stop(self, world: "World") -> None:
        """Stop running (a behaviour that is not running ignores this)."""
        if self._running:
            self._running = False
            self.on_stop(world)

    def _raise_flag(self, flag: str) -> None:
        if flag == "done":
            self._done = True
        elif flag == "failed":
            self._failed = True
        else:
            raise ValueError(f"unknown flag {flag!r}; flags are 'done' and 'failed'")

    # Hooks for subclasses: each does nothing by default.
    def on_start(self, world: "World") -> None:
        """Called once when the behaviour starts."""

    def on_pulse(self, world: "World") -> None:
        """Called once per tick while the behaviour runs."""

    def on_stop(self, world: "World") -> None:
        """Called once when the behaviour stops."""

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r})"
