"""Errors raised on purpose by :mod:`shaping`: one base class and the few kinds callers catch."""


class Error(Exception):
    """Base class of every error raised on purpose by :mod:`shaping`."""


class ParameterError(Error, ValueError):
    """A constructor argument is out of its documented range; the message names it and its value."""


class MessageError(Error, ValueError):
    """A message or classifier string is malformed (wrong length, symbol or tag)."""


class NotInitialised(Error, RuntimeError):
    """The population was asked for before :meth:`ClassifierSystem.reset` or the first step."""
