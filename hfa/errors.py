"""One base error for the whole toolkit, the few specific kinds callers catch, and :func:`brief`.

Every package's errors derive from :class:`Error` (``teleop.errors``, ``shaping.errors``), so a
command that turns :class:`Error` into one line covers them all.
"""

import reprlib

_REPR = reprlib.Repr()
_REPR.maxstring = _REPR.maxother = 80
_REPR.maxlist = _REPR.maxtuple = _REPR.maxdict = _REPR.maxset = 8
_REPR.maxlevel = 3


def brief(value: object) -> str:
    """``repr(value)`` cut to about 80 characters, nested at most 3 deep.

    Refusals quote the offending value; a 5-million-character name must not become 20 MB on
    stderr, and a value nested 100,000 deep must not raise ``RecursionError`` while being shown.
    """
    text = _REPR.repr(value)
    if isinstance(value, (str, bytes)) and len(value) > _REPR.maxstring:
        return f"{text} ({len(value)} characters)"
    return text


def cut(text: str, limit: int = 80) -> str:
    """``text`` itself if short, else its first ``limit`` characters and its length: for names in places."""
    return text if len(text) <= limit else f"{text[:limit]}...({len(text)} characters)"


class Error(Exception):
    """Base class of every error raised on purpose by the toolkit (:mod:`hfa` and the packages on it)."""


class FeatureError(Error, ValueError):
    """A feature vector does not match what an automaton declares."""


class DefinitionError(Error, ValueError):
    """An automaton's definition is invalid: a state or feature name, a binding, a parameter."""


class RecursionRefused(DefinitionError):
    """A state would make an automaton its own descendant."""


class UnboundParameter(Error, ValueError):
    """An automaton was run with a parameter not bound down to a target."""


class LibraryError(Error, ValueError):
    """A library file is unreadable or invalid; the message names the file, the place and why."""


class SaveConflict(LibraryError):
    """A save would replace library entries that another process changed since this one read them."""


class NotFitted(Error, RuntimeError):
    """A learner was asked to predict before it was fitted."""


class RegistryError(Error, ValueError):
    """A world registration, a world id or a world parameter is invalid; the message names it."""


class FormatMigrated(UserWarning):
    """A file of an older format version was read as the current one (the file is unchanged until written).

    A warning, not an error: the ``hfa`` command prints it as one line on stderr.
    """


class DependencyNotInstalled(Error, ImportError):
    """An optional package a world needs is missing; the message says what to install."""
