"""Evaluation that cannot mislead: identical runs are never reported as independent trials; ratios to the oracle."""

import json
import statistics
from pathlib import Path

import pytest

from teleop import demonstration, worlds
from teleop.evaluation import evaluate, identical_note, oracle_times

DEMO = Path(__file__).parents[2] / "demos" / "ball-servo.json"


def test_which_worlds_repeat_every_trial():
    assert worlds.identical_trials({"kind": "humanoid", "params": {}})
    assert not worlds.identical_trials({"kind": "humanoid", "params": {"pixel_noise_sd": 12}})
    assert worlds.identical_trials({"kind": "humanoid", "params": {"pixel_noise_sd": 12}}, sees=False)
    assert not worlds.identical_trials({"kind": "humanoid", "params": {"servo_noise": True}}, sees=False)
    assert not worlds.identical_trials({"kind": "toy", "params": {}})
    assert not worlds.identical_trials({"id": "hfa/DoorKey-v0", "params": {}})  # the seed draws the layout


@pytest.fixture(scope="module")
def library(tmp_path_factory):
    lib = tmp_path_factory.mktemp("trials") / "library.json"
    demonstration.replay(demonstration.load(DEMO), library=lib)
    return lib


@pytest.mark.humanoid
def test_a_noiseless_humanoid_runs_one_trial_per_start_and_says_so(library, capsys):
    from hfa.cli import main

    args = ["eval", "ball_servo", "--library", str(library), "--starts", "3", "--trials", "4", "--time-limit", "60", "--jobs", "1"]
    assert main(args + ["--param", "pixel_noise_sd=0", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out)
    assert figures["identical_trials"] is True and figures["note"] == identical_note(figures["world"])
    assert figures["trials_per_start"] == 1 and figures["trials_requested"] == 4 and figures["per_start"]["3"]["n_trials"] == 1
    assert main(args + ["--param", "pixel_noise_sd=0"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("note: this world has no noise") and "servo_noise, pixel_noise_sd" in out


@pytest.mark.humanoid
def test_the_default_evaluation_is_noisy_and_gives_ratios_to_the_oracle(library):
    world = worlds.evaluation_spec({"kind": "humanoid", "params": {}})
    assert world["params"] == {"pixel_noise_sd": 12.0}
    figures = evaluate(library, "ball_servo", world=world, starts=[3], trials=2, time_limit_s=60.0, n_jobs=1, progress=False)
    assert not figures["identical_trials"] and figures["per_start"]["3"]["n_trials"] == 2
    assert figures["oracle"]["privileged"] is True and figures["oracle"]["trials_per_start"] == 1  # it does not see the camera noise
    stats = figures["per_start"]["3"]
    best = figures["oracle"]["per_start"]["3"]["median_time_s"]
    assert stats["oracle_median_time_s"] == best and 10 < best < 30
    times = [r["time_s"] for r in figures["trials"] if r["success"]]
    assert stats["median_time_ratio_to_oracle"] == round(statistics.median(t / best for t in times), 3)
    assert figures["median_time_ratio_to_oracle"] == stats["median_time_ratio_to_oracle"] and 0.8 < stats["median_time_ratio_to_oracle"] < 2
    with pytest.raises(ValueError, match="no oracle for goal 'stop'"):
        evaluate(library, "ball_servo", world=world, starts=[3], goal="stop", oracle=True)


@pytest.mark.humanoid
def test_another_privileged_controller_can_be_the_oracle(library):
    world = worlds.evaluation_spec({"kind": "humanoid", "params": {}})
    arcs = oracle_times(world, [3], trials=2, n_jobs=1, progress=False, controller="humanoid.oracle:ArcServoOracle")
    default = oracle_times(world, [3], trials=2, n_jobs=1, progress=False)
    assert (arcs["controller"], default["controller"]) == ("humanoid.oracle.ArcServoOracle", "humanoid.oracle.BallServoOracle")
    assert arcs["privileged"] is True and arcs["per_start"]["3"]["median_time_s"] < default["per_start"]["3"]["median_time_s"]
    with pytest.raises(ValueError, match="cannot load it"):
        evaluate(library, "ball_servo", world=world, starts=[3], oracle_controller="humanoid.oracle:NoSuchOracle")
    with pytest.raises(ValueError, match="the oracle is off"):
        evaluate(library, "ball_servo", world=world, starts=[3], oracle=False, oracle_controller="humanoid.oracle:ArcServoOracle")
