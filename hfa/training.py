"""Training by demonstration: the loop shared by scripts, the demo and the teleop session.

In training mode the demonstrator's directive is what the robot does, and each directive to a new
behaviour stores examples by the paper's rule. In testing mode the learned automaton drives; a
directive given while testing is a correction: it stores the examples (marked ``correction``) and
returns to training.
"""

from __future__ import annotations

from typing import Any, Mapping

from hfa.automaton import Automaton
from hfa.errors import Error
from hfa.learners.examples import Example
from hfa.world import World


class Trainer:
    """Drive one top-level automaton in a world, in training or testing mode.

    ``bindings`` binds the automaton's parameters to targets while it is trained (a parameterised
    ``approach(target)`` is taught bound to one target, then used bound to any).
    """

    def __init__(self, automaton: Automaton, world: World, *, bindings: Mapping[str, str] | None = None) -> None:
        self.automaton = automaton
        self.world = world
        self.bindings = dict(bindings or {})
        self.mode = "training"
        automaton.start(world, self.bindings)

    def restart(self, *, bindings: Mapping[str, str] | None = None) -> None:
        """Restart the automaton in its start state (after the world was reset), optionally with
        new ``bindings``."""
        if bindings is not None:
            self.bindings = dict(bindings)
        self.automaton.stop(self.world)
        self.automaton.start(self.world, self.bindings)

    def direct(self, state: str) -> list[Example]:
        """The demonstrator asks for ``state``: store examples and switch to it."""
        auto = self.automaton
        if state not in auto.state_names:
            raise Error(f"automaton {auto.name!r} has no state {state!r}; states: {list(auto.state_names)}")
        vector = auto.observe(self.world)
        added = auto.examples.record(auto.current, state, vector, time_s=self.world.time_s, correction=self.mode == "testing")
        if self.mode == "testing":
            self.mode = "training"
        auto.switch(self.world, state)
        return added

    def test(self) -> None:
        """Fit the classifiers from the examples and let the automaton drive."""
        self.automaton.fit()
        self.mode = "testing"

    def train(self) -> None:
        """Back to training mode: the automaton stays in its current state until directed."""
        self.mode = "training"

    def step(self) -> dict[str, Any]:
        """One tick: in testing mode the automaton chooses; then the active behaviour is pulsed."""
        auto = self.automaton
        if self.mode == "testing":
            auto.pulse(self.world)
        else:
            auto.states[auto.current].behavior.pulse(self.world)
        self.world.tick()
        return {"state": auto.current, "time_s": self.world.time_s}
