"""One base error for the toolkit's core, and the few specific kinds callers catch."""


class Error(Exception):
    """Base class of every error raised on purpose by :mod:`hfa`."""


class FeatureError(Error, ValueError):
    """A feature vector does not match what an automaton declares."""


class RecursionRefused(Error, ValueError):
    """A state would make an automaton its own descendant."""


class UnboundParameter(Error, ValueError):
    """An automaton was run with a parameter not bound down to a target."""


class LibraryError(Error, ValueError):
    """A library file is unreadable or invalid; the message names the file, the place and why."""


class NotFitted(Error, RuntimeError):
    """A learner was asked to predict before it was fitted."""


class RegistryError(Error, ValueError):
    """A world registration, a world id or a world parameter is invalid; the message names it."""


class DependencyNotInstalled(Error, ImportError):
    """An optional package a world needs is missing; the message says what to install."""
