"""Each trainer's reward rules on hand-made geometry (the trainer sees geometry, the agent bits)."""

import math

import pytest

from shaping.autonomouse import Pose
from shaping.trainers import (ChaseEscapeTrainer, ChaseFeedEscapeTrainer, ChaseTrainer, EscapeTrainer, FindHiddenTrainer,
                              SearchTrainer)
from shaping.worlds import LAIR_XY, Geometry, Move


def move(before: Geometry, agent: Pose, **after_fields) -> Move:
    """A move where the mouse went to ``agent``; ``after_fields`` change the objects in the result only."""
    ideal = Geometry(**{**before.__dict__, "agent": agent})
    after = Geometry(**{**before.__dict__, "agent": agent, **after_fields})
    return Move(before, after, ideal, None)


START = Pose(100.0, 100.0, 0.0)


def test_chase_rewards_a_move_not_farther_from_the_light_and_punishes_others():
    trainer = ChaseTrainer(judge="intention")
    g = Geometry(agent=START, light=(200.0, 100.0))
    closer, farther = move(g, Pose(106.0, 100.0, 0.0)), move(g, Pose(94.0, 100.0, 0.0))
    still = move(g, Pose(100.0, 100.0, 1.0))  # turning on the spot is not a move
    assert trainer.judge_move(closer).correct and not trainer.judge_move(farther).correct
    assert not trainer.judge_move(still).correct
    assert trainer.reinforcement(True) == 10.0 and trainer.reinforcement(False) == -15.0
    assert ChaseTrainer(punishment=0.0).reinforcement(False) == 0.0


def test_result_and_intention_differ_when_the_light_runs_away():
    g = Geometry(agent=START, light=(200.0, 100.0))
    m = move(g, Pose(103.0, 100.0, 0.0), light=(206.0, 100.0))  # the light moved 6 px away meanwhile
    assert ChaseTrainer(judge="intention").judge_move(m).correct
    assert not ChaseTrainer(judge="result").judge_move(m).correct


def test_escape_approaches_a_far_lair_then_waits_in_it():
    trainer = EscapeTrainer()
    far = Geometry(agent=Pose(300.0, 300.0, 0.0), lair=LAIR_XY, predator_heard=True)
    assert trainer.judge_move(move(far, Pose(305.0, 303.0, 0.0))).correct
    assert not trainer.judge_move(move(far, Pose(300.0, 300.0, 0.0))).correct
    close = Geometry(agent=Pose(620.0, 460.0, 0.0), lair=LAIR_XY, predator_heard=True)
    assert trainer.judge_move(move(close, Pose(620.0, 460.0, 0.5))).correct
    assert not trainer.judge_move(move(close, Pose(625.0, 465.0, 0.0))).correct  # even towards the corner
    assert trainer.judge_move(move(Geometry(agent=START, lair=LAIR_XY), START)) is None  # no predator: no goal


def test_chase_escape_goal_follows_the_predator():
    trainer = ChaseEscapeTrainer()
    assert trainer.behaviours == ("escape", "chase")
    quiet = Geometry(agent=START, light=(0.0, 0.0), lair=LAIR_XY)
    assert trainer.goal(quiet) == "chase"
    assert trainer.goal(Geometry(**{**quiet.__dict__, "predator_heard": True})) == "escape"


def test_chase_feed_escape_priorities_and_flight():
    trainer = ChaseFeedEscapeTrainer()
    base = dict(agent=START, light=(400.0, 400.0), food=(130.0, 100.0))
    assert trainer.goal(Geometry(**base)) == "feed"  # food 30 px away: hungry (< 45 px, L237)
    assert trainer.goal(Geometry(**{**base, "food": (200.0, 100.0)})) == "chase"
    hunted = Geometry(**{**base, "predator": (90.0, 100.0), "predator_heard": True})
    assert trainer.goal(hunted) == "escape"
    assert trainer.judge_move(move(hunted, Pose(106.0, 100.0, 0.0))).correct
    assert trainer.judge_move(move(hunted, Pose(100.0, 106.0, 0.0))).correct  # sideways: farther, one of 5/8
    assert not trainer.judge_move(move(hunted, Pose(95.0, 100.0, 0.0))).correct
    assert not trainer.judge_move(move(hunted, START)).correct


def test_find_hidden_chases_a_seen_light_and_searches_otherwise():
    trainer = FindHiddenTrainer()
    seen = Geometry(agent=START, light=(200.0, 100.0), light_visible=True)
    assert trainer.goal(seen) == "chase" and trainer.judge_move(move(seen, Pose(106.0, 100.0, 0.0))).correct
    sonar = Geometry(agent=START, light=(200.0, 100.0), light_visible=False, sonar_px=100.0)
    m = Move(sonar, Geometry(**{**sonar.__dict__, "agent": Pose(106.0, 100.0, 0.0), "sonar_px": 94.0}), sonar, None)
    assert trainer.goal(sonar) == "search" and trainer.judge_move(m).correct
    bumped = Geometry(agent=START, light_visible=False, light=(0.0, 0.0), bumpers=(True, False))
    assert trainer.judge_move(move(bumped, Pose(106.0, 100.0, 0.0))).correct  # along the obstacle
    assert not trainer.judge_move(move(bumped, Pose(104.0, 102.0, 0.5))).correct
    open_space = Geometry(agent=START, light_visible=False, light=(0.0, 0.0))
    trainer.reset()
    assert trainer.judge_move(move(open_space, Pose(101.0, 101.0, 0.3))).correct  # first turn: left
    later = Geometry(agent=Pose(101.0, 101.0, 0.3), light_visible=False, light=(0.0, 0.0))
    assert trainer.judge_move(move(later, Pose(102.0, 102.0, 0.6))).correct  # left again: consistent
    assert not trainer.judge_move(move(later, Pose(102.0, 102.0, 0.0))).correct  # right: not consistent


@pytest.mark.parametrize("sonar_px, good, bad", [
    (50.0, Pose(97.0, 100.0, 0.0), Pose(103.0, 100.0, 0.0)),  # very close: back up
    (150.0, Pose(101.0, 101.0, 0.8), Pose(103.0, 100.0, 0.0)),  # close: turn
    (250.0, Pose(103.0, 100.0, 0.0), Pose(106.0, 100.0, 0.0)),  # far: slowly forward
    (350.0, Pose(106.0, 100.0, 0.0), Pose(103.0, 100.0, 0.0)),  # very far: quickly forward
])
def test_search_rewards_the_move_of_the_trainers_distance_class(sonar_px, good, bad):
    trainer = SearchTrainer()
    g = Geometry(agent=START, sonar_px=sonar_px)
    assert trainer.judge_move(move(g, good)).correct and not trainer.judge_move(move(g, bad)).correct


def test_search_classes_are_the_trainers_quarters_of_the_reading():
    trainer = SearchTrainer()
    assert [trainer.distance_class(Geometry(agent=START, sonar_px=d)) for d in (0, 99, 101, 250, 399, math.inf)] == [
        "very_close", "very_close", "close", "far", "very_far", "very_far"]


def test_bad_trainer_settings_are_refused():
    with pytest.raises(ValueError, match="judge"):
        ChaseTrainer(judge="outcome")
    with pytest.raises(ValueError, match="reward > 0"):
        ChaseTrainer(reward=-1.0)
    with pytest.raises(KeyError, match="no behaviour 'feed'"):
        ChaseTrainer().active("feed", Geometry(agent=START))
