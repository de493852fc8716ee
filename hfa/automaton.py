"""The hierarchical finite-state automaton: a Moore machine whose states run behaviours.

Semantics (HFA paper, section IV.A): exactly one state is active; ``start`` is the start state and
idles; starting the automaton resets it to ``start``. Each pulse queries the transition function
for the next state, and on a change stops the old state's behaviour and starts the new one, then
pulses the active behaviour. The flag states ``done`` and ``failed`` raise the automaton's flag and
jump to ``start`` in the same tick. The automatic features ``done`` and ``failed`` tell whether the
active state's behaviour is an automaton that raised that flag on its last pulse.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Iterable, Mapping, Sequence

from hfa.behaviors.atomic import Idle
from hfa.behaviors.base import Behavior
from hfa.errors import DefinitionError, Error, FeatureError, RecursionRefused, UnboundParameter, brief
from hfa.features import DONE, FAILED, Feature
from hfa.learners.encoding import Encoder
from hfa.learners.examples import ExampleSet
from hfa.learners.transition import TransitionLearner

START = "start"
FLAGS = ("done", "failed")
RESERVED = (START, *FLAGS)


@dataclass(frozen=True)
class State:
    """A state's behaviour and how the behaviour's parameters are bound.

    ``bindings`` maps each parameter of the behaviour to a target (``"ball"``) or to a parameter
    of the enclosing automaton, written ``"$name"``.
    """

    behavior: Behavior
    bindings: Mapping[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class FeatureUse:
    """A feature as an automaton uses it: with its parameters bound, under a stable key."""

    feature: Feature
    bindings: Mapping[str, str] = field(default_factory=dict)

    @property
    def key(self) -> str:
        """``name``, or ``name(p=target,...)`` for a parameterised feature."""
        if not self.feature.parameters:
            return self.feature.name
        bound = ",".join(f"{p}={self.bindings.get(p, '?')}" for p in self.feature.parameters)
        return f"{self.feature.name}({bound})"


def _resolve(bindings: Mapping[str, str], own: Mapping[str, str], where: str) -> dict[str, str]:
    out = {}
    for param, target in bindings.items():
        if target.startswith("$"):
            if target[1:] not in own:
                raise UnboundParameter(f"{where}: parameter {param!r} is bound to {target!r}, which is not bound")
            out[param] = own[target[1:]]
        else:
            out[param] = target
    return out


class Automaton(Behavior):
    """A learned Moore machine over behaviours.

    Args:
        name: Name of the automaton (unique in a library).
        states: Behaviours by state name; a value is a :class:`Behavior` or a :class:`State`.
            ``start``, ``done`` and ``failed`` are added automatically and are reserved.
        features: Features the transition function may use (a :class:`Feature`, or a
            :class:`FeatureUse` for a parameterised one). ``done``/``failed`` are always added.
        parameters: The automaton's own parameters, which states and features may bind to.
        learner: The transition learner (default: per-state decision trees, argmax).

    Raises:
        RecursionRefused: if a state's behaviour has this automaton among its descendants.
    """

    def __init__(self, name: str, states: Mapping[str, Behavior | State], features: Sequence[Feature | FeatureUse] = (),
                 *, parameters: Sequence[str] = (), learner: TransitionLearner | None = None) -> None:
        super().__init__()
        if not isinstance(name, str) or not name:
            raise DefinitionError(f"automaton name must be a non-empty string, got {brief(name)}")
        self.name = name
        self.parameters = tuple(parameters)
        self.library_version: str | None = None
        """Digest of the library entry this automaton was loaded from or last saved as (None: built
        here). :meth:`hfa.library.Library.save` compares it with the file's entry to detect a lost update."""
        self.world: dict[str, Any] | None = None
        """The world it was taught in, as the registry names it (``{"id", "params"}``; None: not a
        registered world, or unknown). Set by :class:`hfa.training.Trainer`, kept by the library."""
        self.states: dict[str, State] = {START: State(Idle())}
        self._below: tuple[int, frozenset[str]] | None = None
        self._constructing = True
        for state_name, behavior in states.items():
            self.add_state(state_name, behavior)
        self._constructing = False
        uses = [f if isinstance(f, FeatureUse) else FeatureUse(f) for f in features]
        for u in uses:
            for param, target in u.bindings.items():
                if param not in u.feature.parameters:
                    raise DefinitionError(f"automaton {brief(name)}: feature {brief(u.feature.name)} binds unknown parameter {brief(param)}")
                if target.startswith("$") and target[1:] not in self.parameters:
                    raise DefinitionError(f"automaton {brief(name)}: feature {brief(u.feature.name)} binds {brief(param)} to {brief(target)}, "
                                          f"not a parameter of {brief(name)}")
        keys = [u.key for u in uses]
        if len(set(keys)) != len(keys) or set(keys) & set(FLAGS):
            raise DefinitionError(f"automaton {brief(name)}: feature keys must be unique and not 'done'/'failed', got {brief(keys)}")
        self.feature_uses = tuple(uses) + (FeatureUse(DONE), FeatureUse(FAILED))
        self._features = tuple(Feature(u.key, u.feature.kind, u.feature.values, u.feature.period) for u in self.feature_uses)
        self.encoder = Encoder([(u.key, u.feature) for u in self.feature_uses])
        self.learner = learner if learner is not None else TransitionLearner()
        self.examples = ExampleSet()
        self.current = START
        self._fitted = False

    # -- structure -------------------------------------------------------------------------
    def add_state(self, name: str, behavior: Behavior | State) -> None:
        """Add a state; validates before changing anything."""
        state = behavior if isinstance(behavior, State) else State(behavior)
        if not isinstance(name, str) or not name or name in RESERVED:
            raise DefinitionError(f"automaton {brief(self.name)}: state name {brief(name)} is empty or reserved ({', '.join(RESERVED)})")
        if name in self.states:
            raise DefinitionError(f"automaton {brief(self.name)}: state {brief(name)} already exists")
        if not isinstance(state.behavior, Behavior):
            raise TypeError(f"automaton {brief(self.name)}: state {brief(name)} needs a Behavior, got {type(state.behavior).__name__}")
        # While this automaton is being constructed nothing contains it yet, so only a descendant
        # with its name can close a cycle: the cached name sets answer that without a walk.
        below = state.behavior.automata_below() if isinstance(state.behavior, Automaton) else frozenset()
        cycle = find_cycle(state.behavior, self) if not self._constructing or self.name in below else None
        if cycle:
            raise RecursionRefused(f"state {brief(name)} would make {brief(self.name)} its own descendant: {' -> '.join(cycle)}")
        for param, target in state.bindings.items():
            if param not in state.behavior.parameters:
                raise DefinitionError(f"automaton {brief(self.name)}: state {brief(name)} binds unknown parameter {brief(param)}")
            if target.startswith("$") and target[1:] not in self.parameters:
                raise DefinitionError(f"automaton {brief(self.name)}: state {brief(name)} binds {brief(param)} to {brief(target)}, "
                                      f"not a parameter of {brief(self.name)}")
        self.states[name] = state
        if not self._constructing:  # this automaton may be inside others: their cached name sets are stale
            Automaton._generation += 1
        self._below = None

    @property
    def state_names(self) -> tuple[str, ...]:
        """Every state the transition function may choose: start, the behaviours' states, the flags."""
        return (*self.states, *FLAGS)

    @property
    def features(self) -> tuple[Feature, ...]:
        """Declarations of the feature vector this automaton reads, in key order."""
        return self._features

    def children(self) -> Iterable[Behavior]:
        """The behaviours of the states."""
        return (s.behavior for s in self.states.values())

    _generation = 0  # bumped by every add_state after construction

    def automata_below(self) -> frozenset[str]:
        """The names of this automaton and of every automaton below it (cached until a state is added anywhere)."""
        if self._below is not None and self._below[0] == Automaton._generation:
            return self._below[1]
        # Iterative post-order, so a deep hierarchy cannot exhaust the stack.
        stack: list[tuple[Automaton, bool]] = [(self, False)]
        while stack:
            node, expanded = stack.pop()
            if node._below is not None and node._below[0] == Automaton._generation:
                continue
            subs = [c for c in node.children() if isinstance(c, Automaton)]
            if expanded:
                names = frozenset({node.name}).union(*(c._below[1] for c in subs if c._below is not None))
                node._below = (Automaton._generation, names)
                continue
            stack.append((node, True))
            stack.extend((c, False) for c in subs)
        assert self._below is not None
        return self._below[1]

    # -- learning ----------------------------------------------------------------------------
    def fit(self) -> "Automaton":
        """Build the classifiers from the stored examples; returns self."""
        self.learner.fit(self.examples.examples, self.encoder)
        self._fitted = True
        return self

    def use_trees(self, trees) -> "Automaton":
        """Install compiled trees (from a library file) in place of fitting; returns self."""
        self.learner.set_trees(trees, self.encoder)
        self._fitted = True
        return self

    @property
    def fitted(self) -> bool:
        """True once the classifiers were built (by :meth:`fit` or :meth:`use_trees`)."""
        return self._fitted

    def transition(self, state: str, vector: Mapping[str, Any]) -> str:
        """T(f, S): the next state; with no examples, stay."""
        if not self._fitted:
            return state
        return self.learner.predict(state, vector)

    def distribution(self, state: str, vector: Mapping[str, Any]) -> dict[str, float]:
        """The leaf probabilities behind the decision in ``state``."""
        if not self._fitted:
            return {state: 1.0}
        return self.learner.distribution(state, vector)

    # -- running -----------------------------------------------------------------------------
    def observe(self, world, seen: Mapping[str, Any] | None = None) -> dict[str, Any]:
        """The feature vector this automaton sees now, checked against its declarations.

        ``seen``: the world's features as observed earlier, used instead of ``world.observe()``
        (what a person reacted to; parameterised features and the flags are measured now).
        """
        obs = world.observe() if seen is None else seen
        vector: dict[str, Any] = {}
        for u in self.feature_uses[:-2]:
            if u.feature.parameters:
                try:
                    vector[u.key] = world.measure(u.feature.name, _resolve(u.bindings, self.bindings, f"feature {u.key!r}"))
                except KeyError as exc:
                    raise FeatureError(f"the world cannot measure feature {u.key!r}: {exc.args[0] if exc.args else exc}") from None
            else:
                vector[u.key] = obs[u.feature.name] if u.feature.name in obs else _missing(u.key, obs)
        child = self.states[self.current].behavior
        vector["done"], vector["failed"] = child.done, child.failed
        # The keys are the declared ones by construction: only the values need checking.
        return {f.name: f.check(vector[f.name]) for f in self._features}

    def on_start(self, world) -> None:
        uses = [(f"state {n!r}", s.behavior.parameters, s.bindings) for n, s in self.states.items()]
        uses += [(f"feature {u.key!r}", u.feature.parameters, u.bindings) for u in self.feature_uses]
        for where, params, bindings in uses:
            unbound = [p for p in params if p not in bindings]
            if unbound:
                raise UnboundParameter(f"automaton {self.name!r}, {where}: parameters {unbound} are not bound")
            _resolve(bindings, self.bindings, f"automaton {self.name!r}, {where}")
        self.current = START
        self._start_state(world, START)

    def _start_state(self, world, name: str) -> None:
        state = self.states[name]
        state.behavior.start(world, _resolve(state.bindings, self.bindings, f"state {name!r}"))

    def switch(self, world, next_state: str) -> None:
        """Leave the current state for ``next_state``: stop, flag if it is a flag state, start."""
        if next_state not in self.states and next_state not in FLAGS:
            raise Error(f"automaton {brief(self.name)} has no state {brief(next_state)}")
        if next_state == self.current:
            return
        self.states[self.current].behavior.stop(world)
        if next_state in FLAGS:
            self._raise_flag(next_state)
            next_state = START
        self.current = next_state
        self._start_state(world, next_state)

    def on_pulse(self, world) -> None:
        vector = self.observe(world)
        self.switch(world, self.transition(self.current, vector))
        self.states[self.current].behavior.pulse(world)

    def on_stop(self, world) -> None:
        self.states[self.current].behavior.stop(world)


def _missing(key: str, obs: Mapping[str, Any]):
    raise FeatureError(f"the world reports no feature {key!r}; it has {sorted(obs)}")


def find_cycle(behavior: Behavior, root: Behavior) -> list[str] | None:
    """The path from ``root`` back to itself through ``behavior``, or None if there is no cycle.

    Automata are identified by object and by name, so a library automaton that refers to its own
    name is refused as well as an object placed inside itself. The walk visits each behaviour once
    and keeps its own stack, so it is linear in the size of the hierarchy at any depth.
    """
    parent: dict[int, Behavior | None] = {id(behavior): None}
    stack = [behavior]
    while stack:
        node = stack.pop()
        if node is root or (isinstance(node, Automaton) and node.name == root.name):
            path = []
            at: Behavior | None = node
            while at is not None:
                path.append(at.name)
                at = parent[id(at)]
            return [root.name, *reversed(path[1:]), root.name]
        for child in (node.children() if isinstance(node, Automaton) else ()):
            if id(child) not in parent:
                parent[id(child)] = node
                stack.append(child)
    return None


def trivial(behavior: Behavior, name: str) -> Automaton:
    """The one-state automaton that only runs ``behavior`` (for two states with one behaviour).

    It leaves ``start`` for the behaviour on its first pulse and stays there, takes the behaviour's
    parameters as its own and raises the flags the behaviour raises, so it can stand in for it.
    """
    run = behavior.name or "run"
    auto = Automaton(name, {run: State(behavior, {p: f"${p}" for p in behavior.parameters})}, parameters=behavior.parameters)
    idle = {"done": False, "failed": False}
    auto.examples.record(START, run, idle, time_s=0.0)
    for flag in FLAGS:
        auto.examples.record(run, flag, {**idle, flag: True}, time_s=0.0)
    return auto.fit()
