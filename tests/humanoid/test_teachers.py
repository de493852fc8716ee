"""The humanoid's own scripted teachers, found through the registry by its world id."""

import pytest

from hfa import registry, toy
from hfa.demonstrators import STOP_DISTANCE_M, ForwardLRDemonstrator, StopWhenBig
from hfa.errors import RegistryError
from humanoid.teachers import ball_size_at


def test_stop_when_big_uses_the_ball_size_with_hysteresis():
    d = registry.demonstrator("humanoid/BallField-v1", "stop_when_big")
    assert isinstance(d, StopWhenBig) and d.stop_size_px == ball_size_at(STOP_DISTANCE_M) == ball_size_at(0.27)
    near, far = ball_size_at(0.25), ball_size_at(0.5)
    assert d.choose("approach", {"ball_size": near, "ball_visible": True}) == "stop"
    assert d.choose("approach", {"ball_size": far, "ball_visible": True}) == "approach"
    assert d.choose("stop", {"ball_size": ball_size_at(0.29), "ball_visible": True}) == "stop"
    assert d.choose("stop", {"ball_size": 0.0, "ball_visible": False}) == "approach"
    assert ball_size_at(0.5) * 4 == ball_size_at(0.25)


def test_the_monolithic_teacher_servos_until_the_ball_is_big():
    d = registry.demonstrator("humanoid/BallField-v1", "stop_when_big", servo=ForwardLRDemonstrator())
    assert d.choose("start", {"ball_size": ball_size_at(1.0), "ball_visible": True, "ball_x": 100.0}) == "forwardL"
    assert d.choose("forwardL", {"ball_size": ball_size_at(0.2), "ball_visible": True, "ball_x": 100.0}) == "stop"


def test_each_world_stops_by_its_own_camera():
    """The toy's camera and ball are the humanoid's (640 px, 90 degrees, 5 cm): the same threshold, each computed by its world."""
    assert registry.demonstrator("hfa/Toy-v0", "stop_when_big").stop_size_px == toy.stop_when_big().stop_size_px == ball_size_at(0.27)


def test_a_world_without_the_teacher_is_refused_with_what_it_has():
    with pytest.raises(RegistryError, match=r"world humanoid/BallField-v1 registers no demonstrator 'go_to'; it has \['stop_when_big'\]"):
        registry.demonstrator("humanoid/BallField-v1", "go_to")
    with pytest.raises(RegistryError, match=r"world hfa/DoorKey-v0 registers no demonstrator 'stop_when_big'; it has \[\]"):
        registry.demonstrator("hfa/DoorKey-v0", "stop_when_big")
