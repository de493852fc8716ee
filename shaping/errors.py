"""Errors raised on purpose by :mod:`shaping`: one base class and the few kinds callers catch.

The base derives from :class:`hfa.errors.Error`, the toolkit's one error root, so ``hfa``'s
command line shows any of them as one line.
"""

from hfa.errors import Error as _HfaError


class Error(_HfaError):
    """Base class of every error raised on purpose by :mod:`shaping`."""


class ParameterError(Error, ValueError):
    """A constructor argument is out of its documented range; the message names it and its value."""


class MessageError(Error, ValueError):
    """A message or classifier string is malformed (wrong length, symbol or tag)."""


class NotInitialised(Error, RuntimeError):
    """The population was asked for before :meth:`ClassifierSystem.reset` or the first step."""
