"""The command-line items of the panel review (issue 13): plain messages, no banner, no None."""

from __future__ import annotations

import json
import subprocess
import sys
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
