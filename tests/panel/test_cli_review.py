"""The command-line items of the panel review (issue 13): plain messages, no banner, no None."""

from __future__ import annotations

import json
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _hfa(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "hfa.cli", *args], cwd=cwd, capture_output=True, text=True, timeout=120)


def test_eval_of_a_missing_library_file_says_the_file_does_not_exist(tmp_path):
    run = _hfa("eval", "ball_servo", "--library", "nosuch.json", "--world", "toy", cwd=tmp_path)
    assert run.returncode != 0
    assert run.stderr.strip().splitlines()[-1] == "hfa eval: nosuch.json: no such library file"


def test_commands_print_no_pybullet_banner(tmp_path):
    run = _hfa("library", "ls", "nosuch.json", cwd=tmp_path)
    assert "pybullet build time" not in run.stderr + run.stdout
    assert run.stderr.strip() == "hfa library: nosuch.json: no such file"


def test_a_missing_format_version_is_named_not_shown_as_none(tmp_path):
    (tmp_path / "lib.json").write_text(json.dumps({"automata": {}}))
    run = _hfa("library", "validate", "lib.json", cwd=tmp_path)
    assert "None" not in run.stderr and "the file has no format_version" in run.stderr


def test_the_readme_shows_library_show_with_its_name_argument():
    readme = (ROOT / "README.md").read_text()
    assert "hfa library show PATH NAME" in readme and "show\\|validate PATH`" not in readme


def test_panel_refuses_an_unknown_world_id_listing_the_known_ones(tmp_path):
    run = _hfa("panel", "--world", "nope/X-v0", "--library", "lib.json", cwd=tmp_path)
    assert run.returncode == 2 and not (tmp_path / "lib.json").exists()
    assert run.stderr.startswith("hfa panel: unknown world id 'nope/X-v0'; known: [") and "'hfa/DoorKey-v0'" in run.stderr


def _saved_servo(tmp_path: Path) -> dict:
    """A library with the automaton ``my_servo`` (states left and forwardL used, right not: four examples); its entry."""
    from hfa.library import Library
    from hfa.toy import ToyWorld
    from teleop.session import Session

    with Session(ToyWorld(), name="my_servo", states={"left": "turn_left", "forwardL": "walk_forward", "right": "turn_right"},
                 features=["ball_x", "ball_visible"], library=tmp_path / "lib.json", start=1) as session:
        session.direct("left")
        session.step(3)
        session.direct("forwardL")
        session.step(3)
        session.save()
    return Library(tmp_path / "lib.json").entry("my_servo")


def test_panel_load_of_a_missing_name_or_file_is_refused_naming_the_file_and_its_automata(tmp_path):
    _saved_servo(tmp_path)
    run = _hfa("panel", "--world", "toy", "--library", "lib.json", "--load", "nope", cwd=tmp_path)
    assert run.returncode == 2
    assert run.stderr.strip().splitlines()[-1] == f"hfa panel: --load nope: {tmp_path / 'lib.json'}: no automaton named 'nope'; it has ['my_servo']"
    run = _hfa("panel", "--world", "toy", "--library", "other.json", "--load", "my_servo", cwd=tmp_path)
    assert run.returncode == 2 and run.stderr.strip().endswith(f"{tmp_path / 'other.json'}: no such library file")
    assert not list(tmp_path.glob("*.journal.jsonl"))  # nothing was served


def test_panel_load_starts_the_session_from_the_saved_automatons_states_and_examples(tmp_path):
    entry = _saved_servo(tmp_path)
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    journal = tmp_path / "j.jsonl"
    log = open(tmp_path / "panel.log", "w")
    proc = subprocess.Popen([sys.executable, "-m", "hfa.cli", "panel", "--world", "toy", "--port", str(port), "--library", "lib.json",
                             "--journal", str(journal), "--load", "my_servo"], cwd=tmp_path, stdout=log, stderr=subprocess.STDOUT)
    try:
        deadline, begin = time.monotonic() + 120, None
        while time.monotonic() < deadline and proc.poll() is None:
            first = journal.read_text().splitlines()[:1] if journal.exists() else []
            begin = json.loads(first[0]) if first else None
            if begin is not None and begin["name"] == "my_servo":
                break
            time.sleep(0.2)
        assert proc.poll() is None, (tmp_path / "panel.log").read_text()
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=30)
        log.close()
    assert begin is not None and begin["name"] == "my_servo", (tmp_path / "panel.log").read_text()
    assert begin["states"] == {s: v["behavior"] for s, v in entry["states"].items()}  # the saved states, not a fresh automaton's
    assert sorted(begin["states"]) == ["forwardL", "left"] and len(begin["examples"]) == len(entry["examples"]) == 4
    assert (tmp_path / "j.1.jsonl").exists()  # the fresh session the panel opens first is kept aside
