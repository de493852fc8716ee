"""Behaviours: the interface, and the stock atomic behaviours."""

from hfa.behaviors.atomic import ATOMIC, Act, Idle, Stop, TurnLeft, TurnRight, WalkForward, WalkForwardLeft, WalkForwardRight, action, make_atomic, register_atomic
from hfa.behaviors.base import Behavior

__all__ = ["ATOMIC", "Act", "Behavior", "Idle", "Stop", "TurnLeft", "TurnRight", "WalkForward", "WalkForwardLeft", "WalkForwardRight", "action", "make_atomic", "register_atomic"]
