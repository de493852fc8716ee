"""The panel's parts without a browser: state parsing, the diagram, boxes on images, library upload."""

from __future__ import annotations

import json
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from hfa.demo import ball_servo_automaton
from hfa.errors import LibraryError
from hfa.learners.examples import ExampleSet
from hfa.library import Library
from hfa.toy import ToyWorld
from teleop.errors import SessionError
from teleop.panel import exposure_warning
from teleop.panel_diagram import diagram_svg
from teleop.panel_library import LibraryOps, parse_states
from teleop.panel_views import draw_box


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


def test_draw_box_scales_native_pixels_and_stays_inside_the_image():
    image = np.zeros((120, 160, 3), np.uint8)
    out = draw_box(image, (40, 40, 120, 100), scale=0.25)  # native 640x480 -> 160x120
    assert (out[10, 10:30] == (255, 0, 255)).all() and (out[24, 10:30] == (255, 0, 255)).all()
    assert (out[15, 15] == 0).all() and (image == 0).all()
    clipped = draw_box(image, (600, 400, 700, 500), scale=0.25)
    assert clipped.shape == image.shape and clipped.any()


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


def test_panel_warns_when_listening_beyond_loopback():
    assert "no authentication" in exposure_warning("0.0.0.0", 8080)
    assert "192.168.1.5:9000" in exposure_warning("192.168.1.5", 9000)
    assert exposure_warning("127.0.0.1", 8080) is None and exposure_warning("localhost", 8080) is None
