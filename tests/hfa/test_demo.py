"""The demo: the learned 4-state automaton remembers which side the ball left from.

Over seeded starts where the ball soon leaves the view, the automaton learned from the scripted
forwardL/forwardR demonstration must turn toward the side the ball was last seen on, and reach the
ball clearly faster than the same demonstration learned as a stateless policy.
"""

import json

import pytest

from hfa import trivial
from hfa.cli import main
from hfa.demo import TRAINING_SEEDS, compare, run_episode, train
from hfa.demonstrators import CENTRE_PX
from hfa.library import Library
from hfa.toy import ToyWorld
from hfa.world import Motion

N_STARTS = 40
TURNS = {Motion.LEFT: "left", Motion.RIGHT: "right"}


def turns_at_losses(automaton, seeds, *, time_limit_s=120.0):
    """At each loss of the ball: (the side it was last seen on, the direction of the first turn after)."""
    events = []
    for seed in seeds:
        world = ToyWorld()
        world.reset(seed=seed, options={"start": "side"})
        automaton.start(world)
        last_side, lost_from = None, None
        while world.time_s < time_limit_s and not world.reached():
            obs = world.observe()
            if obs["ball_visible"]:
                last_side, lost_from = ("left" if obs["ball_x"] < CENTRE_PX else "right"), None
            elif lost_from is None and last_side is not None:
                lost_from, last_side = last_side, None
            automaton.pulse(world)
            if lost_from is not None and world.body.motion in TURNS:
                events.append((lost_from, TURNS[world.body.motion]))
                lost_from = "counted"
            world.tick()
        automaton.stop(world)
    return [e for e in events if e[0] != "counted"]


@pytest.fixture(scope="module")
def learned():
    return {"hfa": train(), "stateless": train(stateless=True)}


def test_the_demonstration_uses_all_four_states_and_corrections(learned):
    auto = learned["hfa"]
    assert {e.next_state for e in auto.examples} == {"left", "right", "forwardL", "forwardR"}
    assert {e.kind for e in auto.examples} == {"directive", "default", "correction"}
    assert set(auto.learner.trees_) >= {"forwardL", "forwardR"}
    assert list(learned["stateless"].learner.trees_) == ["*"]


def test_the_learned_automaton_turns_toward_the_side_the_ball_left_from(learned):
    # The ball leaves the view many times per episode as the robot closes in along the view's edge.
    stateful = [turns_at_losses(learned["hfa"], [seed]) for seed in range(N_STARTS)]
    stateless = [turns_at_losses(learned["stateless"], [seed]) for seed in range(N_STARTS)]
    events = [e for episode in stateful for e in episode]
    assert len([e for e in stateful if e]) >= N_STARTS // 2
    assert {side for side, _ in events} == {"left", "right"}
    assert sum(side == turn for side, turn in events) / len(events) >= 0.95
    clean = [all(side == turn for side, turn in e) for e in stateful if e]
    clean_stateless = [all(side == turn for side, turn in e) for e in stateless if e]
    assert sum(clean) / len(clean) >= 0.95
    # The policy cannot tell the sides apart once the ball is gone: it spins the long way round
    # in every episode where the ball leaves on the side it does not default to.
    assert sum(clean_stateless) / len(clean_stateless) < 0.8


def test_state_reaches_the_ball_clearly_faster_than_a_stateless_policy():
    figures = compare(N_STARTS, seed=0, start="side", progress=False)
    hfa, stateless = figures["hfa"], figures["stateless"]
    assert hfa["success_rate"] == 1.0
    assert hfa["median_time_s"] < 0.9 * stateless["median_time_s"], figures


def test_hfa_demo_prints_one_json_object_and_saves_a_valid_library(tmp_path, capsys):
    path = tmp_path / "lib.json"
    assert main(["demo", "--json", "--starts", "4", "--library", str(path)]) == 0
    figures = json.loads(capsys.readouterr().out)
    assert figures["n_starts"] == 4 and figures["saved_to"] == str(path)
    assert set(figures) >= {"hfa", "stateless", "n_examples"}
    loaded = Library(path).load("ball_servo")
    assert set(loaded.states) == {"start", "left", "right", "forwardL", "forwardR"}
    assert len(loaded.examples) == figures["n_examples"]


def test_training_is_deterministic(learned):
    assert train().examples.examples == learned["hfa"].examples.examples
    assert len(TRAINING_SEEDS) == 12


def test_wrapping_the_learned_automaton_in_trivial_levels_drives_the_same_way(learned):
    auto = learned["hfa"]
    top = trivial(trivial(auto, "servo_level2"), "servo_level3")
    for seed in (0, 1):
        runs = []
        for driver in (auto, top):
            world = ToyWorld()
            world.reset(seed=seed, options={"start": "side"})
            runs.append(run_episode(driver, world, time_limit_s=60.0))
        assert runs[0] == runs[1] and runs[0]["reached"]
