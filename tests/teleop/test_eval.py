"""``hfa eval``: the JSON it prints, the files it writes, and bad input."""

import csv
import json

import pytest

from teleop.recording import record
from teleop import demonstration
from teleop.worlds import parse_starts


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    lib = tmp_path_factory.mktemp("eval") / "library.json"
    record("ball-servo", world={"kind": "toy", "params": {}}, library=lib)
    return lib


def test_eval_json_has_success_rate_median_time_and_per_start(trained, tmp_path, capsys):
    from hfa.cli import main

    out = tmp_path / "out"
    code = main(["eval", "ball_servo", "--library", str(trained), "--world", "toy", "--starts", "1,2,3", "--trials", "3",
                 "--time-limit", "60", "--seed", "4", "--jobs", "1", "--out", str(out), "--json"])
    assert code == 0
    figures = json.loads(capsys.readouterr().out)
    assert set(figures) >= {"success_rate", "median_time_s", "per_start", "wall_time_s", "files"}
    assert list(figures["per_start"]) == ["1", "2", "3"]
    for stats in figures["per_start"].values():
        assert set(stats) >= {"n_trials", "n_success", "n_reached", "success_rate", "median_time_s", "n_fell", "median_final_distance_m"}
        assert stats["n_trials"] == 3
    assert 0 <= figures["success_rate"] <= 1 and (figures["median_time_s"] is None or 0 < figures["median_time_s"] <= 60)
    rows = list(csv.DictReader(open(out / "trials.csv")))
    assert len(rows) == 9 and set(rows[0]) == {"start", "trial", "seed", "success", "time_s", "reached", "fell", "final_distance_m"}
    assert [r["seed"] for r in rows[:3]] == ["4", "5", "6"]
    assert json.loads((out / "trials.json").read_text())["trials"][0]["start"] == "1"
    assert (out / "time_to_reach.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_eval_takes_the_world_from_a_demonstration_and_poses_as_numbers(trained, tmp_path, capsys):
    from hfa.cli import main

    demo = tmp_path / "demo.json"
    demonstration.write(demo, record("ball-servo", world={"kind": "toy", "params": {"tick_s": 0.2}}, library=tmp_path / "l.json"))
    assert main(["eval", "ball_servo", "--library", str(trained), "--demo", str(demo), "--starts=-1.4,0,-0.35;", "--trials", "1",
                 "--jobs", "1", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out)
    assert figures["world"] == {"id": "hfa/Toy-v0", "params": {"tick_s": 0.2}}
    assert list(figures["per_start"]) == ["-1.4,0,-0.35"]


def test_eval_without_a_world_runs_in_the_one_the_library_entry_names(trained, capsys):
    from hfa.cli import main
    from hfa.library import Library

    assert Library(trained).entry("ball_servo")["world"] == {"id": "hfa/Toy-v0", "params": {}}
    assert main(["eval", "ball_servo", "--library", str(trained), "--starts", "1", "--trials", "1", "--jobs", "1", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["world"] == {"id": "hfa/Toy-v0", "params": {}}


def test_bad_starts_and_names_fail_with_one_line(trained, capsys):
    from hfa.cli import main

    assert main(["eval", "ball_servo", "--library", str(trained), "--world", "toy", "--starts", "4"]) == 1
    assert "pose number must be one of [1, 2, 3], got 4" in capsys.readouterr().err
    assert main(["eval", "nothing", "--library", str(trained), "--world", "toy"]) == 1
    assert "no automaton named 'nothing'" in capsys.readouterr().err
    assert main(["eval", "ball_servo", "--library", str(trained), "--world", "toy", "--param", "servo_noise=true"]) == 1
    assert "hfa/Toy-v0: world.params.servo_noise: not a parameter of this world; known: [" in capsys.readouterr().err
    assert main(["eval", "ball_servo", "--library", str(trained), "--world", "toy", "--param", "tick_s"]) == 1
    assert "--param: expected KEY=VALUE, got 'tick_s'" in capsys.readouterr().err
    assert parse_starts("1,3") == [1, 3]
    assert parse_starts("0.5,1,0;1,1,0") == [[0.5, 1.0, 0.0], [1.0, 1.0, 0.0]]


def test_the_stop_goal_counts_standing_still_short_of_the_ball(tmp_path, capsys):
    from hfa.cli import main

    lib = tmp_path / "library.json"
    record("approach-and-stop", world={"kind": "toy", "params": {}}, library=lib)
    args = ["eval", "approach_and_stop", "--library", str(lib), "--world", "toy", "--trials", "1", "--jobs", "1", "--json"]
    assert main(args + ["--goal", "stop"]) == 0
    stop = json.loads(capsys.readouterr().out)
    assert stop["goal"] == "stop" and stop["success_rate"] == 1.0
    assert all(0.15 < s["median_final_distance_m"] < 0.40 and s["median_time_s"] < 60 for s in stop["per_start"].values())
    assert main(args + ["--goal", "stop", "--stop-band", "0.30,0.40"]) == 0
    assert json.loads(capsys.readouterr().out)["success_rate"] < 1.0
    assert main(args + ["--time-limit", "30"]) == 0  # it never reaches the ball: it stops short
    assert json.loads(capsys.readouterr().out)["success_rate"] == 0.0


def test_the_arc_recipe_needs_a_world_that_walks_on_arcs(tmp_path):
    from teleop import SessionError

    with pytest.raises(SessionError, match=r"the world's body cannot perform them"):
        record("ball-servo-arcs", world={"kind": "toy", "params": {}}, library=tmp_path / "library.json")
