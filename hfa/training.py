"""Training by demonstration: the loop shared by scripts, the demo and the teleop session.

In training mode the demonstrator's directive is what the robot does, and each directive to a new
behaviour stores examples by the paper's rule. In testing mode the learned automaton drives; a
directive given while testing is a correction: it stores the examples (marked ``correction``) and
returns to training.
"""

from __future__ import annotations

from typing import Any, Mapping

from hfa.automaton import Automaton
from hfa.errors import Error, UnboundParameter
from hfa.learners.examples import Example
from hfa.world import World


class Trainer:
    """Drive one top-level automaton in a world, in training or testing mode.

    ``bindings`` bind the automaton's own parameters to the world's targets (``go_to(target)``
    taught with ``{"target": "key"}``); a binding to a target the world lacks is refused.
    """

    def __init__(self, automaton: Automaton, world: World, *, bindings: Mapping[str, str] | None = None) -> None:
        self.automaton = automaton
        self.world = world
        self.mode = "training"
        self.bindings = check_bindings(automaton, world, bindings)
        if world.spec is not None:  # what it learns from now on is this world's
            automaton.world = world.spec.to_dict()
        automaton.start(world, self.bindings)

    def restart(self, bindings: Mapping[str, str] | None = None) -> None:
        """Restart the automaton in its start state (after the world was reset), with new bindings if given."""
        if bindings is not None:
            self.bindings = check_bindings(self.automaton, self.world, bindings)
        self.automaton.stop(self.world)
        self.automaton.start(self.world, self.bindings)

    def direct(self, state: str, *, seen: Mapping[str, Any] | None = None) -> list[Example]:
        """The demonstrator asks for ``state``: store examples and switch to it.

        ``seen``: the world's features the demonstrator decided from (default: now); the transition example holds them.
        """
        auto = self.automaton
        if state not in auto.state_names:
            raise Error(f"automaton {auto.name!r} has no state {state!r}; states: {list(auto.state_names)}")
        vector = auto.observe(self.world)
        added = auto.examples.record(auto.current, state, vector, time_s=self.world.time_s, correction=self.mode == "testing",
                                     seen=None if seen is None else auto.observe(self.world, seen))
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


def check_bindings(automaton: Automaton, world: World, bindings: Mapping[str, str] | None) -> dict[str, str]:
    """Bindings of every parameter of ``automaton`` to a target of ``world``; UnboundParameter names what is wrong."""
    bindings = dict(bindings or {})
    extra = sorted(set(bindings) - set(automaton.parameters))
    if extra:
        raise UnboundParameter(f"automaton {automaton.name!r} has no parameters {extra}; it has {list(automaton.parameters)}")
    unbound = [p for p in automaton.parameters if p not in bindings]
    if unbound:
        raise UnboundParameter(f"automaton {automaton.name!r}: parameters {unbound} are not bound; targets: {list(world.targets)}")
    for param, target in bindings.items():
        if target not in world.targets:
            raise UnboundParameter(f"automaton {automaton.name!r}: {param}={target!r} is not a target of the world; targets: {list(world.targets)}")
    for where, target in _bound_targets(automaton):
        if target not in world.targets:
            raise UnboundParameter(f"{where} is bound to {target!r}, not a target of the world; targets: {list(world.targets)}")
    return bindings


def _bound_targets(automaton: Automaton) -> list[tuple[str, str]]:
    """Every concrete target a state or a feature of the hierarchy is bound to, with where."""
    found = []
    for name, state in automaton.states.items():
        found += [(f"automaton {automaton.name!r}, state {name!r}, parameter {p!r}", t) for p, t in state.bindings.items() if not t.startswith("$")]
        if isinstance(state.behavior, Automaton):
            found += _bound_targets(state.behavior)
    for use in automaton.feature_uses:
        found += [(f"automaton {automaton.name!r}, feature {use.key!r}", t) for t in use.bindings.values() if not t.startswith("$")]
    return found
