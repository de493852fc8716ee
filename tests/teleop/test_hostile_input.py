"""Hostile demonstrations, journals and sessions (issue 14): refused with a package error, never a
traceback or an endless replay; a session's save never loses another process's update."""

import json
import subprocess
import sys
import textwrap
import time

import pytest

from hfa.cli import main
from hfa.errors import Error, SaveConflict
from hfa.library import Library
from teleop import Journal, JournalError, Session, resume
from teleop.demonstration import DemoError, build, load
from teleop.events import MAX_TICKS
from teleop.recording import BALL_SERVO_FEATURES, BALL_SERVO_STATES
from teleop.session import SessionError
from teleop.worlds import check_spec, make_world

TOY = {"kind": "toy", "params": {}}


def taught(library, name="approach", seed=1):
    s = Session(make_world(TOY), name=name, states=BALL_SERVO_STATES, features=BALL_SERVO_FEATURES, library=library,
                seed=seed, start=1, world_spec=TOY)
    for state in ("forwardL", "left", "right", "forwardL"):
        s.step(3)
        s.direct(state)
    s.save()
    return s


@pytest.fixture
def demo(tmp_path):
    s = taught(tmp_path / "lib.json")
    more = Session.reopen(make_world(TOY), library=tmp_path / "lib.json", name="approach", seed=4, start=2, world_spec=TOY)
    more.step(2)
    more.direct("right")
    doc = build(TOY, [s, more])  # the second phase starts from examples
    s.close()
    more.close()
    return doc


def _write(tmp_path, doc):
    path = tmp_path / "hostile.json"
    path.write_text(json.dumps(doc))
    return path


def test_a_huge_end_tick_is_refused_rather_than_replayed_for_millennia(demo, tmp_path):
    demo["phases"][0]["end_tick"] = 10**30
    with pytest.raises(DemoError, match=rf"phases\[0\].end_tick: .* is not a whole number from 0 to {MAX_TICKS}"):
        load(_write(tmp_path, demo))
    demo["phases"][0]["end_tick"] = 2**53 - 1
    start = time.process_time()
    assert main(["replay", str(_write(tmp_path, demo)), "--library", str(tmp_path / "out.json")]) == 1
    assert time.process_time() - start < 5


def _journal(path, library=None):
    """A journal of a session that began and did nothing else."""
    Session(make_world(TOY), name="servo", states=BALL_SERVO_STATES, features=BALL_SERVO_FEATURES, library=library, seed=1,
            start=1, world_spec=TOY, observers=[Journal(path)]).close()


def test_a_journal_tick_beyond_the_limit_is_refused(tmp_path):
    path = tmp_path / "j.jsonl"
    _journal(path)
    with open(path, "a") as f:
        f.write(json.dumps({"seq": 1, "op": "test", "tick": 10**15}) + "\n")
    with pytest.raises(JournalError, match=r"j.jsonl:2.tick: 1000000000000000 is not a whole number from 0"):
        resume(path)


def test_a_session_refuses_to_step_past_its_limit():
    s = Session(make_world(TOY), name="servo", states=BALL_SERVO_STATES, features=BALL_SERVO_FEATURES, seed=1, start=1)
    with pytest.raises(SessionError, match=f"limit of {MAX_TICKS} ticks"):
        s.step(MAX_TICKS + 1)


@pytest.mark.parametrize("edit, message", [
    (lambda p: p["examples"].append({**p["examples"][0], "features": {"ball_x": 1.0}}), r"examples\[\d+\]: feature vector mismatch"),
    (lambda p: p["features"].append(dict(p["features"][0])), r"features\[\d\].name: .* is repeated"),
    (lambda p: p["features"].append({"name": "c", "kind": "categorical", "values": [[1]]}), "categorical values must be"),
    (lambda p: p["features"].append({"name": "t", "kind": "toroidal", "period": 5e-324}), "toroidal period"),
    (lambda p: p["states"].update({"": {"atomic": "stop"}}), r"states.: the name is empty or reserved"),
    (lambda p: p["examples"][0]["features"].update(ball_x=10**400), "ball_x"),
    (lambda p: p["examples"][0].update(time_s=10**400), "time_s"),
    (lambda p: p["examples"][0]["features"].update(ball_x=[[[[1]]]]), "expected a number"),
])
def test_a_hostile_phase_is_refused_with_a_package_error_naming_the_place(demo, tmp_path, edit, message):
    edit(demo["phases"][1])
    with pytest.raises(DemoError, match=message):
        load(_write(tmp_path, demo))
    assert main(["replay", str(_write(tmp_path, demo)), "--library", str(tmp_path / "out.json")]) == 1


@pytest.mark.parametrize("spec, message", [
    ({"kind": "toy", "params": {"drift_deg_s": 1e308}}, r"drift_deg_s: parameter 'drift_deg_s': value 1e[+]308 is outside \[0.0, 90.0\]"),
    ({"kind": "toy", "params": {"tick_s": int("1" + "0" * 400)}}, "tick_s"),
    ({"kind": "humanoid", "params": {"servo_noise": 1}}, "servo_noise: parameter 'servo_noise': value 1 is not true or false"),
])
def test_world_parameters_out_of_range_are_refused(spec, message):
    with pytest.raises(ValueError, match=message):
        check_spec(spec)


def test_a_huge_start_pose_is_refused_not_overflowing(demo, tmp_path):
    demo["phases"][0]["start"] = [int("1" + "0" * 400), 0, 0]
    with pytest.raises(DemoError, match=r"phases\[0\].start"):
        load(_write(tmp_path, demo))


def test_a_journal_line_nested_deeply_is_corruption_not_a_recursion_error(tmp_path):
    path = tmp_path / "j.jsonl"
    _journal(path)
    with open(path, "a") as f:
        f.write("[" * 100_000 + "]" * 100_000 + "\n" + json.dumps({"seq": 2, "op": "test", "tick": 1}) + "\n")
    with pytest.raises(JournalError, match="j.jsonl:2: not a journal record .*nested too deeply"):
        resume(path)


@pytest.mark.parametrize("library", [1, "", "a\0b"])
def test_a_journal_with_a_bad_library_field_is_refused(tmp_path, library):
    path = tmp_path / "j.jsonl"
    _journal(path)
    lines = path.read_text().splitlines()
    begin = json.loads(lines[0]) | {"library": library}
    path.write_text(json.dumps(begin) + "\n")
    with pytest.raises(JournalError, match=r"j.jsonl:1.library"):
        resume(path)


def test_a_journal_from_elsewhere_cannot_choose_where_the_resumed_session_writes(tmp_path):
    path = tmp_path / "j.jsonl"
    far = tmp_path / "elsewhere" / "deep" / "lib.json"
    _journal(path, library=far)
    with pytest.raises(JournalError, match="neither an existing file nor in the journal's folder"):
        resume(path)
    assert not (tmp_path / "elsewhere").exists()
    session, _ = resume(path, library=tmp_path / "mine.json")  # explicitly: fine
    session.close()


def test_shaping_errors_are_toolkit_errors():
    from shaping.errors import Error as ShapingError
    assert issubclass(ShapingError, Error)


RETRAIN = textwrap.dedent("""
    import sys
    from teleop.recording import BALL_SERVO_FEATURES, BALL_SERVO_STATES
    from teleop.session import Session
    from teleop.worlds import make_world
    s = Session.reopen(make_world({"kind": "toy", "params": {}}), library=sys.argv[1], name="approach", seed=5, start=2)
    s.step(4)
    s.direct("right")
    s.save()
""")


def test_a_session_saving_a_hierarchy_keeps_a_part_another_process_retrained(tmp_path):
    lib = tmp_path / "lib.json"
    taught(lib).close()
    top = Session(make_world(TOY), name="approach_and_stop", states={"go": {"automaton": "approach"}, "halt": "stop"},
                  features=["ball_visible"], library=lib, seed=2, start=1)
    proc = subprocess.run([sys.executable, "-c", RETRAIN, str(lib)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    retrained = Library(lib).entry("approach")
    top.direct("go")
    top.step(2)
    top.direct("halt")
    top.save()
    assert Library(lib).entry("approach") == retrained
    assert Library(lib).load("approach_and_stop").states["go"].behavior.examples.to_list() == retrained["examples"]


def test_a_reopened_session_refuses_to_overwrite_an_entry_saved_meanwhile(tmp_path):
    lib = tmp_path / "lib.json"
    taught(lib).close()
    mine = Session.reopen(make_world(TOY), library=lib, name="approach", seed=3, start=1)
    proc = subprocess.run([sys.executable, "-c", RETRAIN, str(lib)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    mine.step(2)
    mine.direct("left")
    with pytest.raises(SaveConflict, match="approach"):
        mine.save()
    assert mine.name == "approach"
