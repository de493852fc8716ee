"""The journal: every record of a session appended to a JSON-lines file as it happens.

:class:`Journal` is an observer (``session.subscribe(Journal(path), past=True)``): each record is
one line, written with a single ``write`` and fsynced before the session's call returns, so a
directive the caller saw acknowledged survives a crash at any later moment. :func:`resume`
rebuilds the session by replaying the records in the world (the same seeds give the same world),
checks that every directive adds the examples the journal holds, and goes on appending to the same
file. A half-written last line (the process died inside a write) is detected, cut off and
reported; a bad line anywhere else is corruption and refused. Format: ``docs/teleop.md``.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hfa.errors import brief
from hfa.files import check_path, loads_strict
from hfa.world import World
from teleop.errors import Error, JournalError
from teleop.events import check_begin, check_event, declared_features, state_names
from teleop.session import Session

FORMAT = "hfa-teleop-journal"
FORMAT_VERSION = 1


class Journal:
    """Append a session's records to ``path``, one fsynced JSON line each.

    Args:
        path: The journal file. A new journal refuses an existing file.
        append: Continue an existing journal (as :func:`resume` does); ``next_seq`` is the next line's number.
    """

    def __init__(self, path: str | os.PathLike, *, append: bool = False, next_seq: int = 0) -> None:
        self.path = _path(path)
        flags = os.O_WRONLY | os.O_APPEND | (0 if append else os.O_CREAT | os.O_EXCL)
        try:
            self._fd: int | None = os.open(self.path, flags, 0o644)
        except FileExistsError:
            raise JournalError(f"{self.path}: a journal already exists there; resume it or choose another path") from None
        except OSError as exc:
            raise JournalError(f"{self.path}: cannot be opened for writing: {exc}") from None
        if not append:
            dir_fd = os.open(self.path.parent, os.O_RDONLY)
            try:
                os.fsync(dir_fd)
            finally:
                os.close(dir_fd)
        self.seq = next_seq

    def __call__(self, record: dict[str, Any]) -> None:
        if self._fd is None:
            raise JournalError(f"{self.path}: the journal is closed")
        line = {"seq": self.seq, **record}
        if record.get("op") == "begin":
            line = {"format": FORMAT, "format_version": FORMAT_VERSION, **line}
        data = (json.dumps(line, separators=(",", ":"), allow_nan=False) + "\n").encode()
        written = os.write(self._fd, data)
        if written != len(data):
            raise JournalError(f"{self.path}: short write ({written} of {len(data)} bytes)")
        os.fsync(self._fd)
        self.seq += 1

    def close(self) -> None:
        """Close the file; safe to call twice."""
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None


def _path(path: str | os.PathLike) -> Path:
    try:
        return check_path(path, "journal")
    except ValueError as exc:
        raise JournalError(str(exc)) from None


@dataclass(frozen=True)
class JournalContents:
    """A journal as read: the begin record, the directive records, and what was cut off the end."""

    begin: dict[str, Any]
    records: list[dict[str, Any]]
    good_bytes: int
    skipped_line: int | None = None
    skipped_bytes: int = 0


def read(path: str | os.PathLike) -> JournalContents:
    """Read and validate a journal; a half-written last line is skipped and reported, not an error."""
    path = _path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise JournalError(f"{path}: cannot be read: {exc}") from None
    lines = data.split(b"\n")
    # ``lines[-1]`` is what follows the last newline: empty for a clean file, else a partial line.
    parsed: list[dict[str, Any]] = []
    offset, skipped_line, skipped_bytes = 0, None, 0
    for number, raw in enumerate(lines, start=1):
        last = number == len(lines)
        if last and not raw:
            break
        try:
            if last:
                raise ValueError("no newline at the end")
            record = loads_strict(raw.decode("utf-8"))
            if not isinstance(record, dict):
                raise ValueError("a line must hold one JSON object")
        except ValueError as exc:  # UnicodeDecodeError, and nesting too deep, are ValueErrors
            if last:
                skipped_line, skipped_bytes = number, len(raw)
                break
            raise JournalError(f"{path}:{number}: not a journal record ({exc})") from None
        parsed.append(record)
        offset += len(raw) + 1
    if not parsed:
        raise JournalError(f"{path}: no complete begin record; there is nothing to resume")
    begin = parsed[0]
    if begin.get("format") != FORMAT or begin.get("format_version") != FORMAT_VERSION or begin.get("op") != "begin":
        raise JournalError(f"{path}:1: not an {FORMAT} version {FORMAT_VERSION} begin record "
                           f"(format={begin.get('format')!r}, format_version={begin.get('format_version')!r}, op={begin.get('op')!r})")
    try:
        begin = check_begin(begin, f"{path}:1")
    except ValueError as exc:
        raise JournalError(str(exc)) from None
    states, features, tick, records = state_names(begin), declared_features(begin), 0, []
    for number, record in enumerate(parsed, start=1):
        if record.get("seq") != number - 1:
            raise JournalError(f"{path}:{number}.seq: expected {number - 1}, got {record.get('seq')!r} (lines lost or reordered)")
        if number == 1:
            continue
        try:
            record = check_event(record, f"{path}:{number}", states, features, tick)
        except ValueError as exc:
            raise JournalError(str(exc)) from None
        tick = record["tick"]
        records.append(record)
    return JournalContents(begin, records, offset, skipped_line, skipped_bytes)


@dataclass(frozen=True)
class ResumeReport:
    """What :func:`resume` found and did."""

    path: str
    n_records: int
    tick: int
    skipped_line: int | None
    skipped_bytes: int

    def __str__(self) -> str:
        cut = f"; cut off a half-written line {self.skipped_line} ({self.skipped_bytes} bytes)" if self.skipped_line else ""
        return f"{self.path}: resumed {self.n_records} records up to tick {self.tick}{cut}"


def resume(path: str | os.PathLike, *, world: World | None = None, library: str | os.PathLike | None = None) -> tuple[Session, ResumeReport]:
    """Rebuild the session a journal records and keep journaling to it.

    Args:
        path: The journal.
        world: The world to replay in (default: built from the journal's world spec).
        library: The library (default: the one the journal names, if that is an existing file or
            lies in the journal's folder: a journal from elsewhere must not decide where this
            process writes, or make folders).

    Raises:
        JournalError: the journal is corrupt, or replaying it does not give the examples it holds.
    """
    path = _path(path)
    contents = read(path)
    recorded = contents.begin.get("library")
    if library is None and recorded is not None and not (Path(recorded).is_file() or Path(recorded).resolve().parent == path.resolve().parent):
        raise JournalError(f"{path}:1.library: the journal names the library {brief(recorded)}, which is neither an existing file "
                           "nor in the journal's folder; pass the library to resume into explicitly")
    if contents.skipped_line is not None:
        with open(path, "r+b") as f:
            f.truncate(contents.good_bytes)
            f.flush()
            os.fsync(f.fileno())
    try:
        session = Session.from_begin(contents.begin, world=world, library=library)
    except Error as exc:
        raise JournalError(f"{path}:1: {exc}") from None
    for number, record in enumerate(contents.records, start=2):
        try:
            session.apply(record, save=False)
        except Error as exc:
            session.close()
            raise JournalError(f"{path}:{number}: replay diverged: {exc}") from None
    session.subscribe(Journal(path, append=True, next_seq=len(contents.records) + 1))
    report = ResumeReport(str(path), len(contents.records), session.tick, contents.skipped_line, contents.skipped_bytes)
    return session, report
