"""Errors raised on purpose by :mod:`teleop`; all derive from :class:`hfa.errors.Error`."""

from hfa.errors import Error as _HfaError


class Error(_HfaError):
    """Base class of every error raised on purpose by :mod:`teleop`."""


class SessionError(Error, ValueError):
    """A directive is not valid now (unknown state, no examples to test, no library to save to)."""


class JournalError(Error, ValueError):
    """A journal is unreadable, corrupt before its last line, or its replay diverged; names file and line."""


class DemoError(Error, ValueError):
    """A demonstration file is invalid or its replay differs; names the file, the field and the value."""


class ReplayDiverged(Error, RuntimeError):
    """Replaying recorded directives produced other examples than were recorded (the world is not reproducible)."""


class ExportError(Error, ValueError):
    """A demonstration cannot be exported as asked; names the file, the field or the path, and the value."""
