"""The teleop session: one demonstrator teaching one new automaton in one world.

A session picks the behaviours that become the states of a new automaton (atomic ones by name,
or automata from a library) and the world features it may use. In **training** mode a directive
makes the robot perform that behaviour and stores examples by the paper's rule (through
:class:`hfa.training.Trainer`); :meth:`Session.test` fits the classifiers and lets the automaton
drive; a directive given while testing is a correction and goes back to training. :meth:`undo`
drops the examples of the last directives, :meth:`blame` names the examples behind the last
transition the automaton chose, :meth:`contradictions` the examples that agree on the features but
not on the next state, and :meth:`forget` drops them; :meth:`save` puts the automaton in
the library (unused states discarded by :meth:`hfa.library.Library.save`) and :meth:`reopen`
brings one back for more training.

The clock only moves through :meth:`step`: a script calls it as fast as it likes, and
:class:`teleop.clock.RealtimeClock` calls it from a thread at the world's tick rate for a person.
Every public method takes the session's lock, so a GUI thread may call any of them at any time;
observers run under that lock, after the change and before the call returns.

Observers (:meth:`subscribe`) get every record the session emits, as a JSON-ready dict: first a
``begin`` record that says how to rebuild the session, then one record per directive, stamped with
the session's tick count. :class:`teleop.journal.Journal` is such an observer; the records are
the journal's lines and a demonstration's events (see ``docs/teleop.md``). :meth:`apply` replays
one record, which is how journals are resumed and demonstrations replayed.
"""

from __future__ import annotations

import threading
from collections import deque
from dataclasses import replace
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Sequence

from hfa.automaton import Automaton, FeatureUse, State
from hfa.behaviors.atomic import ATOMIC, make_atomic
from hfa.errors import UnboundParameter, brief
from hfa.features import Feature, check_vector
from hfa.learners.blame import blame as blame_examples
from hfa.learners.contradictions import Contradiction, contradictions as find_contradictions
from hfa.learners.examples import Example, ExampleSet
from hfa.learners.transition import TransitionLearner
from hfa.library import Library, entry_version
from hfa.training import Trainer, check_bindings
from hfa.world import World
from teleop import worlds
from teleop.errors import ReplayDiverged, SessionError
from teleop.events import MAX_TICKS, check_begin, check_name, entry_digest, examples_digest, jsonable

Observer = Callable[[dict], None]
HISTORY_TICKS = 64
"""How many past observations a session keeps (what a demonstrator with a reaction delay sees)."""


def choices(world: World, library: str | Path | None = None) -> dict[str, list]:
    """What a new session may be made of: atomic behaviours, the library's automata, the world's features."""
    return {"atomic": sorted(world.behaviors), "automata": Library(library).names() if library is not None else [],
            "features": [f.to_dict() for f in world.features], "targets": list(world.targets)}


def _state_ref(name: str, ref: Any) -> dict[str, Any]:
    if isinstance(ref, str):
        ref = {"atomic": ref}
    bindings = ref.get("bindings", {}) if isinstance(ref, Mapping) else {}
    if isinstance(ref, Mapping):
        ref = {k: v for k, v in ref.items() if k != "bindings"}
    if not isinstance(ref, Mapping) or len(ref) != 1:
        raise SessionError(f'state {name!r}: give an atomic behaviour name or {{"atomic": NAME}} / {{"automaton": NAME}}, got {ref!r}')
    if not isinstance(bindings, Mapping) or not all(isinstance(k, str) and isinstance(v, str) and v for k, v in bindings.items()):
        raise SessionError(f"state {name!r}: bindings must map parameters to target names, got {bindings!r}")
    (kind, target), = ref.items()
    if kind not in ("atomic", "automaton") or not isinstance(target, str):
        raise SessionError(f'state {name!r}: give {{"atomic": NAME}} or {{"automaton": NAME}}, got {ref!r}')
    if kind == "atomic" and target not in ATOMIC:
        raise SessionError(f"state {name!r}: unknown atomic behaviour {target!r}; known: {sorted(ATOMIC)}")
    return {kind: target, **({"bindings": dict(bindings)} if bindings else {})}


def _feature_use(f: Any, declared: Mapping[str, Feature]) -> FeatureUse:
    """A chosen feature: a name, a :class:`Feature`, or its dict form with ``bindings`` (a parameterised one)."""
    bindings: Mapping[str, str] = {}
    if isinstance(f, Mapping):
        bindings = f.get("bindings", {})
        f = Feature.from_dict({k: v for k, v in f.items() if k != "bindings"})
    key = f.name if isinstance(f, Feature) else f
    if key not in declared or (isinstance(f, Feature) and f != declared[key]):
        raise SessionError(f"feature {key!r} is not one the world declares as such; it has {sorted(declared)}")
    return FeatureUse(declared[key], dict(bindings))


def _feature_dict(use: FeatureUse) -> dict[str, Any]:
    return {**use.feature.to_dict(), **({"bindings": dict(use.bindings)} if use.bindings else {})}


class Session:
    """Teach one new automaton by directing a robot in a world.

    Args:
        world: The world the robot acts in (a :class:`hfa.world.World`).
        name: Name of the automaton being taught (its name in the library).
        states: State name -> behaviour: an atomic behaviour's name, ``{"atomic": NAME}`` or
            ``{"automaton": NAME}`` (an automaton of ``library``), with ``"bindings"`` for a
            parameterised one (``{"automaton": "go_to", "bindings": {"target": "key"}}``).
        features: The world features the automaton may use: names, :class:`Feature` s, or the
            dict form with ``"bindings"`` for a parameterised feature (to a target or ``"$param"``).
        parameters: The new automaton's own parameters (``go_to(target)``).
        bindings: What they are bound to in the first episode (targets of the world); every
            :meth:`reset` may bind them anew.
        library: The library file automata states come from and :meth:`save` writes to.
        learner: :class:`hfa.learners.TransitionLearner` parameters (default: per-state trees, argmax).
        examples: Examples to start from (JSON form), as :meth:`reopen` passes them.
        seed, start: The first episode's world seed and start (``teleop.worlds`` starts).
        world_spec: ``{"kind", "params"}`` if ``world`` was built by :func:`teleop.worlds.make_world`;
            recorded so that a journal or a demonstration can rebuild the world.
        observers: Called with every record, the ``begin`` record first.
        reaction_s: The person's reaction time (0: none). A directive's transition example then
            holds the features of ``reaction_s`` before it, what the person reacted to, so that
            the automaton learns to switch when they decided rather than when the press landed
            (its default example keeps the features at the press).
    """

    def __init__(self, world: World, *, name: str, states: Mapping[str, Any], features: Sequence[Any] = (),
                 library: str | Path | None = None, learner: Mapping[str, Any] | None = None,
                 examples: Iterable[Mapping[str, Any]] = (), seed: int = 0, start: Any = None,
                 parameters: Sequence[str] = (), bindings: Mapping[str, str] | None = None,
                 world_spec: Mapping[str, Any] | None = None, observers: Iterable[Observer] = (),
                 reaction_s: float = 0.0) -> None:
        if not isinstance(world, World):
            raise TypeError(f"world must be an hfa.world.World, got {type(world).__name__}")
        if not isinstance(states, Mapping) or not states:
            raise SessionError("states: choose at least one behaviour")
        self._lock = threading.RLock()
        self.world = world
        self.library = Library(library).path if library is not None else None
        refs = {s: _state_ref(s, ref) for s, ref in states.items()}
        declared = {f.name: f for f in world.features}
        chosen = [_feature_use(f, declared) for f in features]
        unknown = [s for s, ref in refs.items() if "atomic" in ref and ref["atomic"] not in world.behaviors]
        if unknown:
            raise SessionError(f"states {unknown}: the world's body cannot perform them; its behaviours: {list(world.behaviors)}")
        behaviours, uses = {}, {}
        for s, ref in refs.items():
            (kind, target), = ((k, v) for k, v in ref.items() if k != "bindings")
            if kind == "atomic":
                behaviours[s] = State(make_atomic(target), ref.get("bindings", {}))
                continue
            if self.library is None:
                raise SessionError(f"state {s!r} is the automaton {target!r}, but the session has no library")
            state, entry = Library(self.library).load_with_entry(target)  # one read: the digest is the automaton's
            behaviours[s] = State(state, ref.get("bindings", {}))
            uses[target] = entry_digest(entry)
        learner = dict(learner or {})
        try:
            model = TransitionLearner(**learner)
            model.validate()
        except (TypeError, ValueError) as exc:
            raise SessionError(f"learner: {exc}") from None
        try:
            self.automaton = Automaton(name, behaviours, chosen, parameters=tuple(parameters), learner=model)
            self.automaton.examples = ExampleSet.of(replace(e, features=check_vector(self.automaton.features, e.features))
                                                    for e in ExampleSet.from_list(jsonable(list(examples))))
        except ValueError as exc:  # DefinitionError, FeatureError, a malformed example
            raise SessionError(f"session {brief(name)}: {exc}") from None
        try:
            self._begin = check_begin({
                "op": "begin", "name": name, "states": refs, "features": [_feature_dict(u) for u in chosen],
                "learner": model.get_params(), "examples": self.automaton.examples.to_list(), "uses": uses,
                "seed": seed, "start": worlds.check_start(start), "world": dict(world_spec) if world_spec else None,
                "library": str(self.library) if self.library else None,
                **({"parameters": list(parameters), "bindings": dict(bindings or {})} if parameters or bindings else {}),
                **({"reaction_s": reaction_s} if reaction_s else {}),
            }, "session")
        except ValueError as exc:
            raise SessionError(str(exc)) from None
        worlds.reset(world, seed=seed, start=start)
        try:
            self.trainer = Trainer(self.automaton, world, bindings=bindings)
        except UnboundParameter as exc:
            raise SessionError(str(exc)) from None
        self.reaction_s = float(reaction_s)
        self.tick = 0
        self.episode = 0
        self.last_transition: dict[str, Any] | None = None
        self.last_directive_tick = -1
        self.state_entered_tick = 0
        self._history: deque[dict[str, Any]] = deque(maxlen=HISTORY_TICKS)
        self._history.append(jsonable(world.observe()))
        self.records: list[dict[str, Any]] = [self._begin]
        self._observers: list[Observer] = []
        self._owns_world = False
        for obs in observers:
            self.subscribe(obs, past=True)

    # -- construction from the library or from records ------------------------------------------
    @classmethod
    def reopen(cls, world: World, *, library: str | Path, name: str, add_states: Mapping[str, Any] | None = None,
               **kwargs: Any) -> "Session":
        """A session that goes on training the library's automaton ``name`` (its examples kept).

        ``add_states`` adds behaviours to the saved states (which lost the unused ones).
        """
        entry = Library(library).entry(name)
        states = {s: {**v["behavior"], **({"bindings": v["bindings"]} if v["bindings"] else {})} for s, v in entry["states"].items()}
        states.update(add_states or {})
        session = cls(world, name=name, states=states, features=entry["features"], library=library, learner=entry["learner"],
                      examples=entry["examples"], parameters=entry["parameters"], **kwargs)
        session.automaton.library_version = entry_version(entry)  # a save refuses to replace a newer one
        return session

    @classmethod
    def from_begin(cls, begin: Mapping[str, Any], *, world: World | None = None, library: str | Path | None = None,
                   observers: Iterable[Observer] = ()) -> "Session":
        """Rebuild a session from its ``begin`` record (world built from its spec unless given).

        Raises :class:`SessionError` if a sub-automaton in the library is not the version recorded.
        """
        try:
            begin = check_begin(begin, "begin")
        except ValueError as exc:
            raise SessionError(str(exc)) from None
        library = library if library is not None else begin.get("library")
        if begin["uses"] and library is None:
            raise SessionError(f"the session uses the automata {brief(sorted(begin['uses']))}; give the library that holds them")
        owns = world is None
        if owns:
            if begin["world"] is None:
                raise SessionError("the record names no world kind; pass the world to rebuild the session in")
            world = worlds.make_world(begin["world"])
        try:
            session = cls(world, name=begin["name"], states=begin["states"], features=begin["features"],
                          library=library, learner=begin["learner"], examples=begin["examples"], seed=begin["seed"],
                          start=begin["start"], parameters=begin.get("parameters", ()), bindings=begin.get("bindings"),
                          world_spec=begin["world"], reaction_s=begin.get("reaction_s", 0.0))
            # Compared with what the session itself loaded, so the digests and the automata are one read.
            for name, digest in begin["uses"].items():
                found = session._begin["uses"].get(name)
                if found != digest:
                    raise SessionError(f"{library}: automaton {brief(name)} is not the version the session used "
                                       f"(digest {str(found)[:12]}, recorded {digest[:12]})")
        except BaseException:
            if owns:
                worlds.close(world)
            raise
        session._owns_world = owns
        for observer in observers:
            session.subscribe(observer, past=True)
        return session

    # -- observers -------------------------------------------------------------------------------
    def subscribe(self, observer: Observer, *, past: bool = False) -> None:
        """Call ``observer(record)`` for every record from now on (and, with ``past``, the earlier ones first)."""
        with self._lock:
            if past:
                for record in self.records:
                    observer(record)
            self._observers.append(observer)

    def unsubscribe(self, observer: Observer) -> None:
        """Stop calling ``observer``."""
        with self._lock:
            self._observers.remove(observer)

    def _emit(self, op: str, **fields: Any) -> dict[str, Any]:
        record = {"op": op, "tick": self.tick, **jsonable(fields)}
        self.records.append(record)
        for observer in list(self._observers):
            observer(record)
        return record

    # -- what the GUI and the demonstrators read --------------------------------------------------
    @property
    def name(self) -> str:
        """The automaton's name."""
        return self.automaton.name

    @property
    def state(self) -> str:
        """The automaton's current state."""
        return self.automaton.current

    @property
    def mode(self) -> str:
        """``"training"`` or ``"testing"``."""
        return self.trainer.mode

    @property
    def state_names(self) -> tuple[str, ...]:
        """The states a directive may name: start, the chosen behaviours, done and failed."""
        return self.automaton.state_names

    @property
    def tick_s(self) -> float:
        """Simulated seconds per tick."""
        return self.world.tick_s

    def observation(self, ago: int = 0) -> dict[str, Any]:
        """The world's features ``ago`` ticks ago (the oldest kept since the last reset if further back)."""
        with self._lock:
            if not isinstance(ago, int) or ago < 0:
                raise ValueError(f"ago must be a non-negative number of ticks, got {ago!r}")
            return dict(self._history[max(len(self._history) - 1 - ago, 0)])

    def snapshot(self) -> dict[str, Any]:
        """Everything a panel shows, JSON-ready: clock, mode, state, features, leaf distribution, examples."""
        with self._lock:
            auto = self.automaton
            vector = auto.observe(self.world)
            return jsonable({
                "name": auto.name, "tick": self.tick, "time_s": self.world.time_s, "episode": self.episode,
                "mode": self.mode, "state": self.state, "states": list(self.state_names), "features": vector,
                "distribution": auto.distribution(self.state, vector), "n_examples": len(auto.examples),
                "last_transition": self.last_transition, "can_undo": len(auto.examples) > 0,
            })

    # -- directives ------------------------------------------------------------------------------
    def reset(self, *, seed: int, start: Any = None, bindings: Mapping[str, str] | None = None) -> None:
        """Start a new episode: reset the world (seed, start) and the automaton to its start state (with new bindings if given)."""
        with self._lock:
            if bindings is not None:
                try:
                    check_bindings(self.automaton, self.world, bindings)
                except UnboundParameter as exc:
                    raise SessionError(str(exc)) from None
            worlds.reset(self.world, seed=seed, start=start)
            self.trainer.restart(bindings)
            self.episode += 1
            self._history.clear()
            self._history.append(jsonable(self.world.observe()))
            self.last_transition = None
            self.state_entered_tick = self.tick
            self._emit("reset", seed=seed, start=worlds.check_start(start), **({"bindings": dict(bindings)} if bindings is not None else {}))

    def direct(self, state: str) -> list[Example]:
        """Perform ``state``'s behaviour; store examples (a correction, back to training, if testing)."""
        with self._lock:
            if state not in self.state_names:
                raise SessionError(f"{state!r} is not a state of {self.name!r}; states: {list(self.state_names)}")
            before = self.state
            seen = self.observation(round(self.reaction_s / self.tick_s)) if self.reaction_s else None
            added = self.trainer.direct(state, seen=seen)
            if self.state != before:
                self.state_entered_tick = self.tick
            self.last_directive_tick = self.tick
            self._emit("direct", state=state, examples=[e.to_dict() for e in added])
            return added

    def test(self) -> None:
        """Fit the classifiers from the examples and let the automaton drive."""
        with self._lock:
            self.trainer.test()
            self._emit("test")

    def train(self) -> None:
        """Back to training: the automaton stays in its state until directed."""
        with self._lock:
            self.trainer.train()
            self._emit("train")

    def undo(self, k: int = 1) -> list[Example]:
        """Drop the examples of the last ``k`` directives and go back to the state before them (training mode)."""
        with self._lock:
            removed = self.automaton.examples.undo(k)
            origins = [e.state for e in removed if e.kind != "default"]
            if origins:
                self.automaton.switch(self.world, origins[0])
                self.state_entered_tick = self.tick
            self.trainer.train()
            self._emit("undo", k=k, removed=len(removed))
            return removed

    def blame(self, *, state: str | None = None, features: Mapping[str, Any] | None = None, chosen: str | None = None) -> list[Example]:
        """The examples behind a transition, nearest first (default: the last one the automaton chose)."""
        with self._lock:
            last = self.last_transition or {}
            state, features, chosen = state or last.get("from"), features or last.get("features"), chosen or last.get("to")
            if state is None or features is None or chosen is None or not self.automaton.fitted:
                return []
            return blame_examples(self.automaton.learner, self.automaton.examples.examples, state, features, chosen)

    def contradictions(self) -> list[Contradiction]:
        """Groups of examples that no tree can tell apart but that name different next states
        (a wrong button or a late press, as a rule), the most recent first; :meth:`forget` drops a slip."""
        with self._lock:
            auto = self.automaton
            return find_contradictions(auto.examples.examples, auto.encoder, stateless=auto.learner.stateless)

    def forget(self, examples: Iterable[Example | Mapping[str, Any]]) -> None:
        """Drop the given examples (as :meth:`blame` names them); refits if testing."""
        with self._lock:
            drop = [e if isinstance(e, Example) else Example.from_dict(e) for e in examples]
            kept = list(self.automaton.examples.examples)
            for e in drop:
                if e not in kept:
                    raise SessionError(f"forget: no such example in {self.name!r}: {e.to_dict()}")
                kept.remove(e)
            self.automaton.examples.remove(drop)
            if self.mode == "testing":
                self.automaton.fit()
            self._emit("forget", examples=[e.to_dict() for e in drop])

    def save(self, name: str | None = None) -> None:
        """Fit and save the automaton to the library (its unused states discarded).

        With ``name`` the automaton is saved under that name and the session goes on under it;
        the library keeps what was saved under the old name. A name another automaton of the
        library already has is refused (saving would replace it, under whatever uses it).
        """
        with self._lock:
            if name is not None and name != self.name and self.library is not None:
                if self._valid_name(name) in Library(self.library).names():
                    raise SessionError(f"cannot save {self.name!r} as {name!r}: {self.library} already has an automaton "
                                       f"{name!r}; choose another name, or delete that one first")
            self._store(name)

    def _store(self, name: str | None) -> None:
        """Save under ``name`` (default: the current one), replacing what the library has."""
        if self.library is None:
            raise SessionError(f"cannot save {self.name!r}: the session has no library")
        old, version = self.name, self.automaton.library_version
        self.automaton.name = old if name is None else self._valid_name(name)
        if self.automaton.name != old:
            self.automaton.library_version = None  # the version was the old name's entry
        try:
            self.automaton.fit()
            Library(self.library).save(self.automaton)
        except BaseException:
            self.automaton.name, self.automaton.library_version = old, version
            raise
        self._emit("save", name=self.name, library=str(self.library))

    def _valid_name(self, name: Any) -> str:
        try:
            return check_name(name, f"cannot save {self.name!r} under a new name")
        except ValueError as exc:
            raise SessionError(str(exc)) from None

    # -- the clock -------------------------------------------------------------------------------
    def step(self, n: int = 1) -> None:
        """Advance ``n`` ticks: pulse the active behaviour (the automaton chooses first when testing)."""
        with self._lock:
            if isinstance(n, bool) or not isinstance(n, int) or n < 0:
                raise SessionError(f"step needs a non-negative whole number of ticks, got {brief(n)}")
            if self.tick + n > MAX_TICKS:
                raise SessionError(f"session {brief(self.name)} would run past its limit of {MAX_TICKS} ticks "
                                   f"(tick {self.tick} + {n}); save it and start a new session")
            for _ in range(n):
                self._step()

    def _step(self) -> None:
        auto = self.automaton
        if self.mode == "testing":
            before = auto.current
            vector = auto.observe(self.world)
            self.trainer.step()
            chosen = "done" if auto.done else "failed" if auto.failed else auto.current
            if chosen != before:
                self.last_transition = jsonable({"from": before, "features": vector, "to": chosen, "tick": self.tick})
                self.state_entered_tick = self.tick
        else:
            self.trainer.step()
        self.tick += 1
        self._history.append(jsonable(self.world.observe()))

    # -- replay ----------------------------------------------------------------------------------
    def apply(self, record: Mapping[str, Any], *, save: bool = True) -> None:
        """Replay one recorded directive: advance the clock to its tick, then perform it.

        With ``save=False`` a ``save`` record is noted but the library is not written (a resumed
        journal's saves were already made). Raises :class:`ReplayDiverged` if a directive adds or
        removes other examples than recorded.
        """
        with self._lock:
            tick = record["tick"]
            if isinstance(tick, bool) or not isinstance(tick, int) or tick > MAX_TICKS:
                raise SessionError(f"record tick {brief(tick)} is not a whole number of at most {MAX_TICKS}")
            if tick < self.tick:
                raise ReplayDiverged(f"record at tick {tick} comes after the session's tick {self.tick}")
            self.step(tick - self.tick)
            op = record["op"]
            if op == "reset":
                self.reset(seed=record["seed"], start=record["start"], bindings=record.get("bindings"))
            elif op == "direct":
                added = [e.to_dict() for e in self.direct(record["state"])]
                if "examples" in record and jsonable(added) != jsonable(record["examples"]):
                    raise ReplayDiverged(f"tick {tick}: directing {record['state']!r} added {added}, recorded {record['examples']}")
            elif op == "test":
                self.test()
            elif op == "train":
                self.train()
            elif op == "undo":
                removed = self.undo(record["k"])
                if "removed" in record and len(removed) != record["removed"]:
                    raise ReplayDiverged(f"tick {tick}: undo removed {len(removed)} examples, recorded {record['removed']}")
            elif op == "forget":
                self.forget(record["examples"])
            elif op == "save":
                if save:
                    self._store(record["name"])  # a replay redoes the save, whatever the library has now
                else:
                    self.automaton.name = self._valid_name(record["name"])
                    self._emit("save", name=self.name, **({"library": record["library"]} if "library" in record else {}))
            else:
                raise SessionError(f"cannot apply a record with op {op!r}")

    def demonstration(self) -> dict[str, Any]:
        """This session as one phase of a demonstration file (see :mod:`teleop.demonstration`)."""
        with self._lock:
            begin = {k: v for k, v in self._begin.items() if k not in ("op", "library")}
            events = [{k: v for k, v in r.items() if k not in ("examples", "library") or r["op"] == "forget"} for r in self.records[1:]]
            examples = self.automaton.examples.to_list()
            return jsonable({**begin, "events": events, "end_tick": self.tick, "n_examples": len(examples),
                             "examples_sha256": examples_digest(examples)})

    def close(self) -> None:
        """Close the observers that can be closed, and the world if the session built it."""
        with self._lock:
            for observer in self._observers:
                if hasattr(observer, "close"):
                    observer.close()
            self._observers.clear()
            if self._owns_world:
                worlds.close(self.world)

    def __enter__(self) -> "Session":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()
