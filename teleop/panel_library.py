"""The panel's library folder: list, delete, download and upload, all through :mod:`hfa.library`.

An uploaded file is validated with :func:`hfa.library.parse` and refused with the loader's own
message. An accepted one is merged: its automata are added to the library or replace those of the
same name, and the merged library is validated as a whole before anything is written, so a
refused upload leaves the library as it was.
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

from hfa.errors import LibraryError
from hfa.library import FORMAT_VERSION, Library, parse
from teleop.errors import SessionError
from teleop.session import choices

AUTOMATON = "automaton:"
"""How a state written as ``name=automaton:NAME`` names a library automaton."""


def parse_states(text: str) -> dict[str, dict[str, str]]:
    """``"left=turn_left, sub=automaton:ball_servo"`` (commas or new lines between states) as a session's states."""
    states: dict[str, dict[str, str]] = {}
    for part in (p.strip() for p in text.replace("\n", ",").split(",")):
        if not part:
            continue
        name, sep, ref = (s.strip() for s in part.partition("="))
        if not sep or not name or not ref:
            raise SessionError(f"states: {part!r} is not name=behaviour (e.g. left=turn_left or sub={AUTOMATON}NAME)")
        if name in states:
            raise SessionError(f"states: {name!r} is named twice")
        states[name] = {"automaton": ref[len(AUTOMATON):]} if ref.startswith(AUTOMATON) else {"atomic": ref}
    return states


def add_state(text: str, name: str, behaviour: str) -> tuple[str, str]:
    """``text`` with one more state running ``behaviour``, and that state's name.

    An empty ``name`` becomes the behaviour's own (a library automaton's name), numbered on if taken.
    """
    states = parse_states(text)
    base = name.strip() or (behaviour[len(AUTOMATON):] if behaviour.startswith(AUTOMATON) else behaviour)
    added, n = base, 2
    while not name.strip() and added in states:
        added, n = f"{base}{n}", n + 1
    if added in states:
        raise SessionError(f"states: {added!r} is named twice")
    line = f"{added}={behaviour}"
    parse_states(line)
    return (f"{text.rstrip().rstrip(',')},\n{line}" if states else line), added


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
