"""Ch. 6: the forgetful worlds' signals, the state-word controller, the rigid and flexible RPs, and
short runs of the experiments and of the sequential head-to-head."""

import json
import math

import numpy as np
import pytest

from hfa import registry
from hfa.errors import RegistryError
from shaping import autonomouse as am
from shaping import cli
from shaping.autonomouse import Pose
from shaping.errors import ParameterError
from shaping.experiments import ch6, sequential
from shaping.experiments.settings import LCS_PARAMS
from shaping.forgetful import OBJECTS_XY, SIGNAL_RADIUS_PX, ForgetfulWorld, RailWorld, Scene
from shaping.phase_trainers import (BOTH, FlexibleRP, RigidRP, agent_view, approaches, incoherent, rigid_table,
                                    seen_phase)
from shaping.state_word import StateWordController
from shaping.worlds import Move
from teleop.session import Session
from teleop.worlds import make_world

A, B = OBJECTS_XY["A"], OBJECTS_XY["B"]


def move_between(start, end, heading=0.0):
    """A Move whose commanded (ideal) step goes from ``start`` to ``end``."""
    before, after = Scene(Pose(*start, heading), OBJECTS_XY), Scene(Pose(*end, heading), OBJECTS_XY)
    return Move(before, after, after, None)


TO_A = move_between((320.0, 240.0), (310.0, 240.0))  # along the A-B line, towards A: away from B
TO_B = move_between((320.0, 240.0), (330.0, 240.0))
TO_BOTH = move_between((320.0, 400.0), (320.0, 390.0))  # from above the midpoint, down: nearer both
STILL = move_between((320.0, 240.0), (320.0, 240.0))


# ---------------------------------------------------------------------- the environment's signals

def test_external_signals_come_at_random_one_cycle_long_about_once_every_50_cycles():
    world = ForgetfulWorld(transitions="external")
    world.reset(seed=4)
    heard = []
    for _ in range(20000):
        world.execute(am.STILL)
        heard.append(world.sensors()["microphone"])
    heard = np.array(heard, dtype=bool)
    assert 300 < heard.sum() < 500  # 20,000 / 50 = 400
    assert not np.any(heard[1:] & heard[:-1])  # lasts one cycle: every signal has its rising edge
    assert world.n_signals == heard.sum()


def test_result_based_signal_sounds_on_entering_the_goals_area_and_the_goal_changes():
    world = ForgetfulWorld(transitions="result")
    world.reset(seed=0, options={"pose": (A[0] - SIGNAL_RADIUS_PX - 4.0, A[1], 0.0)})  # facing A, just outside
    assert world.goal == "A" and not world.sensors()["microphone"]
    world.execute(am.FORWARD_FAST)  # 6 px: inside
    assert world.sensors()["microphone"] == 1 and world.goal == "B"
    world.execute(am.FORWARD_FAST)
    assert world.sensors()["microphone"] == 0  # one cycle long; A's area no longer sounds
    world.reset(seed=0, options={"pose": (B[0] - SIGNAL_RADIUS_PX - 4.0, B[1], 0.0)})
    world.execute(am.FORWARD_FAST)  # into B's area while the goal is A: silent (the notes' default)
    assert not world.sensors()["microphone"] and world.goal == "A"


def test_the_eyes_tell_a_from_b_and_the_world_is_an_hfa_world():
    world = ForgetfulWorld()
    world.reset(seed=1, options={"pose": (320.0, 240.0, 0.0)})  # facing B, A behind
    assert world.sensors() == {"a_position": am.NOT_SEEN, "b_position": am.AHEAD, "microphone": 0}
    assert world.observe() == {"a_position": "none", "b_position": "ahead", "microphone": False}
    assert world.measure("position", {"target": "B"}) == "ahead" and world.measure("near", {"target": "A"}) is False
    assert {f.name for f in world.features} == {"a_position", "b_position", "microphone", "position", "near"}
    assert world.targets == ("A", "B")
    with pytest.raises(KeyError, match="position"):
        world.measure("position", {"target": "C"})
    with pytest.raises(ValueError, match="transitions"):
        ForgetfulWorld(transitions="sometimes")


def test_on_the_rail_every_move_outside_the_signal_areas_approaches_exactly_one_object():
    world = RailWorld()
    world.reset(seed=2)
    rng = np.random.default_rng(0)
    for command in rng.integers(0, 16, size=500):
        inside = world.near("A") or world.near("B")
        move = world.execute(int(command))
        assert inside or world.stands_still(int(command)) or seen_phase(move) in ("A", "B")
        assert A[0] <= world.body.pose.x_px <= B[0] and world.body.pose.heading_rad == 0.0



def test_the_chapter_6_worlds_are_registered_and_a_session_starts_where_it_is_told():
    world = registry.make("shaping/Rail-v0", transitions="result", signal_rate=0.5)
    assert isinstance(world, RailWorld) and world.transitions == "result" and world.signal_rate == 0.5
    assert world.spec.to_dict() == {"id": "shaping/Rail-v0", "params": {"transitions": "result", "signal_rate": 0.5}}
    with pytest.raises(RegistryError, match=r"params.transitions: .*'sometimes' is not one of \['external', 'result'\]"):
        registry.make("shaping/Forgetful-v0", transitions="sometimes")
    with pytest.raises(RegistryError, match=r"params.signal_rate: .*0.0 is outside \[0.0001, 1.0\]"):
        registry.make("shaping/Forgetful-v0", signal_rate=0)
    spec = {"id": "shaping/Rail-v0", "params": {}}
    session = Session(make_world(spec), name="to_b", states={"walk": "walk_forward"}, features=["b_position"], world_spec=spec,
                      seed=1, start=[200.0, 0.0, 1.0])
    assert session.world.body.pose == Pose(200.0, A[1], 0.0)  # the start, projected onto the rail
    names = {s.name for s in registry.make("shaping/Forgetful-v0").scene()}
    assert {"mouse", "A", "B", "signal area A", "signal area B"} <= names

# ---------------------------------------------------------------------- the trainers

def test_rigid_rp_is_incoherent_for_the_agent_and_coherent_with_the_reinforcement_sensor():
    table = rigid_table()
    assert len(table) == 16
    view = agent_view(table)
    assert view[0] == ("A", False, "A", True) and view[8] == ("A", False, "A", False)  # rules 1 and 9 (L631)
    assert len(incoherent(view)) == 8  # every agent-visible tuple gets both signs (Table 6.3)
    with_sensor = rigid_table(reinforcement_sensor=True)
    assert incoherent(agent_view(with_sensor)) == []  # Table 6.5 is coherent (L668)
    recovery = [i + 1 for i, r in enumerate(with_sensor) if r["sensor"] == 0 and r["reward"]]
    assert recovery == [5, 8, 10, 11]  # the error-recovery rules (L673)


def test_seen_phase_from_the_move_or_the_colour():
    assert (seen_phase(TO_A), seen_phase(TO_B), seen_phase(TO_BOTH), seen_phase(STILL)) == ("A", "B", BOTH, None)
    assert seen_phase(TO_A, colour=1) == "B"
    inside = move_between((A[0] + 10.0, A[1]), (A[0] + 20.0, A[1]))  # moves away from A inside its area
    assert approaches(inside, "A")


def test_rigid_rp_changes_phase_at_the_signal_and_keeps_punishing_a_missed_switch():
    rp = RigidRP()
    assert rp.judge_cycle(False, TO_A) and rp.phase == "A"
    assert not rp.judge_cycle(True, TO_A) and rp.phase == "B"
    assert not rp.judge_cycle(False, TO_A)  # still in the old phase: punished again (rule 9)
    assert rp.judge_cycle(False, TO_BOTH)  # ambiguous: taken as the phase the trainer expects
    assert rp.reinforcement(True) == 10.0 and rp.reinforcement(False) == -15.0


def test_flexible_rp_adapts_to_the_agent_after_an_error():
    rp = FlexibleRP()
    assert rp.judge_cycle(False, TO_A)
    assert not rp.judge_cycle(True, TO_A) and rp.phase == "A"  # kept its behaviour at a signal: restored
    assert rp.judge_cycle(False, TO_A)  # rule 1 again: rewarded (L662)
    assert not rp.judge_cycle(False, TO_B) and rp.phase == "B"  # changed without a signal: punished, followed
    assert rp.judge_cycle(False, TO_B)
    assert rp.judge_cycle(True, TO_A) and rp.phase == "A"  # switched at the signal
    assert not rp.judge_cycle(False, STILL)  # approaches nothing


def test_communication_lets_the_trainer_read_the_phase_from_the_colour():
    rp = RigidRP(communication=True)
    assert rp.judge_cycle(False, TO_B, colour=0)  # white = α, whatever the move
    assert not rp.judge_cycle(True, TO_B, colour=0)
    with pytest.raises(ValueError, match="communication"):
        RigidRP(communication="yes")


# ---------------------------------------------------------------------- the state word

XOR_RULES = [("0000", "####", "1000"), ("0001", "####", "1010"), ("0010", "####", "1010"), ("0011", "####", "1000")]
"""A coordinator that keeps the state word without a signal and flips it on one (messages
``00 x e``, action ``10 w 0``)."""


def controller_with(rules):
    ctl = StateWordController(lcs_params=LCS_PARAMS, n_coordinator_classifiers=len(rules), random_state=0).reset()
    coordinator = ctl.modules_["coordinator"]
    coordinator.set_params(inhibition_threshold=None, ga_n_replaced=1)
    coordinator.reset(rules=rules)
    return ctl


def test_the_state_word_selects_the_executed_module_and_the_coordinator_writes_it():
    ctl = controller_with(XOR_RULES)
    assert ctl.coordinator_message(1, 0) == 0b0010 and ctl.policy() == {(0, 0): 0, (0, 1): 1, (1, 0): 1, (1, 1): 0}
    sensors = {"a_position": am.AHEAD, "b_position": am.NOT_SEEN, "microphone": 0}
    words = []
    for heard in (0, 1, 1, 0, 0, 1, 0):  # a signal two cycles long has one rising edge
        decision = ctl.act({**sensors, "microphone": heard})
        ctl.learn({})
        assert decision.executed == ("beta" if decision.state_word else "alpha")
        words.append((decision.transition, decision.state_word))
    assert words == [(0, 0), (1, 1), (0, 1), (0, 1), (0, 1), (1, 0), (0, 0)]
    forced = ctl.act(sensors, force_state=1)
    assert forced.executed == "beta" and not forced.coordinator_acted
    ctl.learn({})
    with pytest.raises(ParameterError, match="force_state"):
        ctl.act(sensors, force_state=2)


def test_the_reinforcement_sensor_widens_the_coordinators_input_and_transfer_copies_the_rules():
    ctl = StateWordController(reinforcement_sensor=True, colour=True, lcs_params=LCS_PARAMS, random_state=1).reset()
    assert ctl.coordinator_inputs == 3 and ctl.coordinator_message(1, 1, 0) == 0b00110
    assert ctl.modules_["alpha"].effector_length == 5  # 4 motor bits and the colour bit
    other = StateWordController(reinforcement_sensor=True, lcs_params=LCS_PARAMS, random_state=2).reset()
    other.load_coordinator(ctl.coordinator_to_dict())
    assert other.modules_["coordinator"].classifiers() == ctl.modules_["coordinator"].classifiers()
    plain = StateWordController(lcs_params=LCS_PARAMS, random_state=3).reset()
    with pytest.raises(ParameterError, match="reads 5-bit"):
        plain.load_coordinator(ctl.coordinator_to_dict())


# ---------------------------------------------------------------------- experiments

@pytest.mark.parametrize("experiment", sorted(ch6.SETUPS))
def test_a_short_trial_of_every_experiment_is_deterministic(experiment):
    kwargs = {"experiment": experiment, "basic_cycles": 200, "coordinator_cycles": 300, "test_cycles": 200}
    first, second = ch6.trial(5, **kwargs), ch6.trial(5, **kwargs)
    assert first == second
    test = first["test"]
    assert all(test[k] is None or 0.0 <= test[k] <= 1.0 for k in ("maintain", "switch", "alpha", "beta"))
    assert ("advisor" in first) == ch6.SETUPS[experiment].reinforcement_sensor


def test_transfer_takes_the_best_rail_coordinator_into_every_2d_trial(tmp_path):
    figures = ch6.run("exp3", runs=2, seed=0, scale=0.03, out_dir=tmp_path, progress=False, n_jobs=1)
    rail = figures["results"]["exp3"]["rail"]
    assert rail["best_seed"] in (0, 1) and "curves" not in figures["results"]["exp3"]
    assert [c["line"] for c in figures["claims"]] == ["L699", "L706"]
    assert (tmp_path / "ch6-exp3-rail.png").exists() and (tmp_path / "ch6-exp3.png").exists()



def test_the_rigid_rp_experiments_print_the_books_tables(tmp_path, capsys):
    short = ["--runs", "2", "--scale", "0.02", "--jobs", "1", "--out", str(tmp_path)]
    assert cli.main(["run", "ch6-exp1", *short]) == 0
    out = capsys.readouterr().out
    assert "**Table 6.1: rigid RP, the trainer's strategy at time t (L631)**" in out and "**Table 6.2" in out
    assert "| 1 | α | OFF | α | + | 9 |" in out and "| 9 | α | OFF | α | − | 1 |" in out  # Table 6.3: rules 1 and 9 clash
    assert "8 of the 8 situations the agent can see get both signs" in out
    assert cli.main(["run", "ch6-exp4", *short, "--json"]) == 0
    tables = json.loads(capsys.readouterr().out)["rp_tables"]
    assert sorted(tables) == ["6.4", "6.5"]
    assert [r[0] for r in tables["6.4"]["rows"] if r[-1] == "yes"] == [5, 8, 10, 11]  # the error-recovery rules (L673)
    assert all(r[-1] == "–" for r in tables["6.5"]["rows"]) and tables["6.5"]["rows"][4] == [5, "β", 0, "OFF", "α", "+", "–"]

def test_mann_whitney_is_two_sided_and_refuses_constant_samples():
    assert ch6.mann_whitney([1.0, 1.0], [1.0, 1.0]) is None
    assert math.isclose(ch6.mann_whitney([0.1, 0.2, 0.3], [0.7, 0.8, 0.9]), ch6.mann_whitney([0.7, 0.8, 0.9], [0.1, 0.2, 0.3]))


def test_four_states_learn_the_switch_that_two_states_cannot():
    results = {}
    for hierarchy in sequential.HIERARCHIES:
        results[hierarchy] = sequential.automaton_trial(0, transitions="external", hierarchy=hierarchy, scale=1.0,
                                                        test_cycles=1000)["test"]
    assert results["four states"]["coordinator_switch"] == 1.0 and results["four states"]["coordinator_maintain"] == 1.0
    assert results["two states"]["coordinator_switch"] < 1.0  # a tie between directive and default examples
