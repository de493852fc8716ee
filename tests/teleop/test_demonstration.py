"""Demonstration files: exact replay, the hierarchy, and validation with clear errors."""

import json

import pytest

from hfa.library import Library
from teleop import DemoError, demonstration
from teleop.recording import record
from teleop.worlds import make_world

from conftest import TOY


@pytest.fixture(scope="module")
def servo_demo(tmp_path_factory):
    lib = tmp_path_factory.mktemp("rec") / "library.json"
    return record("ball-servo", world=TOY, library=lib), lib


def test_replay_gives_identical_examples_and_the_same_automaton(servo_demo, tmp_path):
    demo, recorded = servo_demo
    path = tmp_path / "demo.json"
    demonstration.write(path, demo)
    phases = demonstration.replay(demonstration.load(path), library=tmp_path / "replayed.json")
    assert phases == [{"name": "ball_servo", "n_examples": demo["phases"][0]["n_examples"], "end_tick": demo["phases"][0]["end_tick"],
                       "examples_match": True, "saved": True}]
    assert Library(tmp_path / "replayed.json").entry("ball_servo") == Library(recorded).entry("ball_servo")


def test_replay_under_another_name(servo_demo, tmp_path):
    demo, recorded = servo_demo
    demonstration.replay(demo, library=tmp_path / "lib.json", save_name="servo2")
    assert Library(tmp_path / "lib.json").names() == ["servo2"]
    assert Library(tmp_path / "lib.json").entry("servo2")["examples"] == Library(recorded).entry("ball_servo")["examples"]


def test_a_changed_directive_is_detected_as_a_different_demonstration(servo_demo, tmp_path):
    demo, _ = servo_demo
    changed = json.loads(json.dumps(demo))
    phase = changed["phases"][0]
    first = next(i for i, e in enumerate(phase["events"]) if e["op"] == "direct" and e["tick"] > 0)
    for e in phase["events"][first:]:
        e["tick"] += 3  # the demonstrator pressed 0.3 s later from there on
    phase["end_tick"] += 3
    assert demonstration.replay(changed, library=tmp_path / "lib.json")[0]["examples_match"] is False


def test_the_hierarchy_stops_the_robot_short_of_the_ball(tmp_path):
    demo = record("approach-and-stop", world=TOY, library=tmp_path / "rec.json")
    assert [p["name"] for p in demo["phases"]] == ["approach", "approach_and_stop"]
    assert demo["phases"][1]["uses"].keys() == {"approach"}
    phases = demonstration.replay(demo, library=tmp_path / "lib.json")
    assert all(p["examples_match"] for p in phases)
    top = Library(tmp_path / "lib.json").load("approach_and_stop")
    world = make_world(TOY)
    world.reset(seed=5, options={"pose": (0.99, 0.99, -3 * 3.14159 / 4 + 0.6)})
    top.start(world)
    for _ in range(600):
        top.pulse(world)
        world.tick()
    assert top.current == "stop" and 0.15 < world.distance() < 0.40


def _write(tmp_path, doc):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    return path


@pytest.mark.parametrize("edit, message", [
    (lambda d: d.update(format_version=2), r"format/format_version: this toolkit reads 'hfa-demo' version 1, the file has format 'hfa-demo', format_version 2"),
    (lambda d: d["world"].update(id="mars/Rover-v0"), r"unknown world id 'mars/Rover-v0'; known: \[.*'hfa/Toy-v0'"),
    (lambda d: d.update(world={"kind": "mars"}), r"world.kind: must be one of \['toy', 'humanoid'\] \(files older than world ids\), got 'mars'"),
    (lambda d: d["world"]["params"].update(tick_s=-1), r"hfa/Toy-v0: world.params.tick_s: .*-1.0 is outside \[0.001, 1.0\]"),
    (lambda d: d["phases"][0]["events"][3].update(state="fly"), r"phases\[0\].events\[3\].state: 'fly' is not a state"),
    (lambda d: d["phases"][0]["events"][3].update(tick=-1), r"phases\[0\].events\[3\].tick: -1 is not a whole number"),
    (lambda d: d["phases"][0]["events"][2].update(tick=10**5), r"phases\[0\].events\[3\].tick: .* is before the previous record's tick"),
    (lambda d: d["phases"][0]["states"].update(left={"atomic": "fly"}), r"phases\[0\].states.left.atomic: unknown atomic behaviour 'fly'"),
    (lambda d: d["phases"][0].update(start=[True]), r"phases\[0\].start: expected a start number or name, or a pose \[x, y, yaw\], got \[True\]"),
    (lambda d: d["phases"][0].pop("seed"), r"phases\[0\]: missing fields \['seed'\]"),
    (lambda d: d["phases"][0]["events"].append({"op": "exec", "tick": 10**7}), r"phases\[0\].events\[\d+\].op: must be one of"),
])
def test_bad_demonstration_files_are_refused_naming_file_field_and_value(servo_demo, tmp_path, edit, message):
    doc = json.loads(json.dumps(servo_demo[0]))
    edit(doc)
    with pytest.raises(DemoError, match=rf"bad.json: {message}"):
        demonstration.load(_write(tmp_path, doc))


def test_not_json_and_not_numbers_json_allows_are_refused(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text('{"format": "hfa-demo", "format_version": NaN}')
    with pytest.raises(DemoError, match="bad.json: not a valid JSON document: NaN is not a number JSON allows"):
        demonstration.load(path)
    path.write_text('{"format": "hfa-demo", "format": "x"}')
    with pytest.raises(DemoError, match="duplicate key 'format'"):
        demonstration.load(path)


def test_hfa_replay_command_prints_one_json_object(servo_demo, tmp_path, capsys):
    from hfa.cli import main

    path = tmp_path / "demo.json"
    demonstration.write(path, servo_demo[0])
    assert main(["replay", str(path), "--library", str(tmp_path / "lib.json"), "--save", "mine", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["examples_match"] is True and out["phases"][0]["name"] == "mine"


def test_hfa_record_demo_with_a_novice_writes_a_demonstration_that_replays(tmp_path, capsys):
    from hfa.cli import main

    out = tmp_path / "novice.json"
    assert main(["record-demo", "ball-servo", "--world", "toy", "--demonstrator", "novice", "--error-rate", "0.3", "--seed", "3",
                 "--out", str(out), "--journal-dir", str(tmp_path), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["simulated_s"] <= 300 and summary["phases"][0]["n_examples"] > 0
    demo = demonstration.load(out)
    assert "novice (reaction 0.6 s, error rate 0.3" in demo["note"]
    assert (tmp_path / "ball_servo.jsonl").exists()
    assert demonstration.replay(demo, library=tmp_path / "lib.json")[0]["examples_match"] is True


def test_journals_of_a_person_s_sessions_become_a_demonstration(tmp_path):
    from teleop import Journal, Session
    from teleop.recording import BALL_SERVO_FEATURES, BALL_SERVO_STATES

    lib = tmp_path / "lib.json"
    s = Session(make_world(TOY), name="servo", states=BALL_SERVO_STATES, features=BALL_SERVO_FEATURES, library=lib, seed=3, start=3,
                world_spec=TOY, observers=[Journal(tmp_path / "a.jsonl")])
    s.direct("forwardR")
    s.step(30)
    s.direct("right")
    s.step(7)
    s.undo()
    s.step(3)
    s.save()
    s.close()
    demo = demonstration.from_journals([tmp_path / "a.jsonl"], note="by hand")
    assert [e["op"] for e in demo["phases"][0]["events"]] == ["direct", "direct", "undo", "save"]
    phases = demonstration.replay(demo, library=tmp_path / "again.json")
    assert phases[0]["examples_match"] and phases[0]["n_examples"] == 2
    assert Library(tmp_path / "again.json").entry("servo") == Library(lib).entry("servo")


def test_the_monolithic_variant_teaches_the_same_task_in_one_automaton(tmp_path):
    demo = record("monolithic-approach-and-stop", world=TOY, library=tmp_path / "rec.json")
    (phase,) = demo["phases"]
    assert set(phase["states"]) == {"left", "right", "forwardL", "forwardR", "stop"}
    assert [f["name"] for f in phase["features"]] == ["ball_x", "ball_visible", "ball_size"]
    flat = Library(tmp_path / "rec.json").load("approach_and_stop_flat")
    world = make_world(TOY)
    world.reset(seed=8, options={"pose": (-1.4, 0.0, -0.35)})
    flat.start(world)
    for _ in range(600):
        flat.pulse(world)
        world.tick()
    assert flat.current == "stop" and 0.15 < world.distance() < 0.40


def test_a_demonstration_with_a_save_under_a_new_name_replays_it(tmp_path):
    from teleop import Journal, Session
    from teleop.recording import BALL_SERVO_FEATURES, BALL_SERVO_STATES

    lib = tmp_path / "lib.json"
    s = Session(make_world(TOY), name="servo", states=BALL_SERVO_STATES, features=BALL_SERVO_FEATURES, library=lib, seed=3,
                start=3, world_spec=TOY, observers=[Journal(tmp_path / "a.jsonl")])
    s.direct("forwardR")
    s.step(30)
    s.save()
    s.direct("right")
    s.step(5)
    s.save("servo_v2")
    s.close()
    demo = demonstration.from_journals([tmp_path / "a.jsonl"])
    phases = demonstration.replay(demo, library=tmp_path / "again.json")
    assert phases[0]["name"] == "servo_v2" and phases[0]["examples_match"]
    assert Library(tmp_path / "again.json").names() == ["servo", "servo_v2"]
    assert Library(tmp_path / "again.json").entry("servo_v2") == Library(lib).entry("servo_v2")
    assert demonstration.replay(demo, library=tmp_path / "again.json")[0]["examples_match"]  # rerun over its own output
    demonstration.replay(demo, library=tmp_path / "mine.json", save_name="mine")  # every save of the phase goes under it
    assert Library(tmp_path / "mine.json").names() == ["mine"]
    with pytest.raises(ValueError, match="save_name: ' done ' is not a valid automaton name"):
        demonstration.replay(demo, library=tmp_path / "x.json", save_name=" done ")
