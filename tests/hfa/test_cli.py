"""The ``hfa`` command: ``hfa library ls|show|validate|migrate`` and ``hfa bench core --json``."""

import json
import subprocess
import sys
from importlib.metadata import EntryPoint

import pytest

import hfa.cli
from hfa import START, Automaton, FeatureUse, State, TransitionLearner, boolean, trivial
from hfa.behaviors import TurnLeft, WalkForward, action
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
    assert out == ["left2: no world named; 1 states [turn_left=turn_left]; 6 examples; features []",
                   "walk2: no world named; 1 states [walk_forward=walk_forward]; 6 examples; features []"]
    assert main(["library", "ls", str(lib.path), "--json"]) == 0
    listed = json.loads(capsys.readouterr().out)
    assert listed["path"] == str(lib.path) and [a["name"] for a in listed["automata"]] == ["left2", "walk2"]


def test_show_summarises_one_automaton(lib, capsys):
    assert main(["library", "show", str(lib.path), "walk2", "--json"]) == 0
    out = capsys.readouterr().out
    shown = json.loads(out)
    assert out.count("\n") == 1 and shown["name"] == "walk2" and shown["world"] is None and shown["parameters"] == []
    assert shown["states"] == {"walk_forward": {"behavior": {"atomic": "walk_forward"}, "bindings": {}}}
    assert shown["n_examples"] == 6 and {START, "walk_forward"} <= set(shown["trees"])
    assert main(["library", "show", str(lib.path), "walk2"]) == 0
    text = capsys.readouterr().out
    assert "  world:      no world named" in text and "walk_forward  atomic walk_forward" in text and "examples:   6" in text
    assert main(["library", "show", str(lib.path), "nope"]) == 1
    assert "no automaton named 'nope'" in capsys.readouterr().err
    with pytest.raises(SystemExit, match="NAME"):
        main(["library", "show", str(lib.path)])


def test_show_and_ls_give_the_world_the_parameters_and_the_bindings(tmp_path, capsys):
    """go_to(target) taught in DoorKey, used with three bindings by doorkey: what the panel's user and the shell see."""
    go = Automaton("go_to", {"ahead": action("forward")(), "turn": action("left")()}, [FeatureUse(boolean("facing", parameters=("target",)), {"target": "$target"})],
                   parameters=("target",))
    top = Automaton("doorkey", {"go_key": State(go, {"target": "key"}), "pickup": action("pickup")(), "go_goal": State(go, {"target": "goal"})},
                    [boolean("door_open")])
    go.world = top.world = {"id": "hfa/DoorKey-v0", "params": {}}
    go.examples.record(START, "ahead", {"facing(target=$target)": True, "done": False, "failed": False}, time_s=0.0)
    for step, (state, nxt) in enumerate([(START, "go_key"), ("go_key", "pickup"), ("pickup", "go_goal")]):
        top.examples.record(state, nxt, {"door_open": bool(step), "done": False, "failed": False}, time_s=step)
    path = tmp_path / "lib.json"
    Library(path).save(top)
    assert main(["library", "show", str(path), "doorkey", "--json"]) == 0
    shown = json.loads(capsys.readouterr().out)
    assert shown["world"] == {"id": "hfa/DoorKey-v0", "params": {}}
    assert shown["states"]["go_key"] == {"behavior": {"automaton": "go_to"}, "bindings": {"target": "key"}}
    assert shown["states"]["go_goal"]["bindings"] == {"target": "goal"} and shown["states"]["pickup"]["behavior"] == {"atomic": "pickup"}
    assert main(["library", "show", str(path), "go_to"]) == 0
    text = capsys.readouterr().out
    assert "parameters: target" in text and "world:      hfa/DoorKey-v0" in text and "facing(target=$target):categorical" in text
    assert main(["library", "ls", str(path)]) == 0
    assert capsys.readouterr().out.splitlines() == [
        "doorkey: hfa/DoorKey-v0; 3 states [go_key=go_to(target=key), pickup=pickup, go_goal=go_to(target=goal)]; 6 examples; features [door_open]",
        "go_to(target): hfa/DoorKey-v0; 1 states [ahead=forward]; 2 examples; features [facing(target=$target)]"]


def test_show_lists_contradictions_and_the_pruning_cross_validation_chose(tmp_path, capsys):
    auto = Automaton("servo", {"walk": WalkForward(), "left": TurnLeft()}, [boolean("seen")], learner=TransitionLearner(ccp_alpha="cv"))
    for i, nxt in enumerate(["walk", "left", "walk"]):  # from start, not seen: walk, left (the slip), walk
        auto.examples.record(START, nxt, {"seen": False, "done": False, "failed": False}, time_s=float(i))
    path = tmp_path / "lib.json"
    Library(path).save(auto.fit())
    assert main(["library", "show", str(path), "servo"]) == 0
    text = capsys.readouterr().out
    assert "start 1 nodes (unpruned: too few examples or one label to cross-validate)" in text
    assert ("  contradictions: 1 (same features, different next states: the outvoted label is the likely slip)\n"
            "    in start with seen=False: walk x2 (directive 1 at 0.0 s, directive 3 at 2.0 s); left x1 (directive 2 at 1.0 s)\n") in text
    assert main(["library", "show", str(path), "servo", "--json"]) == 0
    shown = json.loads(capsys.readouterr().out)
    assert shown["pruning"]["start"] == {"ccp_alpha": 0.0, "accuracy": None}
    assert [list(c["labels"]) for c in shown["contradictions"]] == [["walk", "left"]]


def test_a_minimal_hand_written_file_is_listed_and_shown(tmp_path, capsys):
    path = tmp_path / "hand.json"
    path.write_text(json.dumps({"format_version": 2, "automata": {"w": {"world": None, "states": {"go": {"behavior": {"atomic": "walk_forward"}, "bindings": {}}}}}}))
    assert main(["library", "ls", str(path)]) == 0
    assert capsys.readouterr().out == "w: no world named; 1 states [go=walk_forward]; 0 examples; features []\n"
    assert main(["library", "show", str(path), "w", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["n_examples"] == 0


VERSION_1 = {"format_version": 1, "automata": {"w": {"states": {"go": {"behavior": {"atomic": "walk_forward"}}}}}}


def test_a_version_1_file_is_read_with_a_one_line_notice_and_migrated_on_request(tmp_path, capsys):
    path = tmp_path / "old.json"
    path.write_text(json.dumps(VERSION_1))
    before = path.read_bytes()
    assert main(["library", "ls", str(path)]) == 0
    out, err = capsys.readouterr()
    assert out.startswith("w: no world named")
    assert err == (f"hfa library: notice: {path}: library format version 1, read as version 2 (its entries name no world); "
                   "the file becomes version 2 at its next save, or now with `hfa library migrate`\n")
    assert path.read_bytes() == before  # reading never writes
    assert main(["library", "migrate", str(path), "--world", "hfa/Toy-v0", "--param", "drift_deg_s=3"]) == 0
    out, err = capsys.readouterr()
    assert out == f'{path}: version 1 -> 2, 1 automata, 1 now name hfa/Toy-v0 {{"drift_deg_s": 3.0}}\n' and err == ""
    doc = json.loads(path.read_text())
    assert doc["format_version"] == 2 and doc["automata"]["w"]["world"] == {"id": "hfa/Toy-v0", "params": {"drift_deg_s": 3.0}}
    assert main(["library", "show", str(path), "w"]) == 0
    assert capsys.readouterr().err == ""  # no notice any more


@pytest.mark.parametrize("args, reason", [
    (["--world", "hfa/Nope-v0"], "unknown world id 'hfa/Nope-v0'; known: ["),
    (["--world", "hfa/Toy-v0", "--param", "drift_deg_s=999"], "drift_deg_s"),
    (["--world", "hfa/Toy-v0", "--param", "drift_deg_s"], "--param: expected KEY=VALUE"),
])
def test_migrate_refuses_a_bad_world_and_leaves_the_file(tmp_path, capsys, args, reason):
    path = tmp_path / "old.json"
    path.write_text(json.dumps(VERSION_1))
    before = path.read_bytes()
    assert main(["library", "migrate", str(path), *args]) == 1
    assert reason in capsys.readouterr().err and path.read_bytes() == before


@pytest.mark.parametrize("text, reason", [
    ("{", "not a valid JSON document"),
    ('{"format_version": 9, "automata": {}}', "format_version: this toolkit reads versions 1, 2, the file says 9 (a newer toolkit wrote it"),
    ('{"format_version": 2, "automata": {"a": {"world": null, "states": {"s": {"behavior": {"automaton": "a"}, "bindings": {}}}}}}', "recursion refused, cycle a -> a"),
])
def test_validate_a_bad_file_exits_non_zero_with_the_message(tmp_path, capsys, text, reason):
    path = tmp_path / "bad.json"
    path.write_text(text)
    assert main(["library", "validate", str(path)]) == 1
    out, err = capsys.readouterr()
    assert out == "" and err.startswith(f"hfa library: {path}: ") and reason in err and err.count("\n") == 1


def test_the_hfa_command_reports_a_bad_file_without_a_traceback(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text('{"format_version": 2, "automata": {"a": {"world": null, "states": {"s": {"behavior": {"automaton": "a"}, "bindings": {}}}}}}')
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
    for key in ("fit_ms", "fit_ms_cv", "tick_us_3level", "sklearn_predict_us"):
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
    path.write_text('{"format_version": 2, "automata": {"\\ud800": {"world": null, "states": {"w": {"behavior": {"atomic": "walk_forward"}, "bindings": {}}}}}}')
    assert main(["library", "ls", str(path)]) == 0
    out = capsys.readouterr().out
    out.encode("utf-8")  # printable on a UTF-8 terminal
    assert out.startswith("\\ud800: no world named; 1 states")


@pytest.mark.parametrize("name", ["n" * 300, ""])
def test_an_unusable_library_path_is_one_line_not_a_traceback(capsys, name):
    assert main(["library", "validate", name]) == 1
    err = capsys.readouterr().err
    assert err.startswith("hfa library: ") and err.count("\n") == 1
