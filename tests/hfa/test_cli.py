"""The ``hfa`` command: ``hfa library ls|show|validate`` and ``hfa bench core --json``."""

import json
import subprocess
import sys
from importlib.metadata import EntryPoint

import pytest

import hfa.cli
from hfa import START, trivial
from hfa.behaviors import TurnLeft, WalkForward
from hfa.cli import main
from hfa.library import Library

HFA = [sys.executable, "-m", "hfa.cli"]


@pytest.fixture
def lib(tmp_path):
    library = Library(tmp_path / "lib.json")
    library.save(trivial(WalkForward(), "walk2"))
    library.save(trivial(TurnLeft(), "left2"))
    return library


def test_validate_a_good_file_exits_zero(lib, capsys):
    assert main(["library", "validate", str(lib.path)]) == 0
    assert capsys.readouterr().out == f"{lib.path}: valid, 2 automata\n"


def test_ls_lists_every_automaton(lib, capsys):
    assert main(["library", "ls", str(lib.path)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out == ["left2: 1 states, 6 examples, features []", "walk2: 1 states, 6 examples, features []"]


def test_show_summarises_one_automaton(lib, capsys):
    assert main(["library", "show", str(lib.path), "walk2"]) == 0
    shown = json.loads(capsys.readouterr().out)
    assert shown["states"] == {"walk_forward": {"behavior": {"atomic": "walk_forward"}, "bindings": {}}}
    assert shown["n_examples"] == 6 and {START, "walk_forward"} <= set(shown["trees"])
    assert main(["library", "show", str(lib.path), "nope"]) == 1
    assert "no automaton named 'nope'" in capsys.readouterr().err
    with pytest.raises(SystemExit, match="NAME"):
        main(["library", "show", str(lib.path)])


def test_a_minimal_hand_written_file_is_listed_and_shown(tmp_path, capsys):
    path = tmp_path / "hand.json"
    path.write_text(json.dumps({"format_version": 1, "automata": {"w": {"states": {"go": {"behavior": {"atomic": "walk_forward"}}}}}}))
    assert main(["library", "ls", str(path)]) == 0
    assert capsys.readouterr().out == "w: 1 states, 0 examples, features []\n"
    assert main(["library", "show", str(path), "w"]) == 0
    assert json.loads(capsys.readouterr().out)["n_examples"] == 0


@pytest.mark.parametrize("text, reason", [
    ("{", "not a valid JSON document"),
    ('{"format_version": 9, "automata": {}}', "format_version"),
    ('{"format_version": 1, "automata": {"a": {"states": {"s": {"behavior": {"automaton": "a"}}}}}}', "recursion refused, cycle a -> a"),
])
def test_validate_a_bad_file_exits_non_zero_with_the_message(tmp_path, capsys, text, reason):
    path = tmp_path / "bad.json"
    path.write_text(text)
    assert main(["library", "validate", str(path)]) == 1
    out, err = capsys.readouterr()
    assert out == "" and err.startswith(f"hfa library: {path}: ") and reason in err and err.count("\n") == 1


def test_the_hfa_command_reports_a_bad_file_without_a_traceback(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text('{"format_version": 1, "automata": {"a": {"states": {"s": {"behavior": {"automaton": "a"}}}}}}')
    proc = subprocess.run([*HFA, "library", "validate", str(path)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 1 and proc.stdout == ""
    last = proc.stderr.splitlines()[-1]  # plugins may print banners (pybullet's) before it
    assert last == f"hfa library: {path}: automata.a: recursion refused, cycle a -> a"
    assert "Traceback" not in proc.stderr


def test_validate_a_missing_file_fails(tmp_path, capsys):
    assert main(["library", "validate", str(tmp_path / "missing.json")]) == 1
    assert "missing.json: no such file" in capsys.readouterr().err


def test_bench_core_prints_one_json_object():
    proc = subprocess.run([*HFA, "bench", "core", "--json", "--repeats", "1"], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    figures = json.loads(proc.stdout)
    assert isinstance(figures, dict) and proc.stdout.count("\n") == 1
    for key in ("fit_ms", "tick_us_3level", "sklearn_predict_us"):
        assert isinstance(figures[key], (int, float)) and figures[key] > 0, key


def test_bench_of_an_unknown_name_is_refused(capsys):
    assert main(["bench", "nope"]) == 2
    assert "unknown benchmark 'nope'" in capsys.readouterr().err


def test_a_broken_command_plugin_is_skipped_with_a_warning(lib, monkeypatch, capsys):
    installed = hfa.cli.entry_points
    broken = EntryPoint(name="broken", value="no_such_package.cli:add_parser", group="hfa.commands")

    def with_broken(*, group):
        return [*installed(group=group), broken] if group == "hfa.commands" else installed(group=group)

    monkeypatch.setattr(hfa.cli, "entry_points", with_broken)
    assert main(["library", "validate", str(lib.path)]) == 0
    out, err = capsys.readouterr()
    assert "valid, 2 automata" in out
    assert "skipping command 'broken' (no_such_package.cli:add_parser): ModuleNotFoundError" in err


def test_ls_shows_a_lone_surrogate_name_escaped(tmp_path, capsys):
    path = tmp_path / "lib.json"
    path.write_text('{"format_version": 1, "automata": {"\\ud800": {"states": {"w": {"behavior": {"atomic": "walk_forward"}}}}}}')
    assert main(["library", "ls", str(path)]) == 0
    out = capsys.readouterr().out
    out.encode("utf-8")  # printable on a UTF-8 terminal
    assert out.startswith("\\ud800: 1 states")


@pytest.mark.parametrize("name", ["n" * 300, ""])
def test_an_unusable_library_path_is_one_line_not_a_traceback(capsys, name):
    assert main(["library", "validate", name]) == 1
    err = capsys.readouterr().err
    assert err.startswith("hfa library: ") and err.count("\n") == 1
