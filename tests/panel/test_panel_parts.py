"""The panel's parts without a browser: state parsing, the diagram, boxes on images, library upload."""

from __future__ import annotations

import json
import socket
import threading
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import viser

from hfa.demo import ball_servo_automaton
from hfa.errors import LibraryError
from hfa.learners import TransitionLearner
from hfa.learners.examples import ExampleSet
from hfa.library import Library
from hfa.toy import ToyWorld
from teleop.errors import SessionError
from teleop.panel import Panel
from teleop.panel_diagram import diagram_svg, tree_markdown
from teleop.panel_library import LibraryOps, add_state, parse_states


def test_parse_states_reads_atomic_and_library_behaviours():
    states = parse_states(" left=turn_left, sub = automaton:ball_servo ,")
    assert states == {"left": {"atomic": "turn_left"}, "sub": {"automaton": "ball_servo"}}


@pytest.mark.parametrize("text, words", [("left", "not name=behaviour"), ("a=turn_left, a=stop", "named twice"), ("=stop", "not name=behaviour")])
def test_parse_states_refuses_malformed_text(text, words):
    with pytest.raises(SessionError, match=words):
        parse_states(text)


def test_diagram_marks_active_state_counts_examples_and_shows_leaf_probabilities():
    examples = ExampleSet()
    examples.record("start", "left", {"x": 1}, time_s=0.0)
    examples.record("left", "forwardR", {"x": 2}, time_s=1.0)
    svg = diagram_svg(("start", "left", "forwardR", "done", "failed"), "left", examples, {"left": 0.75, "forwardR": 0.25}, "testing")
    assert 'data-active="left"' in svg and 'data-mode="testing"' in svg
    assert svg.count('class="hfa-state"') == 5
    assert '<g class="hfa-state" data-state="left">' in svg and "2 ex" in svg  # (left->left default, left->forwardR)
    assert "0.75" in svg and "0.25" in svg
    assert "no classifiers yet" in diagram_svg(("start", "a"), "start", [], {}, "training")


def _ops(path: Path) -> LibraryOps:
    controls = SimpleNamespace(library_md=SimpleNamespace(content=""), entries=SimpleNamespace(options=[]),
                               behaviour=SimpleNamespace(options=[]))
    return LibraryOps(path, controls, ToyWorld())


def test_upload_merges_a_valid_library_and_refuses_a_bad_one_unchanged(tmp_path):
    auto = ball_servo_automaton()
    auto.examples.record("start", "left", {"ball_x": 100.0, "ball_visible": True, "done": False, "failed": False}, time_s=0.0)
    other = tmp_path / "other.json"
    Library(other).save(auto.fit())
    target = tmp_path / "library.json"
    ops = _ops(target)
    ops.upload("other.json", other.read_bytes())
    assert Library(target).names() == ["ball_servo"]
    assert ops.controls.entries.options == ["ball_servo"]
    assert "automaton:ball_servo" in ops.controls.behaviour.options
    before = target.read_bytes()
    with pytest.raises(LibraryError, match=r"bad.json: format_version"):
        ops.upload("bad.json", json.dumps({"format_version": 99, "automata": {}}).encode())
    assert "Upload refused" in ops.controls.library_md.content
    with pytest.raises(LibraryError, match="not UTF-8"):
        ops.upload("bin.json", b"\xff\xfe")
    assert target.read_bytes() == before


def test_add_state_names_a_library_automaton_state_after_it_and_numbers_repeats():
    text, name = add_state("", "", "automaton:ball_servo")
    assert (text, name) == ("ball_servo=automaton:ball_servo", "ball_servo")
    text, name = add_state(text, "", "automaton:ball_servo")
    assert name == "ball_servo2" and parse_states(text) == {"ball_servo": {"automaton": "ball_servo"},
                                                             "ball_servo2": {"automaton": "ball_servo"}}
    with pytest.raises(SessionError, match="named twice"):
        add_state(text, "ball_servo", "stop")


def test_tree_markdown_gives_thresholds_leaf_probabilities_and_the_examples_of_each_leaf():
    auto = ball_servo_automaton()
    assert "no tree yet" in tree_markdown(auto, "start")
    for x, state in ((100.0, "left"), (500.0, "right")):
        auto.examples.record("start", state, {"ball_x": x, "ball_visible": True, "done": False, "failed": False}, time_s=x / 100)
    text = tree_markdown(auto.fit(), "start")
    assert "if ball_x ≤ 300:" in text and "→ **left 1.00** (1 examples: t=1.0)" in text and "→ **right 1.00**" in text
    assert "no examples start here" in tree_markdown(auto, "forwardL")


def test_tree_markdown_flags_contradicting_examples_and_the_pruning_cross_validation_chose():
    auto = ball_servo_automaton()
    auto.learner = TransitionLearner(ccp_alpha="cv")
    unseen = {"ball_x": -1.0, "ball_visible": False, "done": False, "failed": False}
    for i, state in enumerate(("left", "right", "left")):  # the ball out of view: left, right (the slip), left
        auto.examples.record("start", state, unseen, time_s=float(i))
    text = tree_markdown(auto.fit(), "start")
    assert "3 examples, unpruned: too few examples or one label to cross-validate" in text
    assert ("**Contradictions (1)**, the same features with different next states (the outvoted is the likely slip): "
            "in start with ball_x=-1, ball_visible=False: left x2 (directive 1 at 0.0 s, directive 3 at 2.0 s); right x1") in text
    auto.examples.examples = auto.examples.examples[:2]
    assert "Contradictions" not in tree_markdown(auto.fit(), "start")


def _run_until(panel, done, timeout_s: float = 30.0) -> None:
    """Run the panel's control loop in this thread until ``done()`` holds (or time runs out)."""
    stop = threading.Event()

    def watch() -> None:
        deadline = time.monotonic() + timeout_s
        while not done() and time.monotonic() < deadline:
            time.sleep(0.05)
        stop.set()

    watcher = threading.Thread(target=watch)
    watcher.start()
    panel.run(stop)
    watcher.join()
    assert done(), "the panel did not get there in time"


def test_panel_loop_saves_loads_to_test_blames_and_deletes_through_the_queue(tmp_path):
    server = viser.ViserServer(host="127.0.0.1", port=_free_port(), verbose=False)
    try:
        panel = Panel(server, ToyWorld(), {"id": "hfa/Toy-v0", "params": {}}, library=tmp_path / "lib.json", journal=tmp_path / "j.jsonl")
        cmd = panel.commands
        c = panel.controls
        panel.enqueue("direct", state="left")
        panel.enqueue("direct", state="nonsense")
        _run_until(panel, lambda: "direct refused" in c.drive_note.content)
        assert cmd.session.state == "left" and len(cmd.session.automaton.examples) == 2
        panel.enqueue("save")
        _run_until(panel, lambda: "saved" in c.save_note.content)
        panel.enqueue("save", name="ball_servo_2")
        _run_until(panel, lambda: "saved **ball_servo_2**" in c.save_note.content)
        assert Library(tmp_path / "lib.json").names() == ["ball_servo", "ball_servo_2"]
        assert panel.controls.save.label == "Save 'ball_servo_2' to the library" and panel.controls.save_name.value == "ball_servo_2"
        panel.enqueue("load", name="ball_servo", purpose="test")
        _run_until(panel, lambda: cmd.session.mode == "testing" and cmd.session.snapshot()["last_transition"] is not None)
        assert (tmp_path / "j.1.jsonl").exists() and (tmp_path / "j.jsonl").exists()  # the first journal is kept aside
        panel.enqueue("wrong")
        _run_until(panel, lambda: cmd.paused)
        assert panel.controls.blame_md.visible and "Wrong: start → left" in panel.controls.blame_md.content
        panel.enqueue("delete", name="ball_servo")
        _run_until(panel, lambda: Library(tmp_path / "lib.json").names() == ["ball_servo_2"])
    finally:
        server.stop()


def test_the_loop_survives_an_error_in_a_tick_logs_it_and_shows_it(tmp_path, capsys):
    server = viser.ViserServer(host="127.0.0.1", port=_free_port(), verbose=False)
    try:
        panel = Panel(server, ToyWorld(), {"id": "hfa/Toy-v0", "params": {}}, library=tmp_path / "lib.json", journal=tmp_path / "j.jsonl")
        session = panel.commands.session
        session.step = lambda n=1: 1 / 0  # a bug in a tick, as speed 0 was
        _run_until(panel, lambda: panel.commands.paused)
        assert "ZeroDivisionError" in panel.controls.sim_note.content and "ZeroDivisionError" in capsys.readouterr().err
        del session.step
        for factor in (0, -1, 1e308, float("nan"), "abc", None, ""):
            panel.enqueue("speed", factor=factor)
        panel.enqueue("pause")
        _run_until(panel, lambda: session.tick > 3)
        assert panel.commands.speed == 4.0
    finally:
        server.stop()


def test_a_clamped_speed_is_corrected_in_its_box_only_once_typing_stops(tmp_path):
    from teleop.panel_commands import SETTLE_S

    server = viser.ViserServer(host="127.0.0.1", port=_free_port(), verbose=False)
    try:
        panel = Panel(server, ToyWorld(), {"id": "hfa/Toy-v0", "params": {}}, library=tmp_path / "lib.json", journal=tmp_path / "j.jsonl")
        box = panel.controls.speed
        panel.enqueue("speed", factor=0)  # the "0" of "0.5", typed key by key
        _run_until(panel, lambda: panel.commands.speed == 0.25)
        assert box.value == 1.0  # not overwritten while the person may still be typing
        panel.enqueue("speed", factor=0.5)  # the value typed to its end
        t0 = time.monotonic()
        _run_until(panel, lambda: time.monotonic() - t0 > SETTLE_S + 0.3)
        assert panel.commands.speed == 0.5 and box.value == 1.0
        panel.enqueue("speed", factor=9)  # a value that stays out of range is corrected in the box
        _run_until(panel, lambda: box.value == 4.0)
        assert panel.commands.speed == 4.0
    finally:
        server.stop()


def test_the_panel_plays_a_recorded_demonstration_to_the_same_examples(tmp_path):
    from teleop import demonstration
    from teleop.events import examples_digest
    from teleop.session import Session

    spec = {"id": "hfa/Toy-v0", "params": {}}
    with Session(ToyWorld(), name="ball_servo", states={"left": "turn_left", "forwardL": "walk_forward"},
                 features=["ball_x", "ball_visible"], start=1, world_spec=spec) as recorded:
        recorded.step(5)
        recorded.direct("left")
        recorded.step(8)
        recorded.direct("forwardL")
        recorded.step(3)
        demo = demonstration.build(spec, [recorded])
    demonstration.write(tmp_path / "demo.json", demo)
    server = viser.ViserServer(host="127.0.0.1", port=_free_port(), verbose=False)
    try:
        panel = Panel(server, ToyWorld(), spec, library=tmp_path / "lib.json", journal=tmp_path / "j.jsonl")
        panel.enqueue("speed", factor=4)
        panel.enqueue("watch", path=str(tmp_path / "demo.json"))
        _run_until(panel, lambda: "played to its end" in panel.controls.sim_note.content)
        session = panel.commands.session
        assert examples_digest(session.automaton.examples.to_list()) == demo["phases"][0]["examples_sha256"]
        assert session.tick == demo["phases"][0]["end_tick"] and not (tmp_path / "lib.json").exists()
        panel.enqueue("watch", path=str(tmp_path / "demo.json"))
        panel.enqueue("direct", state="left")
        _run_until(panel, lambda: "a demonstration is playing" in panel.controls.drive_note.content)
    finally:
        server.stop()


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_view_that_fails_to_refresh_shows_the_error_and_the_episode_runs_on(tmp_path, capsys):
    """Problem 2's cause: viser 1.1 raised (``RuntimeError: deque mutated during iteration``) from a camera move
    made off its event loop, and the loop paused the clock for it, so the episode never reached the ball."""
    server = viser.ViserServer(host="127.0.0.1", port=_free_port(), verbose=False)
    try:
        panel = Panel(server, ToyWorld(), {"id": "hfa/Toy-v0", "params": {}}, library=tmp_path / "lib.json", journal=tmp_path / "j.jsonl")
        session = panel.commands.session

        def fails() -> None:
            raise RuntimeError("deque mutated during iteration")

        panel.scene.update = fails
        _run_until(panel, lambda: session.tick > 20)
        assert not panel.commands.paused and "a view failed to refresh (the clock runs on)" in panel.controls.sim_note.content
        assert "deque mutated" in capsys.readouterr().err
    finally:
        server.stop()
