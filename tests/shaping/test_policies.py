"""Shaping policies: the steady-state monitor, phase lists, and phase switching in a session."""

import numpy as np
import pytest

from shaping.architectures import Architecture, Decision, monolithic, three_level_switch, two_level_switch
from shaping.policies import Phase, SteadyStateMonitor, holistic, modular
from shaping.sessions import Session, Tally
from shaping.trainers import ChaseEscapeTrainer, ChaseFeedEscapeTrainer
from shaping.worlds import ChaseEscapeWorld, ChaseFeedEscapeWorld

CHASE, ESCAPE = ["light_position", "light_far"], ["lair_position", "lair_far", "predator_heard"]


def switch_architecture(seed=0, n=30):
    w = ChaseEscapeWorld()
    return Architecture(two_level_switch({"chase": CHASE, "escape": ESCAPE}), sensors=w.sensor_widths, motor_bits=4,
                        n_classifiers=n, random_state=seed)


def test_monitor_fires_on_a_flat_performance_and_not_on_a_rising_one():
    flat = SteadyStateMonitor(window=50, tolerance=0.05)
    fired = [flat.update(i % 4 != 0) for i in range(200)]  # P = 0.75 throughout
    assert not any(fired[:99]) and fired[99]
    rising = SteadyStateMonitor(window=50, tolerance=0.05)
    assert not any(rising.update((i * 37) % 100 < i / 4) for i in range(400))  # P climbs 0.125 per window
    flat.reset()
    assert not flat.update(True)


def test_monitor_and_phase_refuse_bad_settings():
    with pytest.raises(ValueError, match="window"):
        SteadyStateMonitor(window=0)
    with pytest.raises(ValueError, match="tolerance"):
        SteadyStateMonitor(tolerance=1.5)
    with pytest.raises(ValueError, match="reinforcement"):
        Phase("p", ("a",), "both", "alone", 10)
    with pytest.raises(ValueError, match="credit"):
        Phase("p", ("a",), "global", "architecture", 10, credit="some")


def test_holistic_and_modular_phase_lists():
    arch = switch_architecture()
    (phase,) = holistic(arch, 100)
    assert phase.learning == ("chase", "escape", "switch") and phase.reinforcement == "global"
    basic, switches = modular(arch, basic_cycles=5, switch_cycles=7)
    assert (basic.learning, basic.drive, basic.cycles) == (("chase", "escape"), "alone", 5)
    assert (switches.learning, switches.drive, switches.reinforcement) == (("switch",), "architecture", "own")
    w = ChaseFeedEscapeWorld()
    three = Architecture(three_level_switch({"chase": ["light_eyes"], "feed": ["food_eyes"], "escape": ["predator_eyes"]},
                                            ("chase", "feed")), sensors=w.sensor_widths, motor_bits=4, n_classifiers=20,
                         random_state=0)
    two_phase = modular(three, basic_cycles=5, switch_cycles=5)
    three_phase = modular(three, basic_cycles=5, switch_cycles=5, three_phase=True, final_cycles=3)
    assert [p.learning for p in two_phase] == [("chase", "feed", "escape"), ("SW1", "SW2")]
    assert [p.learning for p in three_phase][1:] == [("SW1",), ("SW2",), ("chase", "feed", "escape", "SW1", "SW2")]


def test_session_moves_to_the_next_phase_when_the_monitor_fires():
    arch = switch_architecture()
    policy = modular(arch, basic_cycles=400, switch_cycles=400, until_steady=SteadyStateMonitor(window=20, tolerance=0.3))
    session = Session(ChaseEscapeWorld, ChaseEscapeTrainer(), arch, seed=1).train(policy)
    assert [p["phase"] for p in session.phases] == ["basic:chase", "basic:escape", "switches"]
    assert all(p["steady"] and 40 <= p["cycles"] < 400 for p in session.phases)
    assert len(session.curve) == sum(p["cycles"] for p in session.phases)


def test_frozen_modules_do_not_learn_during_a_phase():
    arch = switch_architecture()
    before = arch.modules["chase"].strength_.copy()
    session = Session(ChaseEscapeWorld, ChaseEscapeTrainer(), arch, seed=2)
    session.train((Phase("switch only", ("switch",), "own", "architecture", 200),))
    assert np.array_equal(arch.modules["chase"].strength_, before)
    assert arch.frozen == {"chase", "escape"}


def test_sessions_are_deterministic_and_test_counts_per_goal():
    results = []
    for _ in range(2):
        arch = switch_architecture(seed=4)
        session = Session(ChaseEscapeWorld, ChaseEscapeTrainer(), arch, seed=4).train(holistic(arch, 300))
        results.append((session.curve, session.test(200).performance()))
    assert results[0] == results[1]
    assert set(results[0][1]) <= {"global", "chase", "escape"}


@pytest.mark.parametrize("seed", range(6))
def test_modular_switch_reinforcement_follows_the_priority_of_its_subtree(seed):
    w = ChaseFeedEscapeWorld()
    arch = Architecture(three_level_switch({"chase": ["light_eyes"], "feed": ["food_eyes"], "escape": ["predator_eyes"]},
                                           ("chase", "feed")), sensors=w.sensor_widths, motor_bits=4, n_classifiers=20,
                        random_state=seed)
    session = Session(ChaseFeedEscapeWorld, ChaseFeedEscapeTrainer(), arch, seed=seed)
    session.world.reset(seed=0, options={"pose": (100.0, 100.0, 0.0), "food": (110.0, 100.0), "predator": True,
                                         "predator_xy": (0.0, 100.0)})
    decision = arch.act(session.world.sensors())
    move = session.world.execute(decision.command)
    arch.learn({})
    sw1 = session.own_reinforcement("SW1", decision, move)  # hungry: SW1 should pick feed
    sw2 = session.own_reinforcement("SW2", decision, move)  # predator: SW2 should pick escape
    up = arch.split("SW1", decision.actions["SW1"])[1]
    assert (sw1 > 0) == (decision.selected["SW1"] == "feed" and up == 1)
    assert (sw2 > 0) == (decision.selected["SW2"] == "escape")


def test_tally_matches_the_books_worked_example():
    tally = Tally()
    for goal, correct in [("chase", True)] * 4 + [("chase", False)] * 3 + [("escape", True)] * 3 + [("escape", False)] * 3:
        tally.add(goal, correct)
    assert tally.performance() == {"global": 7 / 13, "chase": 4 / 7, "escape": 3 / 6}  # L219-L221


def test_monolithic_holistic_run_learns_chase_escape_well_above_chance():
    w = ChaseEscapeWorld()
    arch = Architecture(monolithic(list(w.sensor_widths)), sensors=w.sensor_widths, motor_bits=4, n_classifiers=100,
                        lcs_params={"effector_fraction": 1.0}, random_state=0)
    session = Session(ChaseEscapeWorld, ChaseEscapeTrainer(judge="intention"), arch, seed=0).train(holistic(arch, 2000))
    assert np.mean(session.curve[-500:]) > 0.7  # a random mouse scores about 0.3


@pytest.mark.parametrize("command, bit", [(0b0101, 0), (0b1111, 0), (0b0101, 1), (0b1111, 1)])
def test_basic_module_without_its_releaser_is_judged_on_its_upward_bit_only(command, bit):
    arch = switch_architecture()
    session = Session(ChaseEscapeWorld, ChaseEscapeTrainer(judge="intention"), arch, seed=0)
    session.world.reset(seed=0, options={"pose": (100.0, 100.0, 0.0), "predator": False})
    move = session.world.execute(command)
    decision = Decision(command, ("escape",), {"escape": command << 1 | bit}, {}, {"escape": bit})
    r = session.own_reinforcement("escape", decision, move)  # RP-Escape judges moves only while the predator is heard
    assert (r > 0) == (bit == 0)
    session.world.reset(seed=0, options={"pose": (100.0, 100.0, np.pi), "predator": True})
    move = session.world.execute(command)  # lair far behind: neither standing still nor running ahead nears it
    assert session.own_reinforcement("escape", decision, move) < 0


@pytest.mark.parametrize("credit, chase_command_learns", [("chain", False), ("all", True)])
def test_holistic_credit_reaches_every_bit_the_switch_read_when_the_bits_are_separate(credit, chase_command_learns):
    w = ChaseEscapeWorld()
    arch = Architecture(two_level_switch({"chase": CHASE, "escape": ESCAPE}), sensors=w.sensor_widths, motor_bits=4,
                        n_classifiers=30, upward="separate", n_upward_classifiers=10, random_state=0)
    arch.modules["switch"].reset(rules=[("####", "####", "10" + "1" + "0")] * 30)  # always selects escape
    before = {n: m.strength_.copy() for n, m in [*arch.modules.items(), *(("up " + k, v) for k, v in arch.upward_modules.items())]}
    session = Session(ChaseEscapeWorld, ChaseEscapeTrainer(judge="intention"), arch, seed=0)
    session.train(holistic(arch, 1, credit=credit))
    after = {n: m.strength_ for n, m in [*arch.modules.items(), *(("up " + k, v) for k, v in arch.upward_modules.items())]}
    changed = {n for n in before if not np.array_equal(before[n], after[n])}
    assert {"switch", "escape", "up escape", "up chase"} <= changed  # the chase bit was read, so it is judged
    assert ("chase" in changed) == chase_command_learns  # its command did not run


def test_modular_reinforcement_judges_a_separate_bit_and_command_apart():
    session = Session(ChaseEscapeWorld, ChaseEscapeTrainer(judge="intention"), switch_architecture(), seed=0)
    session.world.reset(seed=0, options={"pose": (100.0, 100.0, 0.0), "predator": False})
    move = session.world.execute(0b0101)
    wrong_bit = Decision(0b0101, ("escape",), {"escape": 0b0101_1}, {}, {"escape": 1})
    assert session.own_reinforcement("escape", wrong_bit, move, part="command") is None  # no predator: no move to judge
    assert session.own_reinforcement("escape", wrong_bit, move, part="upward") < 0
    assert session.own_reinforcement("escape", wrong_bit, move) < 0
    session.world.reset(seed=0, options={"pose": (100.0, 100.0, np.pi), "predator": True})
    move = session.world.execute(0b0101)  # lair far behind: standing still is wrong
    right_bit = Decision(0b0101, ("escape",), {"escape": 0b0101_1}, {}, {"escape": 1})
    assert session.own_reinforcement("escape", right_bit, move, part="upward") > 0
    assert session.own_reinforcement("escape", right_bit, move, part="command") < 0
