"""A short, seeded run of ``scripts/stress.py`` (issue 14): hostile files, kills, two writers, lost updates."""

import json
import subprocess
import sys
from pathlib import Path

STRESS = Path(__file__).resolve().parents[1] / "scripts" / "stress.py"


def test_a_short_stress_run_finds_no_traceback_hang_or_data_loss():
    done = subprocess.run([sys.executable, STRESS, "--cases", "300", "--kills", "3", "--rounds", "6", "--big-examples", "3000",
                           "--seed", "14", "--json"], capture_output=True, text=True, timeout=600)
    report = json.loads(done.stdout)
    totals = report["totals"]
    failures = [f for kind in ("library", "demonstration", "journal") for f in report[kind]["failures"]]
    assert totals["tried"] == 300 + 2 * 90
    assert totals["traceback"] == totals["hang"] == 0, failures
    assert totals["accepted_and_ran"] > 0 and totals["clean_refusal"] > 0
    assert totals["data_loss"] == totals["temp_files_left"] == 0, report
    assert totals["max_case_cpu_s"] < 1.0
    assert report["lost_update"]["rounds"] == report["two_writers"]["rounds"] == 6
    assert report["big"]["validate_1000_automata_s"] < 1.0
    assert done.returncode == 0, done.stderr[-2000:]
