"""The numbered examples run as a newcomer would run them, in order, into one library."""

import json
import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_examples_train_save_and_reuse(tmp_path):
    lib = tmp_path / "lib.json"
    for script in ("01_ball_servo.py", "02_hierarchy.py"):
        done = subprocess.run([sys.executable, EXAMPLES / script, lib], capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
    automata = json.loads(lib.read_text())["automata"]
    assert set(automata) == {"ball_servo", "approach_and_stop"}
    assert automata["approach_and_stop"]["states"]["approach"]["behavior"] == {"automaton": "ball_servo"}
    stopped_m = float(done.stdout.rsplit("stopped ", 1)[1].split(" m")[0])
    assert 0.3 <= stopped_m <= 0.7


def test_the_own_world_example_registers_checks_teaches_and_judges_its_world():
    done = subprocess.run([sys.executable, EXAMPLES / "03_own_world.py"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    n_success = int(done.stdout.rsplit(", ", 1)[1].split("/")[0])
    assert n_success >= 19
