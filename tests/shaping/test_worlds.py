"""The AutonoMouse worlds: sensor bits from placed objects, kinematics, and the hfa World contract."""

import math

import pytest

from hfa.features import check_vector
from hfa.world import Motion, World
from shaping import autonomouse as am
from shaping.forgetful import ForgetfulWorld, RailWorld
from shaping.worlds import (ChaseEscapeWorld, ChaseFeedEscapeWorld, ChaseWorld, FindHiddenWorld, SearchWorld,
                            sonar_reading)

FOUR = (Motion.FORWARD, Motion.LEFT, Motion.RIGHT, Motion.STOP)
STILL_LIGHT = (1.0, 1.0, 0.0, 0.0)  # a light at (1, 1) that does not move


def check_world(world: World, *, seed: int = 3, n_ticks: int = 25) -> None:
    """The world contract: declared features match observations (a parameterised feature is
    measured for every target), seeded resets repeat, the clock advances by ``tick_s``, and every
    locomotion command but the arcs is accepted by the body, and the arcs are refused."""
    names = [f.name for f in world.features]
    assert len(names) == len(set(names))
    plain = tuple(f for f in world.features if not f.parameters)
    runs = []
    for _ in range(2):
        world.reset(seed=seed)
        assert world.time_s == 0.0
        trace = []
        for i, motion in zip(range(n_ticks), [*FOUR] * n_ticks):
            check_vector(plain, world.observe())
            for feature in (f for f in world.features if f.parameters):
                for target in world.targets:
                    feature.check(world.measure(feature.name, {p: target for p in feature.parameters}))
            world.body.locomote(motion)
            world.tick()
            trace.append((world.observe(), round(world.time_s, 9)))
            assert world.time_s == pytest.approx((i + 1) * world.tick_s)
        runs.append(trace)
    assert runs[0] == runs[1]
    for arc in (Motion.FORWARD_LEFT, Motion.FORWARD_RIGHT):
        with pytest.raises(ValueError, match="no motor command for"):
            world.body.locomote(arc)
    with pytest.raises(ValueError, match="unknown options"):
        world.reset(seed=0, options={"no-such-option": 1})


@pytest.mark.parametrize("make", [ChaseWorld, ChaseEscapeWorld, ChaseFeedEscapeWorld, FindHiddenWorld,
                                  lambda: SearchWorld(granularity=16), ForgetfulWorld,
                                  lambda: ForgetfulWorld(transitions="result"), RailWorld])
def test_world_contract(make):
    check_world(make())


def test_two_eyes_see_four_regions():
    world = ChaseWorld()
    for light, code in (((200.0, 100.0), am.AHEAD), ((100.0, 200.0), am.LEFT), ((100.0, 0.0), am.RIGHT), ((0.0, 100.0), am.NOT_SEEN)):
        world.reset(seed=0, options={"pose": (100.0, 100.0, 0.0), "light": (*light, 0.0, 0.0)})
        assert world.sensors() == {"light_position": code}
    assert world.observe() == {"light_position": "none"}


def test_chase_escape_bits():
    world = ChaseEscapeWorld()
    world.reset(seed=0, options={"pose": (620.0, 470.0, math.pi), "light": (610.0, 470.0, 0.0, 0.0), "predator": True})
    assert world.sensors() == {"light_position": am.AHEAD, "light_far": 0, "lair_position": am.NOT_SEEN, "lair_far": 0,
                               "predator_heard": 1}
    world.reset(seed=0, options={"pose": (100.0, 100.0, -math.pi / 2), "light": STILL_LIGHT, "predator": False})
    bits = world.sensors()
    assert bits["lair_position"] == am.LEFT and bits["lair_far"] == 1 and bits["light_far"] == 1 and bits["predator_heard"] == 0


def test_predator_comes_and_goes():
    world = ChaseEscapeWorld()
    world.reset(seed=5)
    heard = []
    for _ in range(2000):
        world.tick()
        heard.append(world.sensors()["predator_heard"])
    changes = sum(a != b for a, b in zip(heard, heard[1:]))
    assert 6 <= changes and 0.15 < sum(heard) / len(heard) < 0.6


def test_chase_feed_escape_four_eyes_and_food_range():
    world = ChaseFeedEscapeWorld()
    world.reset(seed=0, options={"pose": (100.0, 100.0, 0.0), "light": (300.0, 100.0, 0.0, 0.0), "food": (100.0, 130.0),
                                 "predator": True, "predator_xy": (100.0, 0.0)})
    assert world.sensors() == {"light_eyes": 0b1000, "food_eyes": 0b0100, "predator_eyes": 0b0001}
    assert world.observe() == {"light_eyes": "front", "food_eyes": "left", "predator_eyes": "right"}
    world.reset(seed=0, options={"pose": (100.0, 100.0, 0.0), "food": (100.0, 160.0), "predator": False})
    assert world.sensors()["food_eyes"] == 0 and world.sensors()["predator_eyes"] == 0  # food 60 px away: unseen


def test_chasing_predator_closes_in():
    world = ChaseFeedEscapeWorld()
    world.reset(seed=0, options={"pose": (300.0, 200.0, 0.0), "predator": True, "predator_xy": (300.0, 0.0)})
    world.execute(am.STILL)
    assert world.predator_xy == pytest.approx((300.0, am.MAX_SPEED_PX))


def test_find_hidden_wall_hides_the_light_and_sonar_and_bumpers_sense_it():
    world = FindHiddenWorld()
    world.reset(seed=0, options={"pose": (300.0, 240.0, 0.0), "light": (400.0, 240.0)})
    bits = world.sensors()
    assert bits == {"light_position": am.NOT_SEEN, "sonar": 1, "bump_left": 0, "bump_right": 0}  # wall 20 px ahead
    world.reset(seed=0, options={"pose": (310.0, 240.0, math.pi / 2), "light": (200.0, 240.0)})
    assert world.sensors()["bump_right"] == 1 and world.sensors()["light_position"] == am.LEFT
    world.reset(seed=0, options={"pose": (100.0, 100.0, 0.0), "light": (105.0, 100.0)})
    world.execute(0b01)  # straight ahead onto the light: it hides again, behind the wall
    assert not world.light_visible()


def test_find_hidden_motor_code_has_two_bits():
    world = FindHiddenWorld()
    with pytest.raises(ValueError, match="2-bit"):
        world.execute(0b1111)


@pytest.mark.parametrize("granularity, expected", [(2, [0, 0, 1, 1]), (4, [0, 1, 2, 3]), (256, [32, 96, 160, 224])])
def test_search_sonar_is_quantised_to_the_granularity(granularity, expected):
    world = SearchWorld(granularity=granularity)
    assert world.sensor_widths == {"sonar_level": granularity.bit_length() - 1}
    levels = []
    for distance in (50.0, 150.0, 250.0, 350.0):
        world.reset(seed=0, options={"pose": (640.0 - distance, 240.0, 0.0)})
        levels.append(world.sensors()["sonar_level"])
    assert levels == expected
    assert sonar_reading(1e9) == 255


def test_search_refuses_odd_granularity():
    with pytest.raises(ValueError, match="granularity=3"):
        SearchWorld(granularity=3)


def test_moves_follow_the_mid_turn_differential_drive():
    directions = set()
    for command in range(16):
        q = am.move(am.Pose(100.0, 100.0, 0.0), *am.wheel_steps(command))
        if am.distance((100.0, 100.0), q.xy) > 0:
            directions.add(round(math.degrees(math.atan2(q.y_px - 100.0, q.x_px - 100.0)), 1))
    assert directions == {0.0, 22.5, -22.5, 45.0, -45.0, 67.5, -67.5, 157.5, -157.5, 180.0}
    with pytest.raises(ValueError, match="4-bit"):
        am.wheel_steps(16)
