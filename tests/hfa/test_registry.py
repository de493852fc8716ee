import json

import pytest

from hfa import registry
from hfa.cli import main
from hfa.errors import RegistryError
from hfa.registry import Param, register
from hfa.testing import check_world
from hfa.toy import ToyWorld
from hfa.world import World

SHIPPED = ("hfa/Toy-v0", "hfa/DoorKey-v0", "humanoid/BallField-v1", "shaping/Chase-v0", "shaping/ChaseEscape-v0",
           "shaping/ChaseFeedEscape-v0", "shaping/FindHidden-v0", "shaping/Search-v0", "shaping/Forgetful-v0", "shaping/Rail-v0")


def test_installed_packages_register_their_worlds_through_entry_points():
    assert set(SHIPPED) <= set(registry.registry())


@pytest.mark.parametrize("world_id", sorted(registry.registry()))
def test_every_registered_world_passes_the_world_checker(world_id):
    world = registry.make(world_id)
    assert world.spec.id == world_id and isinstance(world, World)
    check_world(world)


def test_make_validates_parameters_and_names_the_bad_one():
    world = registry.make("hfa/Toy-v0", tick_s=0.05, turn_deg_s=45)
    assert world.tick_s == 0.05 and world.turn_deg_s == 45.0
    assert world.spec.to_dict() == {"id": "hfa/Toy-v0", "params": {"tick_s": 0.05, "turn_deg_s": 45.0}}
    with pytest.raises(RegistryError, match=r"params.tick_s: .*outside \[0.001, 1.0\]"):
        registry.make("hfa/Toy-v0", tick_s=5.0)
    with pytest.raises(RegistryError, match=r"params.speed: not a parameter of this world; known: \['ball_radius_m'"):
        registry.make("hfa/Toy-v0", speed=1.0)
    with pytest.raises(RegistryError, match=r"params.servo_noise: .*'yes' is not true or false"):
        registry.make("humanoid/BallField-v1", servo_noise="yes")
    with pytest.raises(RegistryError, match=r"params.granularity: .*3 is not one of \[2, 4"):
        registry.make("shaping/Search-v0", granularity=3)
    with pytest.raises(RegistryError, match=r"reach_m: .*True is not a finite float"):
        registry.check_named({"id": "hfa/Toy-v0", "params": {"reach_m": True}})


def test_an_unknown_id_is_refused_with_the_known_ones():
    with pytest.raises(RegistryError, match=r"unknown world id 'hfa/Toy-v9'; known: \[.*'hfa/Toy-v0'"):
        registry.make("hfa/Toy-v9")
    with pytest.raises(RegistryError, match="must be an object with 'id' and 'params'"):
        registry.check_named({"kind": "toy"})


def test_bad_registrations_are_refused():
    with pytest.raises(RegistryError, match="must look like 'namespace/Name-v0'"):
        register("Toy", "hfa.toy:ToyWorld")
    with pytest.raises(RegistryError, match="entry point must be 'module:callable'"):
        register("tests/Bad-v0", "hfa.toy.ToyWorld")
    with pytest.raises(RegistryError, match="already registered with hfa.toy:ToyWorld"):
        register("hfa/Toy-v0", "hfa.toy:FEATURES")
    with pytest.raises(RegistryError, match="parameter names repeat"):
        register("tests/Bad-v0", "hfa.toy:ToyWorld", params=(Param("tick_s", "float"), Param("tick_s", "float")))
    with pytest.raises(RegistryError, match="default 2.0 is outside"):
        Param("tick_s", "float", 2.0, 0.0, 1.0)
    with pytest.raises(RegistryError, match="type must be one of"):
        Param("n", "number")
    with pytest.raises(RegistryError, match="only numbers have bounds"):
        Param("name", "str", low=0)
    with pytest.raises(RegistryError, match="noise must be '', 'sensor' or 'body', got 'camera'"):
        Param("sd", "float", 0.0, noise="camera")
    with pytest.raises(RegistryError, match="evaluation.sd: .* is outside"):
        register("tests/Bad-v0", "hfa.toy:ToyWorld", params=(Param("sd", "float", 0.0, 0.0, 1.0, noise="sensor"),), evaluation={"sd": 5.0})
    with pytest.raises(RegistryError, match="world tests/Bad-v0: demonstrators must be 'module:callable', got 'hfa.toy'"):
        register("tests/Bad-v0", "hfa.toy:ToyWorld", demonstrators="hfa.toy")
    with pytest.raises(RegistryError, match="world tests/Bad-v0: oracle must be 'module:callable', got 3"):
        register("tests/Bad-v0", "hfa.toy:ToyWorld", oracle=3)
    assert "tests/Bad-v0" not in registry.registry()


def test_a_registration_says_which_parameters_make_trials_differ():
    spec = register("tests/Quiet-v0", ToyWorld, seeded=False, evaluation={"forward_m_s": 0.1}, params=(
        Param("forward_m_s", "float", 0.08, 0.0, 1.0), Param("drift_deg_s", "float", 0.0, 0.0, 90.0, noise="body"),
        Param("turn_deg_s", "float", 0.0, 0.0, 90.0, noise="sensor")))
    assert spec.identical_trials({}) and spec.identical_trials({"turn_deg_s": 3.0}, sees=False)
    assert not spec.identical_trials({"turn_deg_s": 3.0}) and not spec.identical_trials({"drift_deg_s": 1.0}, sees=False)
    assert not registry.spec("hfa/Toy-v0").identical_trials({})  # seeded: the seed draws the drift
    assert spec.evaluation == {"forward_m_s": 0.1}


def test_a_world_registered_from_outside_is_made_with_its_parameters():
    register("tests/SlowToy-v0", ToyWorld, params=(Param("forward_m_s", "float", 0.08, 0.0, 1.0),))
    register("tests/SlowToy-v0", ToyWorld, params=(Param("forward_m_s", "float", 0.08, 0.0, 1.0),))  # the same again: no-op
    assert registry.make("tests/SlowToy-v0", forward_m_s=0.01).forward_m_s == 0.01


def test_hfa_worlds_lists_features_targets_behaviours_and_starts(capsys):
    assert main(["worlds", "--json"]) == 0
    listed = {w["id"]: w for w in json.loads(capsys.readouterr().out)["worlds"]}
    door = listed["hfa/DoorKey-v0"]
    assert door["targets"] == ["key", "door", "goal"]
    assert {"name": "facing", "kind": "categorical", "values": [False, True], "parameters": ["target"]} in door["features"]
    assert {"pickup", "toggle", "forward"} <= set(door["behaviors"]) and set(door["starts"]) == {"key", "door", "goal"}
    assert listed["hfa/Toy-v0"]["starts"]["1"] == [-1.4, 0.0, -0.35]
    assert listed["hfa/Toy-v0"]["demonstrators"] == ["stop_when_big"] and listed["hfa/Toy-v0"]["oracle"] is None
    assert listed["humanoid/BallField-v1"]["oracle"] == "humanoid.oracle:BallServoOracle" and door["demonstrators"] == []
    assert main(["worlds", "hfa/Toy-v0"]) == 0
    out = capsys.readouterr().out
    assert "tick_s=0.1 (float in [0.001, 1.0])" in out and "behaviors: idle, walk_forward" in out


def test_command_line_parameters_are_json_or_one_of_the_words_given():
    assert registry.parse_params(["ccp_alpha=cv", "min_samples_leaf=2"], "--learner", words=("cv",)) == {"ccp_alpha": "cv", "min_samples_leaf": 2}
    with pytest.raises(RegistryError, match=r"--learner ccp_alpha: 'auto' is not a JSON value"):
        registry.parse_params(["ccp_alpha=auto"], "--learner", words=("cv",))
    with pytest.raises(RegistryError, match="is not a JSON value"):
        registry.parse_params(["ccp_alpha=cv"], "--learner")


def test_a_bad_entry_point_is_one_error_naming_it():
    for bad, says in [("nosuch.mod:Thing", "No module named 'nosuch'"), ("hfa.registry:nosuch", "has no attribute 'nosuch'"),
                      ("no colon", "must be 'module:callable'")]:
        with pytest.raises(RegistryError, match=says):
            registry.load(bad)
