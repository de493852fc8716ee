"""Shared fixtures of the teleop tests."""

import pytest

from teleop.recording import BALL_SERVO_FEATURES, BALL_SERVO_STATES
from teleop.session import Session
from teleop.worlds import make_world

TOY = {"kind": "toy", "params": {}}


@pytest.fixture
def library(tmp_path):
    return tmp_path / "library.json"


@pytest.fixture
def session(library):
    """A ball-servo session in the toy world at start pose 1 (ball 20 degrees left)."""
    s = Session(make_world(TOY), name="servo", states=BALL_SERVO_STATES, features=BALL_SERVO_FEATURES, library=library,
                seed=1, start=1, world_spec=TOY)
    yield s
    s.close()
