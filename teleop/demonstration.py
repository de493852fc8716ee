"""Demonstration files: the directives of one or more sessions, enough to replay them exactly.

A demonstration is the world (registry id and parameters; every phase runs in the same world) and a list
of phases, one per session, in order: each phase has the session's ``begin`` fields (automaton
name, states, features, learner, seed, start, starting examples, the digests of the library
automata it uses) and its directives stamped with the session's tick. Replaying a phase rebuilds
the session, advances the simulated clock to each directive's tick and performs it, so a
deterministic world gives the same examples and the same automaton; each phase records the digest
of its final examples to check that. A later phase may use an automaton an earlier phase saved
(the paper's hierarchy). Files are JSON, validated on load (errors name the file, the field and
the value), never executed; format in ``docs/teleop.md``.
"""

from __future__ import annotations

import json
import os
import warnings
from typing import Any, Callable, Mapping, Sequence

from hfa.errors import FormatMigrated, brief
from hfa.files import check_path, loads_strict, write_atomic
from hfa.world import World
from teleop import worlds
from teleop.errors import DemoError, Error
from teleop.events import BEGIN_FIELDS, OPTIONAL_BEGIN_FIELDS, check_begin, check_event, check_name, check_tick, declared_features, examples_digest, state_names
from teleop.session import Session

FORMAT = "hfa-demo"
FORMAT_VERSION = 1
PHASE_FIELDS = (*[f for f in BEGIN_FIELDS if f != "world"], "events", "end_tick", "n_examples", "examples_sha256")


def build(world_spec: Mapping[str, Any], sessions: Sequence[Session], *, note: str = "") -> dict[str, Any]:
    """The demonstration of ``sessions`` (in the order they ran) in the world ``world_spec``."""
    phases = []
    for s in sessions:
        phase = s.demonstration()
        if phase.pop("world") != dict(world_spec):
            raise DemoError(f"session {s.name!r} ran in another world than {world_spec!r}")
        phases.append(phase)
    doc = {"format": FORMAT, "format_version": FORMAT_VERSION, "world": dict(world_spec), "note": note, "phases": phases}
    return check(doc, "<demonstration>")


def from_journals(paths: Sequence[str | os.PathLike], *, note: str = "") -> dict[str, Any]:
    """The demonstration of the sessions the journals record, in order (each is resumed, so replayed)."""
    from teleop.journal import resume

    sessions = []
    try:
        for path in paths:
            session, _ = resume(path)
            sessions.append(session)
        spec = sessions[0].records[0]["world"] if sessions else None
        if spec is None:
            raise DemoError(f"{paths[0] if paths else 'no journal'}: the journal names no world kind, so it cannot be replayed")
        return build(spec, sessions, note=note)
    finally:
        for session in sessions:
            session.close()


def write(path: str | os.PathLike, demo: Mapping[str, Any]) -> None:
    """Write a demonstration atomically (it is checked first)."""
    check(demo, str(path))
    try:
        write_atomic(check_path(path, "demonstration"), json.dumps(demo, indent=1, allow_nan=False) + "\n")
    except (OSError, ValueError) as exc:
        raise DemoError(f"{path}: cannot be written: {exc}") from None


def load(path: str | os.PathLike) -> dict[str, Any]:
    """Read and validate a demonstration file; :class:`DemoError` names the file, field and value."""
    try:
        text = check_path(path, "demonstration").read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise DemoError(f"{path}: cannot be read: {exc}") from None
    try:
        doc = loads_strict(text)
    except ValueError as exc:
        raise DemoError(f"{path}: not a valid JSON document: {exc}") from None
    doc = check(doc, str(path))
    if worlds.is_legacy(doc["world"]):
        spec = worlds.check_spec(doc["world"])
        warnings.warn(f"{path}: world {doc['world']!r} is the old form, read as {spec!r}; write \"world\": {json.dumps(spec)} in the file "
                      "to name it by id", FormatMigrated, stacklevel=2)
    return doc


def check(doc: Any, source: str) -> dict[str, Any]:
    """Validate a demonstration document; returns it."""
    try:
        return _check(doc)
    except ValueError as exc:
        raise DemoError(f"{source}: {exc}") from None


def _check(doc: Any) -> dict[str, Any]:
    if not isinstance(doc, dict):
        raise ValueError("the top level must be an object")
    if doc.get("format") != FORMAT or doc.get("format_version") != FORMAT_VERSION:
        says = ", ".join(f"{key} {brief(doc[key])}" if key in doc else f"no {key}" for key in ("format", "format_version"))
        raise ValueError(f"format/format_version: this toolkit reads {FORMAT!r} version {FORMAT_VERSION}, the file has {says}")
    unknown = set(doc) - {"format", "format_version", "world", "note", "phases"}
    if unknown:
        raise ValueError(f"unknown top-level fields {brief(sorted(unknown))}")
    if not isinstance(doc.get("note", ""), str):
        raise ValueError(f"note: must be a string, got {brief(doc['note'])}")
    world = worlds.check_spec(doc.get("world"), "world")
    phases = doc.get("phases")
    if not isinstance(phases, list) or not phases:
        raise ValueError("phases: must be a non-empty list")
    for i, phase in enumerate(phases):
        where = f"phases[{i}]"
        if not isinstance(phase, dict):
            raise ValueError(f"{where}: must be an object")
        missing = [k for k in PHASE_FIELDS if k not in phase]
        unknown = set(phase) - set(PHASE_FIELDS) - set(OPTIONAL_BEGIN_FIELDS)
        if missing or unknown:
            raise ValueError(f"{where}: missing fields {missing}, unknown fields {brief(sorted(unknown))}")
        check_begin({**{k: phase[k] for k in (*BEGIN_FIELDS, *OPTIONAL_BEGIN_FIELDS) if k != "world" and k in phase}, "world": world}, where)
        events = phase["events"]
        if not isinstance(events, list) or len(events) > 1_000_000:
            raise ValueError(f"{where}.events: must be a list")
        states, features, tick = state_names(phase), declared_features(phase), 0
        for j, event in enumerate(events):
            tick = check_event(event, f"{where}.events[{j}]", states, features, tick)["tick"]
        check_tick(phase["end_tick"], f"{where}.end_tick")
        value = phase["n_examples"]
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise ValueError(f"{where}.n_examples: {brief(value)} is not a whole number >= 0")
        if phase["end_tick"] < tick:
            raise ValueError(f"{where}.end_tick: {phase['end_tick']} is before the last event's tick {tick}")
        digest = phase["examples_sha256"]
        if not isinstance(digest, str) or len(digest) != 64 or set(digest) - set("0123456789abcdef"):
            raise ValueError(f"{where}.examples_sha256: {brief(digest)} is not a SHA-256 hex digest")
    return doc


def duration_s(demo: Mapping[str, Any]) -> float:
    """Simulated time the demonstration takes, all phases together."""
    return sum(phase["end_tick"] for phase in demo["phases"]) * worlds.tick_s(demo["world"])


def replay(demo: Mapping[str, Any], *, library: str | os.PathLike, save_name: str | None = None, world: World | None = None,
           on_phase: Callable[[int, Session], None] | None = None,
           on_tick: Callable[[int, Session], None] | None = None) -> list[dict[str, Any]]:
    """Replay every phase in the simulator, saving to ``library`` where the demonstrator saved.

    Args:
        save_name: Name to give the last phase's automaton (default: the recorded name).
        world: The world to replay in (default: built from the demonstration's spec).
        on_phase: Called with each phase's index and session before its events are replayed.
        on_tick: Called with the phase's index and the session after every tick (before the
            directives of the next tick), for observers of the whole run (``hfa export``).

    Returns one summary per phase: name, number of examples, whether they equal the recorded ones.
    """
    demo = check(demo, "<demonstration>")
    if save_name is not None:
        check_name(save_name, "save_name")
    own = world is None
    world = worlds.make_world(demo["world"]) if own else world
    out = []
    try:
        for i, phase in enumerate(demo["phases"]):
            begin = {k: phase[k] for k in (*BEGIN_FIELDS, *OPTIONAL_BEGIN_FIELDS) if k != "world" and k in phase} | {"world": demo["world"]}
            events = phase["events"]
            if save_name is not None and i == len(demo["phases"]) - 1:
                begin["name"] = save_name
                events = [e | {"name": save_name} if e["op"] == "save" else e for e in events]
            try:
                session = Session.from_begin(begin, world=world, library=library)
                if on_phase is not None:
                    on_phase(i, session)
                for event in events:
                    _advance(session, event["tick"], None if on_tick is None else lambda: on_tick(i, session))
                    session.apply(event)
                _advance(session, phase["end_tick"], None if on_tick is None else lambda: on_tick(i, session))
            except Error as exc:
                raise DemoError(f"phases[{i}] ({phase['name']!r}): {exc}") from None
            examples = session.automaton.examples.to_list()
            out.append({"name": session.name, "n_examples": len(examples), "end_tick": session.tick,
                        "examples_match": examples_digest(examples) == phase["examples_sha256"],
                        "saved": any(e["op"] == "save" for e in phase["events"])})
            session.close()
    finally:
        if own:
            worlds.close(world)
    return out


def _advance(session: Session, tick: int, on_tick: Callable[[], None] | None) -> None:
    """Step the session to ``tick`` (an earlier one is left to :meth:`Session.apply` to refuse)."""
    if on_tick is None:
        session.step(max(0, tick - session.tick))
        return
    while session.tick < tick:
        session.step(1)
        on_tick()
