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
import hashlib
import json
import math
import os
import warnings
from contextlib import contextmanager
from typing import Any, Iterable, Iterator, Mapping

from hfa.automaton import FLAGS, START, Automaton, FeatureUse, State
from hfa.behaviors.atomic import ATOMIC, make_atomic
from hfa.behaviors.base import Behavior
from hfa.errors import Error, FormatMigrated, LibraryError, SaveConflict, brief, cut
from hfa.features import Feature, check_vector
from hfa.files import NAME_MAX, check_path, loads_strict, remove_stale_temporaries, sibling, write_atomic, write_target
from hfa.learners.examples import Example, ExampleSet
from hfa.learners.transition import SHARED, TransitionLearner
from hfa.learners.tree import TransitionTree
from hfa.registry import ID_PATTERN

FORMAT_VERSION = 2
READS = (1, 2)
"""The format versions this toolkit reads: version 1 is migrated on reading (:func:`migrate`)."""
MAX_AUTOMATA = 10_000
MAX_EXAMPLES = 1_000_000
MAX_DEPTH = 100
"""The deepest hierarchy a library may hold (a chain of automata using one another); running one
recurses once per level, and the paper's hierarchies are three levels deep."""


def parse(text: str, source: str = "<library>") -> dict[str, dict]:
    """Validate a library document and return its automaton entries by name.

    Every automaton is built once on the way, so anything that would fail on use fails here.
    Raises :class:`LibraryError` naming ``source``, the place in the document and the reason.
    """
    return _validate(text, source)[0]


def _validate(text: str, source: str) -> tuple[dict[str, dict], dict[str, Automaton]]:
    """The entries of a valid document, and every automaton built from them."""
    entries = _document(text, source)[0]
    built: dict[str, Automaton] = {}
    for name in entries:
        _build(name, entries, source, built)
    return entries, built


def entry_version(entry: Mapping[str, Any]) -> str:
    """SHA-256 of an entry in canonical JSON: what a save compares to see that an entry changed."""
    return hashlib.sha256(json.dumps(entry, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


_NOTIFIED: set[str] = set()


def migrate(doc: Mapping[str, Any]) -> dict[str, Any]:
    """A version 1 document as version 2: every entry gains ``"world": null`` (version 1 did not
    name the world an automaton was taught in) and every state its ``"bindings"`` (``{}`` where
    version 1 left them out). Malformed parts are passed on unchanged, for validation to name."""
    automata = doc.get("automata")
    if not isinstance(automata, dict):
        return {**doc, "format_version": FORMAT_VERSION}
    out = {}
    for name, entry in automata.items():
        if isinstance(entry, dict):
            entry = {**entry, "world": entry.get("world")}
            if isinstance(entry.get("states"), dict):
                entry["states"] = {s: {**raw, "bindings": raw.get("bindings", {})} if isinstance(raw, dict) else raw
                                   for s, raw in entry["states"].items()}
        out[name] = entry
    return {**doc, "format_version": FORMAT_VERSION, "automata": out}


def _document(text: str, source: str, *, notice: bool = True) -> tuple[dict[str, dict], int]:
    """The entries of a document whose JSON, top level and reference graph are valid (entries not
    built yet), in the current version, and the version the file has. An older file is migrated,
    with a :class:`FormatMigrated` notice unless ``notice`` is false."""
    try:
        doc = loads_strict(text)
    except ValueError as exc:
        raise LibraryError(f"{source}: not a valid JSON document: {exc}") from None
    if not isinstance(doc, dict):
        raise LibraryError(f"{source}: the top level must be an object")
    version = doc.get("format_version")
    if type(version) is not int or version not in READS:
        says = "has no format_version" if "format_version" not in doc else f"says {brief(version)}"
        newer = " (a newer toolkit wrote it: upgrade to read it)" if type(version) is int and version > FORMAT_VERSION else ""
        raise LibraryError(f"{source}: format_version: this toolkit reads versions {', '.join(map(str, READS))}, the file {says}{newer}")
    unknown = set(doc) - {"format_version", "automata"}
    if unknown:
        raise LibraryError(f"{source}: unknown top-level keys {brief(sorted(unknown))}")
    if version < FORMAT_VERSION:
        doc = migrate(doc)
    entries = doc.get("automata")
    if not isinstance(entries, dict) or len(entries) > MAX_AUTOMATA:
        raise LibraryError(f"{source}: automata: must be an object of at most {MAX_AUTOMATA} entries")
    _check_graph(entries, source)
    if version < FORMAT_VERSION and notice and source not in _NOTIFIED:
        _NOTIFIED.add(source)  # once per file and process, however often it is read
        warnings.warn(f"{source}: library format version {version}, read as version {FORMAT_VERSION} (its entries name no "
                      f"world); the file becomes version {FORMAT_VERSION} at its next save, or now with `hfa library migrate`",
                      FormatMigrated, stacklevel=3)
    return entries, version


def _refs(entry: Any) -> list[str]:
    states = entry.get("states") if isinstance(entry, dict) else None
    if not isinstance(states, dict):
        return []
    return [s["behavior"]["automaton"] for s in states.values()
            if isinstance(s, dict) and isinstance(s.get("behavior"), dict) and isinstance(s["behavior"].get("automaton"), str)]


def _check_graph(entries: Mapping[str, Any], source: str) -> None:
    """Refuse a cycle or a hierarchy deeper than :data:`MAX_DEPTH`: one depth-first walk over the whole graph.

    The walk keeps its own stack, so it is linear in automata plus references at any depth.
    """
    refs = {name: [r for r in _refs(entry) if r in entries] for name, entry in entries.items()}
    depth: dict[str, int] = {}  # finished automata: the longest chain of automata from each, itself included
    for root in entries:
        if root in depth:
            continue
        path, on_path, stack = [], set(), [(root, iter(refs[root]))]
        path.append(root)
        on_path.add(root)
        while stack:
            name, children = stack[-1]
            child = next(children, None)
            if child is None:
                stack.pop()
                path.pop()
                on_path.discard(name)
                depth[name] = 1 + max((depth[c] for c in refs[name]), default=0)
                if depth[name] > MAX_DEPTH:
                    raise LibraryError(f"{source}: automata.{cut(name)}: automata nested {depth[name]} deep; "
                                       f"at most {MAX_DEPTH} levels are allowed")
            elif child in on_path:
                cycle = path[path.index(child):] + [child]
                raise LibraryError(f"{source}: automata.{cut(name)}: recursion refused, cycle {' -> '.join(map(cut, cycle))}")
            elif child not in depth:
                path.append(child)
                on_path.add(child)
                stack.append((child, iter(refs[child])))


def _below(names: Iterable[str], entries: Mapping[str, Any]) -> set[str]:
    """``names`` and every automaton they use, directly or not."""
    out, todo = set(), [n for n in names if n in entries]
    while todo:
        name = todo.pop()
        if name not in out:
            out.add(name)
            todo.extend(r for r in _refs(entries[name]) if r in entries)
    return out


def _users(names: Iterable[str], entries: Mapping[str, Any]) -> set[str]:
    """``names`` and every automaton that uses one of them, directly or not."""
    used_by: dict[str, list[str]] = {}
    for user, entry in entries.items():
        for ref in _refs(entry):
            used_by.setdefault(ref, []).append(user)
    out, todo = set(), list(names)
    while todo:
        name = todo.pop()
        if name not in out:
            out.add(name)
            todo.extend(used_by.get(name, ()))
    return out


def _build(name: str, entries: Mapping[str, Any], source: str, built: dict[str, Automaton]) -> Automaton:
    """Build an automaton from the entries, each sub-automaton once per call of the caller.

    States that use the same sub-automaton share one instance: without recursion it is active in
    at most one of them at a time, and rebuilding it for each use would be exponential in depth.
    """
    if name in built:
        return built[name]
    where = f"automata.{cut(name)}"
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
    unknown = set(entry) - {"world", "parameters", "states", "features", "learner", "examples", "trees"}
    if unknown:
        raise ValueError(f"unknown keys {brief(sorted(unknown))}")
    world = _world(entry)
    params = entry.get("parameters", [])
    if not isinstance(params, list) or not all(isinstance(p, str) and p for p in params):
        raise ValueError("parameters: must be a list of names")
    states: dict[str, State] = {}
    raw_states = entry.get("states")
    if not isinstance(raw_states, dict):
        raise ValueError("states: must be an object")
    for state_name, raw in raw_states.items():
        at = f"states.{cut(state_name)}"
        if not isinstance(raw, dict) or not isinstance(raw.get("behavior"), dict) or len(raw["behavior"]) != 1:
            raise ValueError(f"{at}.behavior: must be {{\"atomic\": NAME}} or {{\"automaton\": NAME}}")
        (kind, ref), = raw["behavior"].items()
        if kind == "atomic":
            if ref not in ATOMIC:
                raise ValueError(f"{at}.behavior: unknown atomic behaviour {brief(ref)}; known: {sorted(ATOMIC)}")
            behavior: Behavior = make_atomic(ref)
        elif kind == "automaton":
            if ref not in entries:
                raise ValueError(f"{at}.behavior: no automaton named {brief(ref)} in this library")
            behavior = _build(ref, entries, source, built)
        else:
            raise ValueError(f"{at}.behavior: kind must be 'atomic' or 'automaton', got {brief(kind)}")
        if "bindings" not in raw:
            raise ValueError(f"{at}.bindings: missing (an object, {{}} for a behaviour without parameters)")
        bindings = _bindings(raw["bindings"], behavior.parameters, f"{at}.bindings", f"behaviour {brief(behavior.name)}")
        states[state_name] = State(behavior, bindings)
    features = []
    raw_features = entry.get("features", [])
    if not isinstance(raw_features, list):
        raise ValueError("features: must be a list")
    for i, raw in enumerate(raw_features):
        if not isinstance(raw, dict):
            raise ValueError(f"features[{i}]: must be an object")
        try:
            feature = Feature.from_dict({k: v for k, v in raw.items() if k != "bindings"})
        except Error as exc:
            raise ValueError(f"features[{i}]: {exc}") from None
        bindings = _bindings(raw.get("bindings", {}), feature.parameters, f"features[{i}].bindings", f"feature {brief(feature.name)}")
        features.append(FeatureUse(feature, bindings))
    learner_params = entry.get("learner", {})
    if not isinstance(learner_params, dict) or set(learner_params) - set(TransitionLearner().get_params()):
        raise ValueError(f"learner: must be an object with keys among {sorted(TransitionLearner().get_params())}")
    learner = TransitionLearner(**learner_params)
    learner.validate()
    auto = Automaton(name, states, features, parameters=params, learner=learner)
    auto.world = world
    raw_examples = entry.get("examples", [])
    if not isinstance(raw_examples, list) or len(raw_examples) > MAX_EXAMPLES:
        raise ValueError(f"examples: must be a list of at most {MAX_EXAMPLES}")
    examples = []
    known = set(auto.state_names)
    for i, raw in enumerate(raw_examples):
        try:
            example = Example.from_dict(raw)
            for s in (example.state, example.next_state):
                if s not in known:
                    raise ValueError(f"names unknown state {brief(s)}")
            check_vector(auto.features, example.features)
        except (Error, ValueError) as exc:
            raise ValueError(f"examples[{i}]: {exc}") from None
        examples.append(example)
    auto.examples = ExampleSet.of(examples)
    trees = entry.get("trees")
    if trees is not None:
        if not isinstance(trees, dict):
            raise ValueError("trees: must be an object or null")
        compiled = {}
        for key, raw in trees.items():
            if key not in (auto.state_names if not learner.stateless else (SHARED,)):
                raise ValueError(f"trees.{cut(key)}: no such state")
            try:
                tree = TransitionTree.from_dict(raw, params=learner.tree_params())
            except ValueError as exc:
                raise ValueError(f"trees.{cut(key)}: {exc}") from None
            if tree.n_features_in_ != auto.encoder.width or set(tree.classes_) - set(auto.state_names):
                raise ValueError(f"trees.{cut(key)}: tree does not fit the automaton's features or states")
            compiled[key] = tree
        auto.use_trees(compiled)
    built[name] = auto
    return auto


def _world(entry: Mapping[str, Any]) -> dict[str, Any] | None:
    """The entry's world, ``{"id", "params"}`` or null. Only its form is checked: a library reads
    without the world's package installed, and whoever makes the world checks the id and values."""
    if "world" not in entry:
        raise ValueError('world: missing (the world it was taught in, {"id": ..., "params": {...}}, or null)')
    world = entry["world"]
    if world is None:
        return None
    if not isinstance(world, dict) or set(world) != {"id", "params"}:
        raise ValueError(f"world: must be null or an object with 'id' and 'params', got {brief(world)}")
    if not isinstance(world["id"], str) or not ID_PATTERN.match(world["id"]):
        raise ValueError(f"world.id: must look like 'namespace/Name-v0', got {brief(world['id'])}")
    params = world["params"]
    if not isinstance(params, dict):
        raise ValueError(f"world.params: must be an object, got {brief(params)}")
    for key, value in params.items():
        if not key.isidentifier() or not (value is None or isinstance(value, (bool, int, str)) or isinstance(value, float) and math.isfinite(value)):
            raise ValueError(f"world.params.{cut(key)}: must be a parameter name with a number, text, true/false or null, got {brief(value)}")
    return {"id": world["id"], "params": dict(params)}


def _bindings(raw: Any, parameters: tuple[str, ...], where: str, what: str) -> dict[str, str]:
    """A state's or feature's bindings, every parameter of ``what`` bound (an unbound one cannot run)."""
    if not isinstance(raw, dict) or not all(isinstance(v, str) and v for v in raw.values()):
        raise ValueError(f"{where}: must map parameters to target names (or '$parameter'), got {brief(raw)}")
    unbound = [p for p in parameters if p not in raw]
    if unbound:
        raise ValueError(f"{where}: {what} has the parameters {unbound}, not bound here")
    return raw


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
    world = None if automaton.world is None else {"id": automaton.world["id"], "params": dict(automaton.world["params"])}
    return {"world": world, "parameters": list(automaton.parameters), "states": states, "features": features,
            "learner": automaton.learner.get_params(), "examples": automaton.examples.to_list(), "trees": trees}


_COMPACT = json.JSONEncoder(allow_nan=False, separators=(", ", ": "))


def dumps(doc: Mapping[str, Any]) -> str:
    """A library document as text: an automaton's fields one per line, and their items (states,
    features, examples, trees) one per line in compact JSON. As readable as an indented dump and
    written by the C encoder (``indent`` makes ``json`` fall back to Python: 10 times slower)."""
    compact = _COMPACT.encode

    def field(key: str, value: Any) -> str:
        if isinstance(value, list) and value:
            items = ",\n    ".join(compact(v) for v in value)
            return f"   {compact(key)}: [\n    {items}\n   ]"
        if isinstance(value, dict) and value:
            items = ",\n    ".join(f"{compact(k)}: {compact(v)}" for k, v in value.items())
            return f"   {compact(key)}: {{\n    {items}\n   }}"
        return f"   {compact(key)}: {compact(value)}"

    automata = [f"  {compact(name)}: {{\n" + ",\n".join(field(k, v) for k, v in entry.items()) + "\n  }"
                if isinstance(entry, dict) and entry else f"  {compact(name)}: {compact(entry)}"
                for name, entry in doc["automata"].items()]
    body = ",\n".join(automata)
    return (f'{{\n "format_version": {compact(doc["format_version"])},\n "automata": {{\n{body}\n }}\n}}' if automata
            else f'{{\n "format_version": {compact(doc["format_version"])},\n "automata": {{}}\n}}')


def _sub_automata(automaton: Automaton) -> list[Automaton]:
    """The automata of the states that :func:`to_entry` keeps, below ones first, each once."""
    order: list[Automaton] = []
    seen = {id(automaton)}
    stack: list[tuple[Automaton, bool]] = [(automaton, False)]
    while stack:
        node, expanded = stack.pop()
        if expanded:
            if node is not automaton:
                order.append(node)
            continue
        stack.append((node, True))
        used = node.examples.states()
        for name, state in reversed(node.states.items()):
            if name in used and isinstance(state.behavior, Automaton) and id(state.behavior) not in seen:
                seen.add(id(state.behavior))
                stack.append((state.behavior, False))
    return order


class Library:
    """A library file. Every call reads the file afresh, so several processes can share it.

    A save never replaces an entry that another process changed since this one read it (a lost
    update), unless asked to: see :meth:`save`.
    """

    def __init__(self, path: str | os.PathLike) -> None:
        try:
            self.path = check_path(path, "library")
        except ValueError as exc:
            raise LibraryError(str(exc)) from None

    @contextmanager
    def _locked(self) -> Iterator[None]:
        if len(self.path.name.encode("utf-8", "surrogatepass")) > NAME_MAX:
            raise LibraryError(f"{self.path}: the file name is longer than {NAME_MAX} bytes, more than file systems allow")
        try:
            target = write_target(self.path)
            if target.is_dir():
                raise LibraryError(f"{self.path}: is a folder, not a library file")
            target.parent.mkdir(parents=True, exist_ok=True)
            lock = open(sibling(target, ".lock"), "w")
        except OSError as exc:
            raise LibraryError(f"{self.path}: cannot lock the library for writing: {exc}") from None
        with lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            try:
                remove_stale_temporaries(target)  # left by writers killed before their rename
                yield
            finally:
                fcntl.flock(lock, fcntl.LOCK_UN)

    def _text(self) -> str | None:
        try:
            if self.path.is_dir():
                raise LibraryError(f"{self.path}: is a folder, not a library file")
            return self.path.read_text(encoding="utf-8")
        except FileNotFoundError:
            return None
        except (OSError, UnicodeDecodeError) as exc:
            raise LibraryError(f"{self.path}: cannot be read: {exc}") from None

    def _entries(self) -> dict[str, dict]:
        text = self._text()
        return {} if text is None else parse(text, str(self.path))

    def names(self) -> list[str]:
        """The automata in the library, sorted (the whole file is validated)."""
        return sorted(self._entries())

    def entries(self) -> dict[str, dict]:
        """Every stored JSON entry by name, from one read (the whole file is validated)."""
        return self._entries()

    def entry(self, name: str) -> dict:
        """The stored JSON entry of one automaton."""
        entries = self._entries()
        if name not in entries:
            raise LibraryError(f"{self.path}: no automaton named {brief(name)}; it has {brief(sorted(entries))}")
        return entries[name]

    def load(self, name: str) -> Automaton:
        """A fresh, runnable instance of the automaton ``name`` (its sub-automata fresh too)."""
        return self.load_with_entry(name)[0]

    def load_with_entry(self, name: str) -> tuple[Automaton, dict]:
        """:meth:`load` and :meth:`entry` from one read of the file, so the two always match.

        The JSON, the reference graph and ``name`` with every automaton below it are validated;
        the rest of the file is validated by :meth:`names`, :meth:`save` and ``hfa library validate``.
        """
        text = self._text()
        entries = {} if text is None else _document(text, str(self.path))[0]
        if name not in entries:
            raise LibraryError(f"{self.path}: no automaton named {brief(name)}; it has {brief(sorted(entries))}")
        built: dict[str, Automaton] = {}
        automaton = _build(name, entries, str(self.path), built)
        for sub_name, sub in built.items():
            sub.library_version = entry_version(entries[sub_name])
        return automaton, entries[name]

    def save(self, automaton: Automaton, *, overwrite: bool = False) -> None:
        """Add or replace ``automaton`` and the sub-automata it uses, atomically.

        Each entry written is compared with the file as it is now, under the lock:

        - an entry the file does not have, or has unchanged since ``automaton`` (or that sub-automaton)
          was loaded or last saved, is written;
        - a sub-automaton unchanged here whose entry another process changed meanwhile is left as
          the file has it, and the saved automaton uses that newer entry (a retrained part is kept);
        - an entry changed both here and in the file is a conflict: :class:`SaveConflict` names them
          and nothing is written, unless ``overwrite`` is true;
        - ``automaton`` itself, if it was built here rather than loaded, replaces the file's entry
          of that name (saving a name is asking for it), as ``overwrite`` does.
        """
        with self._locked():
            text = self._text()
            entries, built = ({}, {}) if text is None else _validate(text, str(self.path))
            written: dict[str, tuple[Automaton, dict]] = {}
            conflicts = []
            for sub in [*_sub_automata(automaton), automaton]:
                entry, current = to_entry(sub), entries.get(sub.name)
                if current == entry:  # the same here and in the file: nothing to write (and nothing to hash)
                    written.pop(sub.name, None)
                    continue
                now = None if current is None else entry_version(current)
                if now is None or now == sub.library_version or overwrite or (sub is automaton and sub.library_version is None):
                    written[sub.name] = (sub, entry)
                elif sub is not automaton and entry_version(entry) == sub.library_version:
                    written.pop(sub.name, None)  # unchanged here, changed there: keep the file's newer entry
                else:
                    conflicts.append(sub.name)
            if conflicts:
                raise SaveConflict(f"{self.path}: not saved: {brief(conflicts)} changed in the file since this process read "
                                   f"{'it' if len(conflicts) == 1 else 'them'} and here too; reload them, or save with overwrite")
            for name, (_, entry) in written.items():
                entries[name] = entry
            self._write(entries, changed=written, built=built)
            for sub, entry in written.values():
                sub.library_version = entry_version(entry)

    def migrate(self, world: Mapping[str, Any] | None = None) -> dict[str, int]:
        """Rewrite the file in the current format version, atomically (the file is validated first).

        ``world`` (``{"id", "params"}``), if given, is written into the entries that name no world,
        as version 1 entries do not. Returns the version the file had and the number of entries named.
        """
        with self._locked():
            text = self._text()
            if text is None:
                raise LibraryError(f"{self.path}: no such file")
            entries, version = _document(text, str(self.path), notice=False)
            built: dict[str, Automaton] = {}
            for name in entries:
                _build(name, entries, str(self.path), built)
            named = []
            if world is not None:
                try:
                    world = _world({"world": world})
                except ValueError as exc:
                    raise LibraryError(f"{self.path}: cannot name the world: {exc}") from None
                named = [name for name, entry in entries.items() if entry["world"] is None]
                for name in named:
                    entries[name] = {"world": world, **{k: v for k, v in entries[name].items() if k != "world"}}
            self._write(entries, changed=(), built=built)
            return {"from_version": version, "n_automata": len(entries), "n_named": len(named)}

    def delete(self, name: str) -> None:
        """Remove an automaton that no other automaton uses."""
        with self._locked():
            entries = self._entries()
            if name not in entries:
                raise LibraryError(f"{self.path}: no automaton named {brief(name)}")
            users = [n for n, e in entries.items() if name in _refs(e)]
            if users:
                raise LibraryError(f"{self.path}: {brief(name)} is used by {brief(users)}; delete those first")
            del entries[name]
            self._write(entries, changed=())

    def _write(self, entries: dict[str, dict], *, changed: Iterable[str], built: Mapping[str, Automaton] | None = None) -> None:
        """Write ``entries``, whose unchanged part was validated when read: only the ``changed``
        entries and the automata that use them are built again (the others are taken from ``built``)."""
        doc = {"format_version": FORMAT_VERSION, "automata": entries}
        source = str(self.path)
        try:
            text = dumps(doc)
            if loads_strict(text) != doc:
                raise ValueError("it does not read back as what was written")
        except ValueError as exc:  # never write what could not be read back
            raise LibraryError(f"{source}: refusing to write a document that does not read back: {exc}") from None
        _check_graph(entries, source)
        again = _users(changed, entries)
        fresh = {name: auto for name, auto in (built or {}).items() if name not in again}
        for name in again:
            _build(name, entries, source, fresh)
        try:
            write_atomic(self.path, text + "\n")
        except OSError as exc:
            raise LibraryError(f"{self.path}: cannot be written: {exc}") from None
