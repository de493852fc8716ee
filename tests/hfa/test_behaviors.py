"""The behaviour interface: start/pulse/stop, readable flags, and the stock atomic behaviours."""

import pytest

from hfa import Behavior
from hfa.behaviors import ATOMIC, make_atomic, register_atomic
from hfa.errors import Error, UnboundParameter
from hfa.testing import ScriptedBehaviour, ScriptedWorld, check_behaviour
from hfa.world import Motion


def test_flags_are_raised_on_their_pulse_and_cleared_at_the_next_pulse():
    world = ScriptedWorld()
    b = ScriptedBehaviour("b", flags={2: "done", 4: "failed"})
    b.start(world)
    seen = []
    for _ in range(5):
        b.pulse(world)
        seen.append((b.done, b.failed))
    assert seen == [(False, False), (True, False), (False, False), (False, True), (False, False)]


def test_a_raised_flag_stays_readable_until_the_next_pulse_even_after_stop():
    world = ScriptedWorld()
    b = ScriptedBehaviour("b", flags={1: "done"})
    b.start(world)
    b.pulse(world)
    b.stop(world)
    assert b.done and not b.running
    b.start(world)
    assert not b.done and not b.failed


def test_start_clears_flags_and_binds_parameters():
    world = ScriptedWorld()
    b = ScriptedBehaviour("go", flags={1: "failed"}, parameters=("target",))
    b.start(world, {"target": "ball"})
    b.pulse(world)
    assert b.failed
    b.start(world, {"target": "goal"})
    assert not b.failed
    assert b.started_with == [{"target": "ball"}, {"target": "goal"}]
    assert b.bindings == {"target": "goal"}


def test_start_with_an_unbound_parameter_is_refused():
    b = ScriptedBehaviour("go", parameters=("target", "speed"))
    with pytest.raises(UnboundParameter, match="speed"):
        b.start(ScriptedWorld(), {"target": "ball"})
    assert not b.running


def test_pulse_before_start_is_refused_and_stop_is_idempotent():
    log = []
    b = ScriptedBehaviour("b", log)
    with pytest.raises(Error, match="before it was started"):
        b.pulse(ScriptedWorld())
    b.stop(ScriptedWorld())
    assert log == []
    b.start(ScriptedWorld())
    b.stop(ScriptedWorld())
    b.stop(ScriptedWorld())
    assert log == [("start", "b"), ("stop", "b")]


def test_starting_a_running_behaviour_stops_it_first():
    log = []
    b = ScriptedBehaviour("b", log)
    b.start(ScriptedWorld())
    b.start(ScriptedWorld())
    assert log == [("start", "b"), ("stop", "b"), ("start", "b")]


def test_unknown_flag_is_refused():
    b = ScriptedBehaviour("b", flags={1: "finished"})
    b.start(ScriptedWorld())
    with pytest.raises(ValueError, match="unknown flag"):
        b.pulse(ScriptedWorld())


@pytest.mark.parametrize("name", sorted(ATOMIC))
def test_every_registered_atomic_behaviour_keeps_the_contract(name):
    check_behaviour(make_atomic(name), ScriptedWorld())


def test_check_behaviour_catches_a_behaviour_that_ignores_the_contract():
    class Sloppy(Behavior):
        name = "sloppy"

        def pulse(self, world):  # overrides the life cycle: accepts pulses before start
            self.on_pulse(world)

    with pytest.raises(Error, match="before start"):
        check_behaviour(Sloppy(), ScriptedWorld())


@pytest.mark.parametrize("name, motion", [("walk_forward", Motion.FORWARD), ("turn_left", Motion.LEFT),
                                          ("turn_right", Motion.RIGHT), ("stop", Motion.STOP),
                                          ("walk_forward_left", Motion.FORWARD_LEFT), ("walk_forward_right", Motion.FORWARD_RIGHT)])
def test_locomotion_commands_the_body_on_start_and_pulse_and_stops_it_on_stop(name, motion):
    world = ScriptedWorld()
    b = make_atomic(name)
    b.start(world)
    b.pulse(world)
    b.stop(world)
    assert world.body.motions == [motion, motion, Motion.STOP]


def test_idle_commands_nothing():
    world = ScriptedWorld()
    b = make_atomic("idle")
    b.start(world)
    b.pulse(world)
    b.stop(world)
    assert world.body.motions == []


def test_make_atomic_names_the_known_behaviours_and_registration_refuses_clashes():
    with pytest.raises(KeyError, match="walk_forward"):
        make_atomic("fly")
    assert make_atomic("idle") is not make_atomic("idle")

    class Nameless(Behavior):
        pass

    with pytest.raises(ValueError, match="no name"):
        register_atomic(Nameless)

    class Impostor(Behavior):
        name = "idle"

    with pytest.raises(ValueError, match="already registered"):
        register_atomic(Impostor)
