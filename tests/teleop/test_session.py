"""Session rules in the toy world: training, testing, correction, undo, blame, save and reopen."""

import json
import threading

import pytest

from hfa.library import Library
from teleop import Session, SessionError
from teleop.journal import Journal, resume
from teleop.session import choices
from teleop.clock import RealtimeClock
from teleop.demonstrators import ExpertDemonstrator
from teleop.recording import BALL_SERVO_FEATURES, BALL_SERVO_STATES
from teleop.script import Episode, run
from teleop.worlds import make_world

from conftest import TOY

PLAN = [Episode(seed=1, start=1), Episode(seed=2, start=2), Episode(seed=3, start=3), Episode(seed=4, start=2, test=True)]


def test_directing_a_new_behaviour_performs_it_and_stores_the_two_examples(session):
    before = session.world.observe()
    added = session.direct("forwardL")
    assert session.state == "forwardL"
    assert [(e.state, e.next_state, e.kind) for e in added] == [("start", "forwardL", "directive"), ("forwardL", "forwardL", "default")]
    assert added[0].features == {**{k: before[k] for k in BALL_SERVO_FEATURES}, "done": False, "failed": False}
    x0 = session.world.x
    session.step(10)
    assert session.world.x > x0  # it walks
    assert session.direct("forwardL") == []  # not a new behaviour
    assert len(session.automaton.examples) == 2


def test_every_directive_is_recorded_with_its_tick(session):
    seen = []
    session.subscribe(seen.append, past=True)
    session.step(3)
    session.direct("left")
    assert seen[0]["op"] == "begin" and seen[0]["states"]["left"] == {"atomic": "turn_left"}
    assert seen[-1]["op"] == "direct" and seen[-1]["tick"] == 3 and len(seen[-1]["examples"]) == 2


def test_testing_mode_lets_the_learned_automaton_drive_to_the_ball(session):
    run(session, ExpertDemonstrator(), PLAN, save=False)
    session.reset(seed=99, start=3)
    session.test()
    visited = set()
    while not session.world.reached() and session.world.time_s < 60:
        session.step()
        visited.add(session.state)
    assert session.world.reached()
    assert session.records[-1]["op"] == "test"  # no directive was needed
    assert "forwardR" in visited  # start 3 has the ball on the right


def test_a_correction_while_testing_goes_back_to_training_and_adds_examples(session):
    session.direct("forwardL")
    session.test()
    assert session.mode == "testing"
    added = session.direct("left")
    assert session.mode == "training" and session.state == "left"
    assert [e.kind for e in added] == ["correction", "default"]


def test_undo_drops_the_last_directives_examples_and_goes_back(session):
    session.direct("forwardL")
    session.step(5)
    session.direct("left")
    session.step(5)
    session.direct("right")
    removed = session.undo(2)
    assert {e.next_state for e in removed} == {"left", "right"}
    assert session.state == "forwardL" and session.mode == "training"
    assert [(e.state, e.next_state) for e in session.automaton.examples] == [("start", "forwardL"), ("forwardL", "forwardL")]
    assert session.records[-1] == {"op": "undo", "tick": 10, "k": 2, "removed": 4}


def test_blame_names_the_examples_behind_a_wrong_transition_and_forget_drops_them(session):
    session.direct("forwardL")
    session.step(3)
    session.direct("right")  # the typo: the ball is on the left
    session.step(3)
    session.direct("forwardL")
    session.reset(seed=1, start=1)
    session.test()
    session.step()
    assert session.last_transition["from"] == "start"
    while session.last_transition["to"] != "right":
        session.step()
    culprits = session.blame()
    assert culprits and all(e.next_state == "right" and e.state == session.last_transition["from"] for e in culprits)
    session.forget(culprits[:1])
    assert culprits[0] not in session.automaton.examples.examples
    assert session.records[-1]["op"] == "forget"
    with pytest.raises(SessionError, match="no such example"):
        session.forget(culprits[:1])


def test_a_wrong_button_fixed_at_once_is_flagged_as_a_contradiction_and_forgetting_it_clears_the_flag(session):
    session.direct("forwardL")
    session.step(5)
    assert session.contradictions() == []
    slip = session.direct("right")  # the wrong button, and at once (same features) the one meant
    session.direct("left")
    (flag,) = session.contradictions()
    assert flag.state == "right" and flag.features == slip[1].features
    assert {label: [(e.kind, e.directive) for e in es] for label, es in flag.labels.items()} == {
        "right": [("default", 2)], "left": [("directive", 3)]}
    assert f"directive 2 at {slip[0].time_s:.1f} s" in flag.text()
    session.forget(slip)
    assert session.contradictions() == []


def test_save_discards_unused_states_and_reopen_trains_further(session, library):
    session.direct("forwardL")
    session.step(20)
    session.direct("left")
    session.save()
    entry = Library(library).entry("servo")
    assert sorted(entry["states"]) == ["forwardL", "left"]  # right and forwardR were never used
    assert Library(library).load("servo").fitted
    again = Session.reopen(make_world(TOY), library=library, name="servo", add_states={"right": "turn_right"}, seed=5, start=3)
    assert len(again.automaton.examples) == 4
    again.direct("right")
    again.save()
    assert len(Library(library).entry("servo")["examples"]) == 6
    assert sorted(Library(library).entry("servo")["states"]) == ["forwardL", "left", "right"]


def test_save_under_a_new_name_keeps_the_old_entry_and_resume_replays_the_rename(session, library, tmp_path):
    journal = tmp_path / "servo.jsonl"
    session.subscribe(Journal(journal), past=True)
    session.direct("forwardL")
    session.step(20)
    session.direct("left")
    session.save()
    session.step(20)
    session.direct("forwardL")
    session.save("servo_v2")
    assert session.name == "servo_v2" and session.records[-1] == {**session.records[-1], "op": "save", "name": "servo_v2"}
    old, new = Library(library).entry("servo"), Library(library).entry("servo_v2")
    assert len(new["examples"]) > len(old["examples"]) == 4
    again, _ = resume(journal, world=make_world(TOY), library=library)
    assert again.name == "servo_v2" and again.automaton.examples.to_list() == session.automaton.examples.to_list()
    again.close()
    for bad in ("", "  ", " done ", " servo_v3", "start", "done", 3):
        with pytest.raises(SessionError, match="not a valid automaton name"):
            session.save(bad)
    with pytest.raises(SessionError, match="already has an automaton 'servo'; choose another name"):
        session.save("servo")  # would replace the first version, under whatever uses it
    assert session.name == "servo_v2" and Library(library).entry("servo") == old


def test_saving_under_the_name_of_a_sub_automaton_is_refused_and_keeps_the_name(session, library):
    session.direct("forwardL")
    session.save()
    top = Session(make_world(TOY), name="top", states={"servo": {"automaton": "servo"}, "stop": "stop"}, library=library)
    top.direct("servo")
    with pytest.raises(SessionError, match="already has an automaton 'servo'"):
        top.save("servo")  # it would replace its own state, and contain itself
    assert top.name == "top" and Library(library).entry("servo")["states"].keys() == {"forwardL"}
    top.save()
    assert Library(library).names() == ["servo", "top"]


def test_bad_choices_are_refused_with_what_is_known(library):
    world = make_world(TOY)
    with pytest.raises(SessionError, match="unknown atomic behaviour 'jump'"):
        Session(world, name="x", states={"a": "jump"})
    with pytest.raises(SessionError, match="feature 'ball_colour'.*ball_size"):
        Session(world, name="x", states={"a": "turn_left"}, features=["ball_colour"])
    with pytest.raises(SessionError, match="has no library"):
        Session(world, name="x", states={"a": {"automaton": "servo"}})
    s = Session(world, name="x", states={"a": "turn_left"}, library=library)
    with pytest.raises(SessionError, match="'b' is not a state"):
        s.direct("b")


def test_a_sub_automaton_from_the_library_becomes_a_state(session, library):
    session.direct("forwardL")
    session.save()
    offer = choices(session.world, library)
    assert offer["automata"] == ["servo"] and {"turn_left", "stop"} <= set(offer["atomic"])
    assert [f["name"] for f in offer["features"]] == ["ball_x", "ball_size", "ball_visible"]
    top = Session(make_world(TOY), name="top", states={"servo": {"automaton": "servo"}, "stop": "stop"}, features=["ball_size"], library=library)
    assert top.records[0]["uses"].keys() == {"servo"}
    top.direct("servo")
    top.step(5)
    assert top.automaton.states["servo"].behavior.current == "forwardL"  # the saved servo drives inside the state
    assert json.dumps(top.snapshot())


def test_a_gui_thread_can_direct_while_the_realtime_clock_ticks(session):
    clock = RealtimeClock(session, speed=100.0)  # 1 ms per tick
    clock.start()
    errors = []

    def press():
        try:
            for state in ("left", "forwardL", "right", "forwardR") * 5:
                session.direct(state)
                session.snapshot()
        except Exception as exc:  # noqa: BLE001 - the test reports any
            errors.append(exc)

    gui = threading.Thread(target=press)
    gui.start()
    gui.join()
    while session.tick < 20:
        threading.Event().wait(0.005)
    clock.stop()
    assert not errors and clock.error is None
    assert len(session.automaton.examples) == 40
    ticks = session.tick
    threading.Event().wait(0.02)
    assert session.tick == ticks  # stopped means stopped


def test_a_session_compensating_a_reaction_time_stores_what_the_person_saw_and_replays_it(library, tmp_path):
    world = make_world(TOY)
    s = Session(world, name="servo", states=BALL_SERVO_STATES, features=BALL_SERVO_FEATURES, library=library, seed=1, start=1,
                world_spec=TOY, reaction_s=0.5)
    journal = tmp_path / "servo.jsonl"
    s.subscribe(Journal(journal), past=True)
    s.direct("forwardL")
    s.step(20)
    seen, now = s.observation(round(0.5 / world.tick_s)), world.observe()
    added = s.direct("left")
    assert seen["ball_x"] != now["ball_x"]  # the robot walked on while the person reacted
    # the transition where the person decided, the default where the new behaviour began
    assert [e.features["ball_x"] for e in added] == [seen["ball_x"], now["ball_x"]] and added[0].state == "forwardL"
    assert s.records[0]["reaction_s"] == 0.5
    again, _ = resume(journal, world=make_world(TOY), library=library)
    assert again.automaton.examples.to_list() == s.automaton.examples.to_list()
    again.close()
    s.close()
    with pytest.raises(SessionError, match=r"reaction_s: must be a number of seconds in \[0, 5\], got 9"):
        Session(make_world(TOY), name="servo", states=BALL_SERVO_STATES, features=BALL_SERVO_FEATURES, reaction_s=9)
