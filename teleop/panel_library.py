"""The panel's library folder (list, delete, download, upload, all through :mod:`hfa.library`) and what the form builds from it.

A state of a new automaton is written ``name=behaviour``; a library automaton with parameters is
bound to the world's targets in the same line, ``go_key=automaton:go_to(target=key)``.

An uploaded file is validated with :func:`hfa.library.parse` and refused with the loader's own
message. An accepted one is merged: its automata are added to the library or replace those of the
same name, and the merged library is validated as a whole before anything is written, so a
refused upload leaves the library as it was.
"""

from __future__ import annotations

import itertools
import json
import re
import tempfile
from pathlib import Path
from typing import Any

from hfa.errors import LibraryError
from hfa.library import FORMAT_VERSION, Library, parse
from teleop.errors import SessionError
from teleop.session import choices

AUTOMATON = "automaton:"
"""How a state written as ``name=automaton:NAME`` names a library automaton."""


_STATE_SPLIT = re.compile(r",(?![^()]*\))")
"""Commas between states, not those between the bindings in ``go_to(a=key, b=door)``."""


def parse_bindings(text: str, where: str) -> dict[str, str]:
    """``"target=key, side=left"`` as ``{parameter: target}``; SessionError names ``where``."""
    bindings: dict[str, str] = {}
    for part in (p.strip() for p in text.split(",")):
        if not part:
            continue
        param, sep, target = (s.strip() for s in part.partition("="))
        if not sep or not param.isidentifier() or not target:
            raise SessionError(f"{where}: {part!r} is not parameter=target (e.g. target=key)")
        if param in bindings:
            raise SessionError(f"{where}: parameter {param!r} is bound twice")
        bindings[param] = target
    return bindings


def parse_states(text: str) -> dict[str, dict[str, Any]]:
    """``"left=turn_left, go_key=automaton:go_to(target=key)"`` (commas or new lines between states) as a session's states."""
    states: dict[str, dict[str, Any]] = {}
    for part in (p.strip() for p in _STATE_SPLIT.split(text.replace("\n", ","))):
        if not part:
            continue
        name, sep, ref = (s.strip() for s in part.partition("="))
        bound = re.fullmatch(r"([^()]+)\((.*)\)", ref)
        if not sep or not name or not ref or ("(" in ref and bound is None):
            raise SessionError(f"states: {part!r} is not name=behaviour (e.g. left=turn_left, sub={AUTOMATON}NAME or "
                               f"go_key={AUTOMATON}go_to(target=key))")
        if name in states:
            raise SessionError(f"states: {name!r} is named twice")
        bindings = parse_bindings(bound.group(2), f"states: {name!r}") if bound else {}
        ref = bound.group(1).strip() if bound else ref
        states[name] = {"automaton": ref[len(AUTOMATON):]} if ref.startswith(AUTOMATON) else {"atomic": ref}
        if bindings:
            states[name]["bindings"] = bindings
    return states


def add_state(text: str, name: str, behaviour: str, bindings: str = "") -> tuple[str, str]:
    """``text`` with one more state running ``behaviour`` (its parameters bound as ``bindings`` says), and that state's name.

    An empty ``name`` becomes the behaviour's own (a library automaton's name), numbered on if taken.
    """
    states = parse_states(text)
    base = name.strip() or (behaviour[len(AUTOMATON):] if behaviour.startswith(AUTOMATON) else behaviour)
    added, n = base, 2
    while not name.strip() and added in states:
        added, n = f"{base}{n}", n + 1
    if added in states:
        raise SessionError(f"states: {added!r} is named twice")
    bound = parse_bindings(bindings, f"state {added!r}")
    line = f"{added}={behaviour}" + (f"({', '.join(f'{k}={v}' for k, v in bound.items())})" if bound else "")
    parse_states(line)
    return (f"{text.rstrip().rstrip(',')},\n{line}" if states else line), added


def check_targets(bindings: dict[str, str], world, where: str) -> None:
    """Refuse a binding to a target the world does not have, naming it and the world's targets."""
    for param, target in bindings.items():
        if target not in world.targets:
            raise SessionError(f"{where}: {param}={target!r}: the world has no target {target!r}; its targets: {list(world.targets)}")


def feature_choices(world) -> dict[str, Any]:
    """The features a new automaton may use, by their label: a plain one by name, a parameterised one bound to each target (``visible(key)``)."""
    out: dict[str, Any] = {}
    for f in world.features:
        if not f.parameters:
            out[f.name] = f.name
            continue
        for combo in itertools.product(world.targets, repeat=len(f.parameters)):
            out[f"{f.name}({', '.join(combo)})"] = {**f.to_dict(), "bindings": dict(zip(f.parameters, combo))}
    return out


class LibraryOps:
    """What the library folder's buttons do, carried out by the control loop."""

    def __init__(self, path: Path, controls, world) -> None:
        self.path, self.controls, self.world = Path(path), controls, world
        self.refresh()

    def refresh(self) -> None:
        """Show the library's automata in the list and among the behaviours a state may run."""
        c = self.controls
        try:
            offer = choices(self.world, self.path)
            names = offer["automata"]
            c.library_md.content = f"`{self.path}`: {len(names)} automata" if self.path.exists() else f"`{self.path}` (no file yet)"
        except LibraryError as exc:
            offer, names = choices(self.world), []
            c.library_md.content = f"**The library cannot be read:** {exc}"
        c.entries.options = names or ["(empty)"]
        c.behaviour.options = [*offer["atomic"], *(AUTOMATON + n for n in names)]

    def delete(self, name: str) -> None:
        Library(self.path).delete(name)
        self.refresh()

    def download(self, client) -> None:
        if not self.path.exists():
            raise LibraryError(f"{self.path}: no library file yet; save an automaton first")
        client.send_file_download(self.path.name, self.path.read_bytes(), save_immediately=True)

    def upload(self, filename: str, content: bytes) -> None:
        """Merge an uploaded library into this one, or refuse it (the page shows the loader's message)."""
        try:
            incoming = parse(content.decode("utf-8"), filename)
            current = {} if not self.path.exists() else parse(self.path.read_text(encoding="utf-8"), str(self.path))
            merged = json.dumps({"format_version": FORMAT_VERSION, "automata": {**current, **incoming}})
            parse(merged, f"{self.path} with {filename} merged in")
        except UnicodeDecodeError as exc:
            raise LibraryError(f"{filename}: not UTF-8 text: {exc}") from None
        except LibraryError as exc:
            self.controls.library_md.content = f"**Upload refused:** {exc}"
            raise
        with tempfile.TemporaryDirectory() as tmp:
            staged = Path(tmp) / "uploaded.json"
            staged.write_text(merged, encoding="utf-8")
            source, target = Library(staged), Library(self.path)
            for name in incoming:
                target.save(source.load(name))
        self.refresh()
        self.controls.library_md.content += f" · merged {len(incoming)} from `{filename}`"
