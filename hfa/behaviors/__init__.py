"""Behaviours: the interface, and the stock atomic behaviours."""

from hfa.behaviors.atomic import ATOMIC, Idle, Stop, TurnLeft, TurnRight, WalkForward, make_atomic, register_atomic
from hfa.behaviors.base import Behavior

__all__ = ["ATOMIC", "Behavior", "Idle", "Stop", "TurnLeft", "TurnRight", "WalkForward", "make_atomic", "register_atomic"]
