import json
from pathlib import Path

import pytest

from teleop import demonstration, evaluation
from teleop.errors import DemoError, SessionError
from teleop.session import Session
from teleop.worlds import make_world

DEMO = Path(__file__).parents[2] / "demos" / "doorkey.json"
WORLD = {"id": "hfa/DoorKey-v0", "params": {}}


def test_the_shipped_doorkey_demonstration_replays_and_reaches_the_goal_on_unseen_seeds(tmp_path):
    lib = tmp_path / "lib.json"
    phases = demonstration.replay(demonstration.load(DEMO), library=lib)
    assert [(p["name"], p["examples_match"]) for p in phases] == [("go_to", True), ("doorkey", True)]
    figures = evaluation.evaluate(lib, "doorkey", world=WORLD, starts=[None], trials=20, seed=30_000, time_limit_s=40.0, n_jobs=1, progress=False)
    assert figures["success_rate"] >= 0.95


def test_sessions_take_bindings_and_refuse_unknown_targets_naming_them(tmp_path):
    world = make_world(WORLD)
    go_to = {"name": "facing", "kind": "categorical", "values": [False, True], "parameters": ["target"], "bindings": {"target": "$target"}}
    with pytest.raises(SessionError, match=r"target='ball' is not a target of the world; targets: \['key', 'door', 'goal'\]"):
        Session(world, name="go_to", states={"left": "left"}, features=[go_to], parameters=["target"], bindings={"target": "ball"})
    with pytest.raises(SessionError, match=r"states \['walk'\]: the world's body cannot perform them"):
        Session(world, name="x", states={"walk": "walk_forward"})
    s = Session(world, name="go_to", states={"left": "left"}, features=[go_to], parameters=["target"], bindings={"target": "key"},
                world_spec=WORLD)
    assert s.snapshot()["features"]["facing(target=$target)"] in (True, False)
    with pytest.raises(SessionError, match=r"target='lair' is not a target"):
        s.reset(seed=1, start="door", bindings={"target": "lair"})
    s.reset(seed=1, start="door", bindings={"target": "door"})
    assert s.records[-1] == {"op": "reset", "tick": 0, "seed": 1, "start": "door", "bindings": {"target": "door"}}
    again = Session.from_begin(s.records[0], world=world)
    assert again.automaton.parameters == ("target",) and again.trainer.bindings == {"target": "key"}



def test_a_parameterised_automaton_is_reopened_with_its_parameters_and_new_bindings(tmp_path):
    go_to = {"name": "facing", "kind": "categorical", "values": [False, True], "parameters": ["target"], "bindings": {"target": "$target"}}
    lib = tmp_path / "lib.json"
    s = Session(make_world(WORLD), name="go_to", states={"left": "left", "forward": "forward"}, features=[go_to],
                parameters=["target"], bindings={"target": "key"}, library=lib, world_spec=WORLD)
    s.direct("left")
    s.step(2)
    s.direct("forward")
    s.save()
    again = Session.reopen(make_world(WORLD), library=lib, name="go_to", bindings={"target": "door"}, world_spec=WORLD)
    assert again.automaton.parameters == ("target",) and again.trainer.bindings == {"target": "door"}
    assert len(again.automaton.examples) == 4
    with pytest.raises(SessionError, match=r"target='ball' is not a target"):
        Session.reopen(make_world(WORLD), library=lib, name="go_to", bindings={"target": "ball"}, world_spec=WORLD)

def test_bad_bindings_in_a_demonstration_are_refused_naming_the_field(tmp_path):
    doc = json.loads(DEMO.read_text())
    doc["phases"][1]["states"]["go_key"]["bindings"] = {"target": 3}
    (tmp_path / "bad.json").write_text(json.dumps(doc))
    with pytest.raises(DemoError, match=r"phases\[1\].states.go_key.bindings: must map parameters to target names"):
        demonstration.load(tmp_path / "bad.json")


def test_an_old_demonstration_names_its_world_by_kind_and_is_read_with_a_message(tmp_path):
    doc = json.loads((DEMO.parent / "ball-servo.json").read_text())
    doc["world"] = {"kind": "humanoid", "params": {}}
    (tmp_path / "old.json").write_text(json.dumps(doc))
    with pytest.warns(UserWarning, match=r"is the old form, read as \{'id': 'humanoid/BallField-v1'"):
        demonstration.load(tmp_path / "old.json")
