import pytest

from hfa import doorkey_demo as dk
from hfa.doorkey import DoorKeyWorld, features_of
from hfa.errors import UnboundParameter
from hfa.library import Library


@pytest.fixture(scope="module")
def world():
    w = DoorKeyWorld()
    yield w
    w.close()


def test_features_come_from_the_agents_own_observation(world):
    world.reset(seed=5, options={"start": "goal"})
    values = features_of(world.observation)
    assert values["ahead"] == "door_open" and values["door_open"]
    assert values["facing"] == {"key": False, "door": True, "goal": False}
    assert values["visible"]["key"] is False  # carried
    assert values["ahead_cells"]["door"] == 1.0 and values["right_cells"]["door"] == 0.0
    assert world.measure("ahead_cells", {"target": "goal"}) == values["ahead_cells"]["goal"] > 1
    with pytest.raises(KeyError, match=r"targets: \['key', 'door', 'goal'\]"):
        world.measure("facing", {"target": "ball"})
    with pytest.raises(ValueError, match=r"start: must be one of \['key', 'door', 'goal'\], got 'lair'"):
        world.reset(seed=0, options={"start": "lair"})


def test_the_scripted_rule_reaches_each_target_and_the_whole_task(world):
    for seed in range(10):
        world.reset(seed=seed)
        for target, act in (("key", "pickup"), ("door", "toggle"), ("goal", "forward")):
            for _ in range(30):
                move = dk.navigate(world.body.action or "start", *(world.measure(n, {"target": target}) for n in ("facing", "ahead_cells", "right_cells")),
                                   world.observe()["ahead"])
                if move == "done":
                    break
                world.body.perform(move)
                world.tick()
            world.body.perform(act)
            world.tick()
        assert world.truth().success, seed


def test_go_to_is_taught_once_and_used_three_times_with_bindings(world, tmp_path):
    go_to = dk.teach(dk.go_to_automaton(), world, dk.GoToDemonstrator(), dk.go_to_plan(dk.GO_TO_EPISODES), ends_with_flag=True)
    top = dk.teach(dk.doorkey_automaton(go_to), world, dk.DoorKeyDemonstrator(), dk.TOP_PLAN, ends_with_flag=False)
    assert [top.states[s].bindings for s in ("go_key", "go_door", "go_goal")] == [{"target": t} for t in ("key", "door", "goal")]
    assert {top.states[s].behavior for s in ("go_key", "go_door", "go_goal")} == {go_to}
    Library(tmp_path / "lib.json").save(top)
    loaded = Library(tmp_path / "lib.json").load("doorkey")
    assert Library(tmp_path / "lib.json").entry("go_to")["parameters"] == ["target"]
    runs = [dk.run_task(loaded, world, seed) for seed in range(20_000, 20_030)]
    assert sum(r["success"] for r in runs) >= 29


def test_a_binding_to_a_target_the_world_lacks_is_refused_with_the_targets(world):
    auto = dk.doorkey_automaton(dk.go_to_automaton())
    auto.states["go_key"] = auto.states["go_key"].__class__(auto.states["go_key"].behavior, {"target": "ball"})
    with pytest.raises(UnboundParameter, match=r"state 'go_key', parameter 'target' is bound to 'ball', not a target of the world; targets: \['key', 'door', 'goal'\]"):
        dk.teach(auto, world, dk.DoorKeyDemonstrator(), dk.TOP_PLAN, ends_with_flag=False)


def test_the_hierarchy_needs_fewer_examples_than_the_monolithic_automaton():
    out = dk.compare(episode_counts=(dk.GO_TO_EPISODES,), trials=10, progress=False)
    (point,) = out["curve"]
    assert point["hierarchical"]["success_rate"] >= 0.95
    assert point["monolithic"]["success_rate"] < point["hierarchical"]["success_rate"]
    assert out["examples_to_95"]["hierarchical"] == point["hierarchical"]["n_examples"]
