"""The journal: SIGKILL at seeded random points loses nothing; half-written and corrupt lines."""

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from teleop import Journal, JournalError, resume
from teleop.journal import read
from teleop.script import run

import scripted_session

SCRIPT = Path(__file__).with_name("scripted_session.py")


def _start(*args):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(Path(__file__).parents[2]), os.environ.get("PYTHONPATH", "")])}
    return subprocess.Popen([sys.executable, str(SCRIPT), *map(str, args)], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, env=env)


def _kill_at_tick(proc, tick):
    for line in proc.stdout:
        if line.startswith("tick ") and int(line.split()[1]) >= tick:
            proc.send_signal(signal.SIGKILL)
            break
    proc.wait()
    return proc.returncode


def test_sigkill_at_random_points_then_resume_gives_the_uninterrupted_examples(tmp_path):
    reference = scripted_session.session(None, str(tmp_path / "ref.json"))
    run(reference, scripted_session.DEMONSTRATOR, scripted_session.PLAN)
    expected = reference.automaton.examples.to_list()
    total = reference.tick
    assert len(expected) > 20

    journal, lib = tmp_path / "j.jsonl", tmp_path / "lib.json"
    rng = np.random.default_rng(2026)
    kill_ticks = sorted(int(t) for t in rng.integers(1, total, size=3))
    journaled = []
    for i, tick in enumerate(kill_ticks):
        proc = _start(journal, lib, *(["--resume"] if i else []), "--pace-s", "0.0005")
        assert _kill_at_tick(proc, tick) == -signal.SIGKILL
        journaled.append(len(read(journal).records))
    assert journaled == sorted(journaled) and journaled[-1] < len(reference.records) - 1  # killed mid-run each time
    proc = _start(journal, lib, "--resume")
    out = proc.communicate()[0]
    assert proc.returncode == 0 and out.splitlines()[-1] == "finished"

    finished, _ = resume(journal)
    assert finished.automaton.examples.to_list() == expected
    assert finished.tick == total or finished.records[-1]["op"] == "save"
    assert json.loads(lib.read_text())["automata"]["servo"]["examples"] == expected
    finished.close()


def _short_journal(tmp_path, session):
    path = tmp_path / "j.jsonl"
    session.subscribe(Journal(path), past=True)
    session.direct("forwardL")
    session.step(4)
    session.direct("left")
    session.close()
    return path


def test_a_half_written_last_line_is_skipped_reported_and_cut_off(tmp_path, session):
    path = _short_journal(tmp_path, session)
    whole = path.read_bytes()
    path.write_bytes(whole + b'{"seq":3,"op":"direct","tick":9,"sta')
    contents = read(path)
    assert contents.skipped_line == 4 and len(contents.records) == 2
    resumed, report = resume(path)
    assert report.skipped_line == 4 and "half-written line 4" in str(report)
    assert path.read_bytes() == whole  # cut off, so the next line starts clean
    resumed.direct("right")
    resumed.close()
    assert [json.loads(line)["seq"] for line in path.read_text().splitlines()] == [0, 1, 2, 3]


def test_a_corrupt_line_before_the_last_is_refused_with_its_line_number(tmp_path, session):
    path = _short_journal(tmp_path, session)
    lines = path.read_text().splitlines(keepends=True)
    lines[1] = lines[1].replace('"forwardL"', '"flying"')
    path.write_text("".join(lines))
    with pytest.raises(JournalError, match=r"j.jsonl:2.state: 'flying' is not a state"):
        read(path)
    lines[1] = "{not json\n"
    path.write_text("".join(lines))
    with pytest.raises(JournalError, match=r"j.jsonl:2: not a journal record"):
        read(path)


def test_a_journal_whose_replay_diverges_is_refused(tmp_path, session):
    path = _short_journal(tmp_path, session)
    lines = path.read_text().splitlines(keepends=True)
    record = json.loads(lines[2])
    record["tick"] += 7  # the world is elsewhere then, so the features differ
    lines[2] = json.dumps(record) + "\n"
    path.write_text("".join(lines))
    with pytest.raises(JournalError, match="j.jsonl:3: replay diverged"):
        resume(path)


def test_a_new_journal_never_overwrites_an_old_one(tmp_path, session):
    path = _short_journal(tmp_path, session)
    with pytest.raises(JournalError, match="already exists"):
        Journal(path)
