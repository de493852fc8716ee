"""Errors raised on purpose by :mod:`humanoid`; all derive from :class:`Error`."""

from hfa.errors import Error as _HfaError


class Error(_HfaError):
    """Base class of every error raised on purpose by :mod:`humanoid`."""


class DependencyNotInstalled(Error, ImportError):
    """An optional simulator (pybullet, pinocchio) is missing; the message says what to install."""


class KinematicsError(Error, ValueError):
    """A kinematic query names an unknown frame or joint, or inverse kinematics did not converge."""
