"""Automaton semantics: start state, flag states, one active state, per-tick order, recursion,
parameters and the trivial automaton."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hfa import FLAGS, START, Automaton, FeatureUse, State, categorical, continuous, trivial
from hfa.errors import Error, FeatureError, RecursionRefused, UnboundParameter
from hfa.testing import ScriptedBehaviour, ScriptedWorld

IDLE = {"done": False, "failed": False}


def commanded(name, behaviours, *, features=(), parameters=()):
    """An automaton whose every state goes wherever the world's ``cmd`` feature says."""
    targets = (START, *behaviours, *FLAGS)
    cmd = categorical("cmd", targets)
    auto = Automaton(name, behaviours, [cmd, *features], parameters=parameters)
    for state in (START, *behaviours):
        for target in targets:
            auto.examples.record(state, target, {"cmd": target, **IDLE}, time_s=0.0)
    return auto.fit()


def world_for(auto, log=None, **values):
    return ScriptedWorld(auto.features, {"cmd": START, **values}, log=log)


def running_states(auto):
    return [name for name, state in auto.states.items() if state.behavior.running]


def test_start_state_idles_and_is_reserved():
    auto = commanded("a", {"x": ScriptedBehaviour("x")})
    world = world_for(auto)
    auto.start(world)
    for _ in range(3):
        auto.pulse(world)
    assert auto.current == START
    assert world.body.motions == []
    assert auto.states[START].behavior.name == "idle"
    for reserved in (START, *FLAGS):
        with pytest.raises(ValueError, match="reserved"):
            auto.add_state(reserved, ScriptedBehaviour("y"))


def test_per_tick_order_is_query_then_stop_and_start_on_change_then_pulse():
    log = []
    auto = commanded("a", {"x": ScriptedBehaviour("x", log), "y": ScriptedBehaviour("y", log)})
    world = world_for(auto, log)
    auto.start(world)
    assert log == []
    steps = []
    for cmd in ("x", "x", "y", "done", START):
        world.values["cmd"] = cmd
        log.clear()
        auto.pulse(world)
        steps.append(list(log))
    obs = ("observe", None)
    assert steps == [
        [obs, ("start", "x"), ("pulse", "x")],
        [obs, ("pulse", "x")],
        [obs, ("stop", "x"), ("start", "y"), ("pulse", "y")],
        [obs, ("stop", "y")],  # the flag state jumps to start (idle) in the same tick
        [obs],
    ]


def test_flag_state_raises_the_flag_and_jumps_to_start_in_the_same_tick():
    auto = commanded("a", {"x": ScriptedBehaviour("x")})
    world = world_for(auto)
    auto.start(world)
    for flag in FLAGS:
        world.values["cmd"] = "x"
        auto.pulse(world)
        world.values["cmd"] = flag
        auto.pulse(world)
        assert auto.current == START
        assert (auto.done, auto.failed) == (flag == "done", flag == "failed")
        assert running_states(auto) == [START]


def test_a_child_flag_is_seen_by_the_parent_from_the_pulse_that_raised_it_until_the_next():
    # [OPEN] choice: flags are lowered at the start of the child's next pulse or at its restart.
    child = commanded("child", {"x": ScriptedBehaviour("x")})
    after = ScriptedBehaviour("after")
    parent = Automaton("parent", {"c": child, "after": after})
    parent.examples.record(START, "c", IDLE, time_s=0.0)
    parent.examples.record("c", "after", {"done": True, "failed": False}, time_s=1.0)
    parent.fit()
    world = ScriptedWorld(child.features, {"cmd": "x"})
    parent.start(world)
    parent.pulse(world)  # parent: start -> c; child: start -> x
    assert (parent.current, child.current) == ("c", "x")
    world.values["cmd"] = "done"
    parent.pulse(world)  # child raises done on this pulse; the parent has not seen it yet
    assert child.done and parent.current == "c"
    assert parent.observe(world)["done"] is True
    world.values["cmd"] = "x"
    parent.pulse(world)  # the parent sees done and leaves c; the child is stopped
    assert parent.current == "after" and not child.running
    assert not parent.done


def test_a_child_flag_is_lowered_by_its_next_pulse_that_does_not_raise_it():
    child = commanded("child", {"x": ScriptedBehaviour("x")})
    parent = Automaton("parent", {"c": child})
    parent.examples.record(START, "c", IDLE, time_s=0.0)
    parent.fit()
    world = ScriptedWorld(child.features, {"cmd": "failed"})
    parent.start(world)
    parent.pulse(world)  # parent enters c; child goes start -> failed -> start
    assert child.failed and parent.observe(world)["failed"] is True
    world.values["cmd"] = START
    parent.pulse(world)  # the parent has no rule for failed: it stays and pulses the child
    assert parent.current == "c" and not child.failed
    assert parent.observe(world)["failed"] is False


def test_starting_resets_to_the_start_state_and_clears_flags():
    auto = commanded("a", {"x": ScriptedBehaviour("x")})
    world = world_for(auto, cmd="x")
    auto.start(world)
    auto.pulse(world)
    assert auto.current == "x"
    auto.stop(world)
    assert running_states(auto) == []
    auto.start(world)
    assert auto.current == START and running_states(auto) == [START]
    world.values["cmd"] = "done"
    auto.pulse(world)
    assert auto.done
    auto.start(world)
    assert not auto.done


STATES = ("a", "b", "c")


@settings(max_examples=60, deadline=None, derandomize=True, database=None)
@given(commands=st.lists(st.sampled_from((START, *STATES, *FLAGS)), max_size=30),
       restart_at=st.integers(min_value=0, max_value=30))
def test_property_one_active_state_flags_jump_to_start_and_start_resets(commands, restart_at):
    auto = commanded("p", {s: ScriptedBehaviour(s) for s in STATES})
    world = world_for(auto)
    auto.start(world)
    assert auto.current == START and running_states(auto) == [START]
    for i, cmd in enumerate(commands):
        if i == restart_at:
            auto.start(world)
            assert auto.current == START and running_states(auto) == [START]
            assert not auto.done and not auto.failed
        world.values["cmd"] = cmd
        auto.pulse(world)
        assert running_states(auto) == [auto.current]
        if cmd in FLAGS:
            assert auto.current == START
            assert (auto.done, auto.failed) == (cmd == "done", cmd == "failed")
        else:
            assert auto.current == cmd and not auto.done and not auto.failed


def test_unknown_next_state_is_an_error():
    auto = Automaton("a", {"x": ScriptedBehaviour("x")})
    auto.examples.record(START, "ghost", IDLE, time_s=0.0)
    auto.fit()
    world = ScriptedWorld()
    auto.start(world)
    with pytest.raises(Error, match="ghost"):
        auto.pulse(world)


def test_construction_validates():
    with pytest.raises(ValueError, match="name"):
        Automaton("", {})
    with pytest.raises(TypeError, match="Behavior"):
        Automaton("a", {"x": "walk"})
    with pytest.raises(ValueError, match="unique"):
        Automaton("a", {}, [continuous("x"), continuous("x")])
    with pytest.raises(ValueError, match="done"):
        Automaton("a", {}, [continuous("done")])
    auto = Automaton("a", {"x": ScriptedBehaviour("x")})
    with pytest.raises(ValueError, match="already exists"):
        auto.add_state("x", ScriptedBehaviour("x2"))


def test_features_include_the_automatic_done_and_failed():
    auto = Automaton("a", {}, [continuous("x")])
    assert [(f.name, f.kind) for f in auto.features] == [("x", "continuous"), ("done", "categorical"), ("failed", "categorical")]
    assert auto.features[1].values == (False, True)


def test_observe_checks_the_world_vector():
    auto = Automaton("a", {}, [continuous("x")])
    auto.start(ScriptedWorld())
    with pytest.raises(FeatureError, match="reports no feature 'x'"):
        auto.observe(ScriptedWorld(values={"y": 1.0}))
    with pytest.raises(FeatureError, match="not finite"):
        auto.observe(ScriptedWorld(values={"x": float("nan")}))
    assert auto.observe(ScriptedWorld(values={"x": 2.0, "unused": 1})) == {"x": 2.0, **IDLE}


# -- no recursion ----------------------------------------------------------------------------
def test_an_automaton_cannot_contain_itself():
    a = Automaton("a", {"x": ScriptedBehaviour("x")})
    with pytest.raises(RecursionRefused, match="a -> a"):
        a.add_state("me", a)
    assert "me" not in a.states


def test_an_automaton_cannot_contain_an_ancestor_and_the_error_names_the_cycle():
    a = Automaton("a", {"x": ScriptedBehaviour("x")})
    b = Automaton("b", {"a": a})
    c = Automaton("c", {"b": b})
    with pytest.raises(RecursionRefused, match="a -> c -> b -> a"):
        a.add_state("c", c)
    assert set(a.states) == {START, "x"}


def test_an_automaton_with_the_same_name_as_an_ancestor_is_refused():
    inner = Automaton("same", {"x": ScriptedBehaviour("x")})
    with pytest.raises(RecursionRefused, match="same"):
        Automaton("same", {"inner": inner})


@settings(max_examples=60, deadline=None, derandomize=True, database=None)
@given(data=st.data())
def test_property_adding_a_state_is_refused_exactly_when_it_makes_a_cycle(data):
    n = data.draw(st.integers(min_value=1, max_value=6))
    children = [data.draw(st.sets(st.integers(min_value=0, max_value=max(i - 1, 0)), max_size=i)) if i else set()
                for i in range(n)]
    nodes = []
    for i in range(n):
        states = {f"s{j}": nodes[j] for j in sorted(children[i])} or {"leaf": ScriptedBehaviour("leaf")}
        nodes.append(Automaton(f"n{i}", states))

    def descendants(i):
        out = set()
        for j in children[i]:
            out |= {j} | descendants(j)
        return out

    host, guest = data.draw(st.integers(0, n - 1)), data.draw(st.integers(0, n - 1))
    if host == guest or host in descendants(guest):
        with pytest.raises(RecursionRefused, match=f"n{host} -> .*n{host}$"):
            nodes[host].add_state("new", nodes[guest])
        assert "new" not in nodes[host].states
    else:
        nodes[host].add_state("new", nodes[guest])
        assert nodes[host].states["new"].behavior is nodes[guest]


# -- parameters ------------------------------------------------------------------------------
def test_a_state_parameter_bound_to_the_enclosing_parameter_gets_its_target():
    go = ScriptedBehaviour("go", parameters=("target",))
    fetch = commanded("fetch", {"go": State(go, {"target": "$thing"})}, parameters=("thing",))
    world = world_for(fetch, cmd="go")
    fetch.start(world, {"thing": "ball"})
    fetch.pulse(world)
    fetch.start(world, {"thing": "cup"})
    fetch.pulse(world)
    assert go.started_with == [{"target": "ball"}, {"target": "cup"}]


def test_a_state_parameter_bound_to_a_target():
    go = ScriptedBehaviour("go", parameters=("target",))
    auto = commanded("to_ball", {"go": State(go, {"target": "ball"})})
    world = world_for(auto, cmd="go")
    auto.start(world)
    auto.pulse(world)
    assert go.started_with == [{"target": "ball"}]


def test_parameters_bound_through_two_levels():
    go = ScriptedBehaviour("go", parameters=("target",))
    inner = commanded("inner", {"go": State(go, {"target": "$where"})}, parameters=("where",))
    outer = Automaton("outer", {"run": State(inner, {"where": "$obj"})}, parameters=("obj",))
    outer.examples.record(START, "run", IDLE, time_s=0.0)
    outer.fit()
    world = world_for(inner, cmd="go")
    outer.start(world, {"obj": "goal"})
    outer.pulse(world)
    outer.pulse(world)
    assert go.started_with == [{"target": "goal"}]


def test_running_with_an_unbound_parameter_is_refused():
    go = ScriptedBehaviour("go", parameters=("target",))
    fetch = commanded("fetch", {"go": State(go, {"target": "$thing"})}, parameters=("thing",))
    with pytest.raises(UnboundParameter, match="thing"):
        fetch.start(world_for(fetch))
    loose = commanded("loose", {"go": ScriptedBehaviour("go", parameters=("target",))})
    world = world_for(loose)
    with pytest.raises(UnboundParameter, match="target"):
        loose.start(world)  # refused by the automaton's own start, after the behaviour began to start
    assert not loose.running
    with pytest.raises(Error, match="before it was started"):
        loose.pulse(world)


def test_bindings_are_checked_when_a_state_is_added():
    go = ScriptedBehaviour("go", parameters=("target",))
    with pytest.raises(ValueError, match="unknown parameter 'speed'"):
        Automaton("a", {"go": State(go, {"speed": "fast"})})
    with pytest.raises(ValueError, match=r"\$nope"):
        Automaton("a", {"go": State(go, {"target": "$nope"})}, parameters=("thing",))


def test_a_parameterised_feature_is_measured_with_its_bindings():
    dist = continuous("distance_to", parameters=("to",))
    use = FeatureUse(dist, {"to": "$thing"})
    auto = Automaton("approach", {"walk": ScriptedBehaviour("walk")}, [use], parameters=("thing",))
    key = use.key
    assert key == "distance_to(to=$thing)"
    auto.examples.record(START, "walk", {key: 2.0, **IDLE}, time_s=0.0)
    auto.examples.record("walk", START, {key: 0.1, **IDLE}, time_s=1.0)
    auto.fit()
    world = ScriptedWorld(measures={("distance_to", (("to", "ball"),)): 2.0, ("distance_to", (("to", "cup"),)): 0.1})
    auto.start(world, {"thing": "ball"})
    assert auto.observe(world)[key] == 2.0
    auto.pulse(world)
    assert auto.current == "walk"
    auto.start(world, {"thing": "cup"})
    assert auto.observe(world)[key] == 0.1
    auto.pulse(world)
    assert auto.current == START


def test_feature_bindings_are_checked_at_construction():
    dist = continuous("distance_to", parameters=("to",))
    with pytest.raises(ValueError, match="unknown parameter 'from'"):
        Automaton("a", {}, [FeatureUse(dist, {"from": "ball"})])
    with pytest.raises(ValueError, match=r"\$nope"):
        Automaton("a", {}, [FeatureUse(dist, {"to": "$nope"})], parameters=("thing",))


def test_a_parameterised_feature_the_world_cannot_measure_is_a_feature_error():
    use = FeatureUse(continuous("distance_to", parameters=("to",)), {"to": "moon"})
    auto = Automaton("approach", {}, [use])
    world = ScriptedWorld()
    auto.start(world)
    with pytest.raises(FeatureError, match=r"cannot measure feature 'distance_to\(to=moon\)'"):
        auto.observe(world)


def test_a_parameterised_feature_left_unbound_is_refused_at_start():
    use = FeatureUse(continuous("distance_to", parameters=("to",)))
    auto = Automaton("approach", {"walk": ScriptedBehaviour("walk")}, [use])
    with pytest.raises(UnboundParameter, match="to"):
        auto.start(ScriptedWorld())


# -- trivial ---------------------------------------------------------------------------------
def test_trivial_runs_its_behaviour_from_the_first_pulse_on():
    log = []
    b = ScriptedBehaviour("walk", log)
    t = trivial(b, "walk2")
    assert t.name == "walk2" and set(t.states) == {START, "walk"}
    world = ScriptedWorld()
    t.start(world)
    for _ in range(4):
        t.pulse(world)
    assert t.current == "walk"
    assert log == [("start", "walk")] + [("pulse", "walk")] * 4


def test_trivial_lets_one_behaviour_be_two_states_of_a_higher_automaton():
    log = []
    top = Automaton("top", {"one": ScriptedBehaviour("walk", log), "two": trivial(ScriptedBehaviour("walk", log), "walk2")},
                    [categorical("side", ("L", "R"))])
    for state in (START, "one", "two"):
        top.examples.record(state, "one", {"side": "L", **IDLE}, time_s=0.0)
        top.examples.record(state, "two", {"side": "R", **IDLE}, time_s=0.0)
    top.fit()
    world = ScriptedWorld(top.features, {"side": "L"})
    top.start(world)
    top.pulse(world)
    world.values["side"] = "R"
    top.pulse(world)
    top.pulse(world)
    assert top.current == "two"
    assert log == [("start", "walk"), ("pulse", "walk"), ("stop", "walk"), ("start", "walk"), ("pulse", "walk"), ("pulse", "walk")]


def test_trivial_passes_the_behaviours_flags_on():
    child = commanded("child", {"x": ScriptedBehaviour("x")})
    t = trivial(child, "child2")
    world = ScriptedWorld(child.features, {"cmd": "x"})
    t.start(world)
    t.pulse(world)
    world.values["cmd"] = "done"
    t.pulse(world)  # the child raises done
    t.pulse(world)  # the trivial automaton sees it and raises its own
    assert t.done and t.current == START


def test_trivial_of_a_parameterised_behaviour_takes_the_same_parameters():
    go = ScriptedBehaviour("go", parameters=("target",))
    t = trivial(go, "go2")
    assert t.parameters == ("target",)
    world = ScriptedWorld()
    t.start(world, {"target": "ball"})
    t.pulse(world)
    assert go.started_with == [{"target": "ball"}]


@settings(max_examples=40, deadline=None, derandomize=True, database=None)
@given(commands=st.lists(st.tuples(st.sampled_from((START, "inner", "b", *FLAGS)), st.sampled_from((START, "x", "y", *FLAGS))),
                         max_size=25))
def test_property_a_hierarchy_runs_exactly_one_path_of_states(commands):
    inner = Automaton("inner", {"x": ScriptedBehaviour("x"), "y": ScriptedBehaviour("y")}, [categorical("low", (START, "x", "y", *FLAGS))])
    top = Automaton("top", {"inner": inner, "b": ScriptedBehaviour("b")}, [categorical("high", (START, "inner", "b", *FLAGS))])
    for auto, key, names in ((inner, "low", ("x", "y")), (top, "high", ("inner", "b"))):
        for state in (START, *names):
            for target in (START, *names, *FLAGS):
                auto.examples.record(state, target, {key: target, **IDLE}, time_s=0.0)
        auto.fit()
    world = ScriptedWorld((*inner.features, *top.features), {"low": START, "high": START})
    top.start(world)
    for high, low in commands:
        world.values.update(high=high, low=low)
        top.pulse(world)
        assert running_states(top) == [top.current]
        if top.current == "inner":
            assert inner.running and running_states(inner) == [inner.current]
        else:
            assert not inner.running and running_states(inner) == []


def test_a_trainer_teaches_a_parameterised_automaton_bound_to_one_target_then_another():
    from hfa.training import Trainer

    go = ScriptedBehaviour("go", parameters=("target",))
    fetch = Automaton("fetch", {"go": State(go, {"target": "$thing"})}, parameters=("thing",))
    world = ScriptedWorld(fetch.features, {}, targets=("ball", "cup"))
    trainer = Trainer(fetch, world, bindings={"thing": "ball"})
    trainer.direct("go")
    trainer.step()
    trainer.restart(bindings={"thing": "cup"})
    trainer.direct("go")
    assert go.started_with == [{"target": "ball"}, {"target": "cup"}]
    with pytest.raises(UnboundParameter):
        Trainer(Automaton("fetch2", {"go": State(go, {"target": "$thing"})}, parameters=("thing",)), world)
