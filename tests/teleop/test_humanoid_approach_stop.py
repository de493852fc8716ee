"""The shipped hierarchy demonstration on the simulated humanoid (slow: ``-m humanoid``).

Replays ``demos/approach-and-stop.json`` ("approach", then "approach until the ball is big enough,
then stop" on top of it) and runs the top automaton: the robot must come to a stop 15-40 cm from
the ball without touching the pillar.
"""

from pathlib import Path

import pybullet as p
import pytest

from hfa.library import Library
from teleop import demonstration, worlds

pytestmark = pytest.mark.humanoid
DEMO = Path(__file__).parents[2] / "demos" / "approach-and-stop.json"


@pytest.fixture(scope="module")
def library(tmp_path_factory):
    lib = tmp_path_factory.mktemp("humanoid") / "library.json"
    phases = demonstration.replay(demonstration.load(DEMO), library=lib)
    assert [(ph["name"], ph["examples_match"]) for ph in phases] == [("approach", True), ("approach_and_stop", True)]
    return lib


@pytest.mark.parametrize("start", [1, 3])
def test_the_robot_stops_short_of_the_ball_without_touching_the_pillar(library, start):
    world = worlds.make_world({"kind": "humanoid", "params": {}})
    try:
        worlds.reset(world, seed=200 + start, start=start)
        top = Library(library).load("approach_and_stop")
        top.start(world)
        touched, stopped_s = False, 0.0
        while world.time_s < 60.0 and stopped_s < 3.0 and not world.fallen():
            top.pulse(world)
            world.tick()
            touched |= bool(p.getClosestPoints(world.robot.body_id, world.field.pillar_id, 0.0, physicsClientId=world.client_id))
            stopped_s = stopped_s + world.tick_s if top.current == "stop" else 0.0
        assert top.current == "stop" and stopped_s >= 3.0
        assert not world.fallen() and not touched
        assert 0.15 < world.ball_distance_m() < 0.40
    finally:
        worlds.close(world)
