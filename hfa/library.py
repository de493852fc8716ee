"""The behaviour library: named automata in one human-readable, versioned JSON file.

A library refers to atomic behaviours by name (:data:`hfa.behaviors.ATOMIC`) and to other
automata of the same file by name, so any saved automaton can become a state of a higher one.
Learned trees are stored explicitly as arrays (with the examples they came from, for further
training), so a loaded automaton makes exactly the transitions of the saved one. Nothing in a
file is executed. Writes are atomic and serialised with a lock file; the format is documented in
``docs/library-format.md``.
"""

from __future__ import annotations

import fcntl
import json
import os
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator, Mapping

from hfa.automaton import FLAGS, START, Automaton, FeatureUse, State
from hfa.behaviors.atomic import ATOMIC, make_atomic
from hfa.behaviors.base import Behavior
from hfa.errors import Error, LibraryError
from hfa.features import Feature, check_vector
from hfa.files import loads_strict, write_atomic
from hfa.learners.examples import ExampleSet
from hfa.learners.transition import SHARED, TransitionLearner
from hfa.learners.tree import TransitionTree

FORMAT_VERSION = 1
MAX_AUTOMATA = 10_000
MAX_EXAMPLES = 1_000_000


def parse(text: str, source: str = "<library>") -> dict[str, dict]:
    """Validate a library document and return its automaton entries by name.

    Every automaton is built once on the way, so anything that would fail on use fails here.
    Raises :class:`LibraryError` naming ``source``, the place in the document and the reason.
    """
    try:
        doc = loads_strict(text)
    except (ValueError, RecursionError) as exc:
        raise LibraryError(f"{source}: not a valid JSON document: {exc}") from None
    if not isinstance(doc, dict):
        raise LibraryError(f"{source}: the top level must be an object")
    version = doc.get("format_version")
    if type(version) is not int or version != FORMAT_VERSION:
        says = "has no format_version" if "format_version" not in doc else f"says {version!r}"
        raise LibraryError(f"{source}: format_version: this toolkit reads version {FORMAT_VERSION}, the file {says}")
    unknown = set(doc) - {"format_version", "automata"}
    if unknown:
        raise LibraryError(f"{source}: unknown top-level keys {sorted(unknown)}")
    entries = doc.get("automata")
    if not isinstance(entries, dict) or len(entries) > MAX_AUTOMATA:
        raise LibraryError(f"{source}: automata: must be an object of at most {MAX_AUTOMATA} entries")
    _check_no_cycles(entries, source)
    built: dict[str, Automaton] = {}
    for name in entries:
        _build(name, entries, source, built)
    return entries


def _check_no_cycles(entries: Mapping[str, Any], source: str) -> None:
    def refs(name: str) -> list[str]:
        states = entries[name].get("states") if isinstance(entries[name], dict) else None
        if not isinstance(states, dict):
            return []
        return [s["behavior"]["automaton"] for s in states.values()
                if isinstance(s, dict) and isinstance(s.get("behavior"), dict) and isinstance(s["behavior"].get("automaton"), str)]

    done: set[str] = set()

    def visit(name: str, path: list[str]) -> None:
        if name in path:
            cycle = path[path.index(name):] + [name]
            raise LibraryError(f"{source}: automata.{path[-1]}: recursion refused, cycle {' -> '.join(cycle)}")
        if name in done or name not in entries:
            return
        for child in refs(name):
            visit(child, path + [name])
        done.add(name)

    for name in entries:
        visit(name, [])


def _build(name: str, entries: Mapping[str, Any], source: str, built: dict[str, Automaton]) -> Automaton:
    """Build an automaton from the entries, each sub-automaton once per call of the caller.

    States that use the same sub-automaton share one instance: without recursion it is active in
    at most one of them at a time, and rebuilding it for each use would be exponential in depth.
    """
    if name in built:
        return built[name]
    where = f"automata.{name}"
    try:
        return _build_entry(name, entries, source, built)
    except LibraryError:
        raise
    except (Error, ValueError, TypeError, KeyError) as exc:
        raise LibraryError(f"{source}: {where}: {exc}") from None


def _build_entry(name: str, entries: Mapping[str, Any], source: str, built: dict[str, Automaton]) -> Automaton:
    entry = entries[name]
    if not isinstance(entry, dict):
        raise ValueError("an automaton entry must be an object")
    unknown = set(entry) - {"parameters", "states", "features", "learner", "examples", "trees"}
    if unknown:
        raise ValueError(f"unknown keys {sorted(unknown)}")
    params = entry.get("parameters", [])
    if not isinstance(params, list) or not all(isinstance(p, str) and p for p in params):
        raise ValueError("parameters: must be a list of names")
    states: dict[str, State] = {}
    raw_states = entry.get("states")
    if not isinstance(raw_states, dict):
        raise ValueError("states: must be an object")
    for state_name, raw in raw_states.items():
        at = f"states.{state_name}"
        if not isinstance(raw, dict) or not isinstance(raw.get("behavior"), dict) or len(raw["behavior"]) != 1:
            raise ValueError(f"{at}.behavior: must be {{\"atomic\": NAME}} or {{\"automaton\": NAME}}")
        (kind, ref), = raw["behavior"].items()
        if kind == "atomic":
            if ref not in ATOMIC:
                raise ValueError(f"{at}.behavior: unknown atomic behaviour {ref!r}; known: {sorted(ATOMIC)}")
            behavior: Behavior = make_atomic(ref)
        elif kind == "automaton":
            if ref not in entries:
                raise ValueError(f"{at}.behavior: no automaton named {ref!r} in this library")
            behavior = _build(ref, entries, source, built)
        else:
            raise ValueError(f"{at}.behavior: kind must be 'atomic' or 'automaton', got {kind!r}")
        bindings = raw.get("bindings", {})
        if not isinstance(bindings, dict) or not all(isinstance(v, str) for v in bindings.values()):
            raise ValueError(f"{at}.bindings: must map parameters to target names")
        states[state_name] = State(behavior, bindings)
    features = []
    raw_features = entry.get("features", [])
    if not isinstance(raw_features, list):
        raise ValueError("features: must be a list")
    for i, raw in enumerate(raw_features):
        if not isinstance(raw, dict):
            raise ValueError(f"features[{i}]: must be an object")
        bindings = raw.get("bindings", {})
        if not isinstance(bindings, dict) or not all(isinstance(v, str) for v in bindings.values()):
            raise ValueError(f"features[{i}].bindings: must map parameters to target names")
        try:
            feature = Feature.from_dict({k: v for k, v in raw.items() if k != "bindings"})
        except Error as exc:
            raise ValueError(f"features[{i}]: {exc}") from None
        features.append(FeatureUse(feature, bindings))
    learner_params = entry.get("learner", {})
    if not isinstance(learner_params, dict) or set(learner_params) - set(TransitionLearner().get_params()):
        raise ValueError(f"learner: must be an object with keys among {sorted(TransitionLearner().get_params())}")
    learner = TransitionLearner(**learner_params)
    learner.validate()
    auto = Automaton(name, states, features, parameters=params, learner=learner)
    raw_examples = entry.get("examples", [])
    if not isinstance(raw_examples, list) or len(raw_examples) > MAX_EXAMPLES:
        raise ValueError(f"examples: must be a list of at most {MAX_EXAMPLES}")
    for i, raw in enumerate(raw_examples):
        try:
            example = ExampleSet.from_list([raw]).examples[0]
            for s in (example.state, example.next_state):
                if s not in auto.state_names:
                    raise ValueError(f"names unknown state {s!r}")
            check_vector(auto.features, example.features)
        except (Error, ValueError) as exc:
            raise ValueError(f"examples[{i}]: {exc}") from None
    auto.examples = ExampleSet.from_list(raw_examples)
    trees = entry.get("trees")
    if trees is not None:
        if not isinstance(trees, dict):
            raise ValueError("trees: must be an object or null")
        compiled = {}
        for key, raw in trees.items():
            if key not in (auto.state_names if not learner.stateless else (SHARED,)):
                raise ValueError(f"trees.{key}: no such state")
            try:
                tree = TransitionTree.from_dict(raw, params=learner.tree_params())
            except ValueError as exc:
                raise ValueError(f"trees.{key}: {exc}") from None
            if tree.n_features_in_ != auto.encoder.width or set(tree.classes_) - set(auto.state_names):
                raise ValueError(f"trees.{key}: tree does not fit the automaton's features or states")
            compiled[key] = tree
        auto.use_trees(compiled)
    built[name] = auto
    return auto


def to_entry(automaton: Automaton) -> dict[str, Any]:
    """The JSON entry of an automaton, with its unused states discarded."""
    used = automaton.examples.states() - {START, *FLAGS}
    states = {}
    for name, state in automaton.states.items():
        if name == START or name not in used:
            continue
        b = state.behavior
        ref = {"automaton": b.name} if isinstance(b, Automaton) else {"atomic": b.name}
        states[name] = {"behavior": ref, "bindings": dict(state.bindings)}
    features = [{**u.feature.to_dict(), **({"bindings": dict(u.bindings)} if u.bindings else {})}
                for u in automaton.feature_uses[:-2]]
    trees = None
    if automaton.fitted:
        trees = {key: tree.to_dict() for key, tree in automaton.learner.trees_.items()}
    return {"parameters": list(automaton.parameters), "states": states, "features": features,
            "learner": automaton.learner.get_params(), "examples": automaton.examples.to_list(), "trees": trees}


def _sub_automata(automaton: Automaton) -> Iterator[Automaton]:
    """The automata of the states that :func:`to_entry` keeps, depth first."""
    used = automaton.examples.states()
    for name, state in automaton.states.items():
        if name in used and isinstance(state.behavior, Automaton):
            yield from _sub_automata(state.behavior)
            yield state.behavior


class Library:
    """A library file. Every call reads the file afresh, so several processes can share it."""

    def __init__(self, path: str | os.PathLike) -> None:
        self.path = Path(path)

    @contextmanager
    def _locked(self) -> Iterator[None]:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with open(self.path.with_name(self.path.name + ".lock"), "w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            try:
                yield
            finally:
                fcntl.flock(lock, fcntl.LOCK_UN)

    def _entries(self) -> dict[str, dict]:
        if not self.path.exists():
            return {}
        try:
            text = self.path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise LibraryError(f"{self.path}: cannot be read: {exc}") from None
        return parse(text, str(self.path))

    def names(self) -> list[str]:
        """The automata in the library, sorted."""
        return sorted(self._entries())

    def entry(self, name: str) -> dict:
        """The stored JSON entry of one automaton."""
        entries = self._entries()
        if name not in entries:
            raise LibraryError(f"{self.path}: no automaton named {name!r}; it has {sorted(entries)}")
        return entries[name]

    def load(self, name: str) -> Automaton:
        """A fresh, runnable instance of the automaton ``name`` (its sub-automata fresh too)."""
        entries = self._entries()
        if name not in entries:
            raise LibraryError(f"{self.path}: no automaton named {name!r}; it has {sorted(entries)}")
        return _build(name, entries, str(self.path), {})

    def save(self, automaton: Automaton) -> None:
        """Add or replace ``automaton`` and the sub-automata it uses, atomically."""
        with self._locked():
            entries = self._entries()
            for sub in [*_sub_automata(automaton), automaton]:
                entries[sub.name] = to_entry(sub)
            self._write(entries)

    def delete(self, name: str) -> None:
        """Remove an automaton that no other automaton uses."""
        with self._locked():
            entries = self._entries()
            if name not in entries:
                raise LibraryError(f"{self.path}: no automaton named {name!r}")
            users = [n for n, e in entries.items() if any(s["behavior"].get("automaton") == name for s in e["states"].values())]
            if users:
                raise LibraryError(f"{self.path}: {name!r} is used by {users}; delete those first")
            del entries[name]
            self._write(entries)

    def _write(self, entries: dict[str, dict]) -> None:
        text = json.dumps({"format_version": FORMAT_VERSION, "automata": entries}, indent=1, allow_nan=False)
        parse(text, str(self.path))  # never write what could not be read back
        write_atomic(self.path, text + "\n")
