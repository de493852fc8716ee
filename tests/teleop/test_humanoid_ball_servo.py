"""The shipped ball-servo demonstration on the simulated humanoid (slow: ``-m humanoid``).

Replays ``demos/ball-servo.json`` (identical examples), then evaluates the automaton it teaches
from each of the paper's three start poses, pose 2 (facing away) included; one test per pose so
the chunks can run in parallel.
"""

from pathlib import Path

import pytest

from teleop import demonstration
from teleop.evaluation import evaluate

pytestmark = pytest.mark.humanoid
DEMO = Path(__file__).parents[2] / "demos" / "ball-servo.json"
HUMANOID = {"kind": "humanoid", "params": {"pixel_noise_sd": 12}}
"""Camera pixel noise, seeded per trial, makes the trials from one pose differ (the default humanoid has none)."""
TRIALS = 2


@pytest.fixture(scope="module")
def library(tmp_path_factory):
    lib = tmp_path_factory.mktemp("humanoid") / "library.json"
    phases = demonstration.replay(demonstration.load(DEMO), library=lib)
    assert [p["examples_match"] for p in phases] == [True]
    return lib


@pytest.mark.parametrize("start", [1, 2, 3])
def test_the_taught_servo_reaches_the_ball_from_every_start_pose(library, start):
    figures = evaluate(library, "ball_servo", world=HUMANOID, starts=[start], trials=TRIALS,
                       time_limit_s=90.0, seed=100, n_jobs=1, progress=False)
    stats = figures["per_start"][str(start)]
    assert stats["n_reached"] == TRIALS, figures["trials"]
    assert stats["n_fell"] == 0
