"""Attack the toolkit's files and writers, and count what held (issue 14).

Structure-aware fuzzing, in this process: valid library files, demonstrations and journals are
mutated (values replaced by hostile ones, keys dropped, added or renamed, references pointed
elsewhere, text truncated or flipped) and then used as a user would: libraries listed, loaded,
run, refitted and saved again; demonstrations loaded and replayed; journals resumed and continued.
A case ends as a clean refusal (a toolkit error), as accepted and ran, as a traceback (any other
exception), or as a hang (over ``--hang-s`` of CPU). Then real processes are SIGKILLed at random
points of library saves and of journaling sessions, two processes save at once, and a process
saves a hierarchy while another retrains a part of it (the lost update). Last, big-file timings.

    python scripts/stress.py --json                      # the issue's sizes: a few minutes
    python scripts/stress.py --cases 300 --kills 5 --rounds 10 --big-examples 20000 --json

Prints one JSON object (with --json) of counts; progress goes to stderr.
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import io
import json
import math
import os
import platform
import random
import resource
import select
import shutil
import signal
import sys
import tempfile
import time
import traceback
from collections import Counter
from pathlib import Path
from typing import Any, Callable

from hfa import START, Automaton
from hfa.cli import build_parser
from hfa.cli import main as hfa_main
from hfa.errors import Error
from hfa.features import Feature
from hfa.library import Library, parse
from hfa.toy import ToyBody
from hfa.world import World
from teleop import Journal, Session, resume
from teleop import demonstration as demos
from teleop.journal import read as read_journal
from teleop.recording import BALL_SERVO_FEATURES, BALL_SERVO_STATES
from teleop.worlds import make_world

TOY = {"kind": "toy", "params": {}}
HUGE_INT, HUGE_FLOAT, DEEP = "\x00huge-int\x00", "\x00huge-float\x00", "\x00deep\x00"
"""Sentinels swapped for text JSON cannot carry as a Python value: 10**400, 1e400, 100,000-deep nesting."""
HOSTILE: list[Any] = [0, -1, 1, 2, 2**31, 2**53, 2**53 + 1, 10**30, HUGE_INT, HUGE_FLOAT, 5e-324, -0.0, 1e308, 0.5, -1e9,
                      True, False, None, "", " ", "\ud800", "x" * 100_000, "start", "done", "failed", "*", "walk_forward",
                      [], {}, [[1]], {"a": 1}, [None], DEEP, json.loads("[" * 400 + "]" * 400)]


PARSER = build_parser()


class Hang(BaseException):
    """A case ran over its CPU budget."""


def _on_budget(signum, frame):
    raise Hang()


# -- the valid documents the fuzzing starts from --------------------------------------------------
def _teach(library: Path, name: str, states: dict, features, seed: int, plan: list[str], observers=()) -> Session:
    s = Session(make_world(TOY), name=name, states=states, features=features, library=library, seed=seed, start=1 + seed % 3,
                world_spec=TOY, observers=observers)
    for i, state in enumerate(plan):
        s.step(2 + i % 3)
        s.direct(state)
    return s


def seeds(work: Path) -> dict[str, Any]:
    """A hierarchy taught in the toy world: its library text, its demonstration and its journal lines."""
    library, journal = work / "seed-lib.json", work / "seed.jsonl"
    first = _teach(library, "approach", BALL_SERVO_STATES, BALL_SERVO_FEATURES, 1, ["forwardL", "left", "forwardR", "right", "forwardL"],
                   observers=[Journal(journal)])
    first.test()
    first.step(5)
    first.train()
    first.direct("left")
    first.undo()
    first.save()
    second = _teach(library, "approach_and_stop", {"go": {"automaton": "approach"}, "halt": "stop"}, ["ball_visible"], 2, ["go", "halt", "go"])
    second.save()
    demo = demos.build(TOY, [first, second])
    for s in (first, second):
        s.close()
    doc = json.loads(library.read_text())
    doc["automata"]["loop"] = {"parameters": ["p"], "world": None, "states": {"w": {"behavior": {"atomic": "walk_forward"}, "bindings": {}}},
                               "features": [{"name": "h", "kind": "toroidal", "period": math.tau},
                                            {"name": "d", "kind": "continuous", "parameters": ["to"], "bindings": {"to": "$p"}},
                                            {"name": "c", "kind": "categorical", "values": ["a", "b", 3]}],
                               "learner": {"stateless": True}, "examples": [], "trees": None}
    return {"library": doc, "demonstration": demo, "journal": journal.read_text().splitlines()}


# -- mutations --------------------------------------------------------------------------------------
def _paths(node: Any, path: tuple = ()) -> list[tuple]:
    out = [path]
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, (*path, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _paths(v, (*path, i))
    return out


def _strings(node: Any) -> list[str]:
    if isinstance(node, dict):
        return [s for k, v in node.items() for s in (k, *_strings(v))]
    if isinstance(node, list):
        return [s for v in node for s in _strings(v)]
    return [node] if isinstance(node, str) else []


def _get(node: Any, path: tuple) -> Any:
    for key in path:
        node = node[key]
    return node


def mutate(doc: Any, rng: random.Random) -> Any:
    """One to three structure-aware edits of a JSON document (a copy)."""
    doc = copy.deepcopy(doc)
    names = _strings(doc)
    for _ in range(rng.choice((1, 1, 2, 3))):
        paths = [p for p in _paths(doc) if p]
        if not paths:
            return rng.choice(HOSTILE)
        path = rng.choice(paths)
        parent, key = _get(doc, path[:-1]), path[-1]
        op = rng.randrange(8)
        if op <= 2:
            parent[key] = rng.choice(HOSTILE)
        elif op == 3:
            parent[key] = rng.choice(names) if names else ""
        elif op == 4:
            del parent[key]
        elif op == 5 and isinstance(parent, dict):
            parent[rng.choice([*names, "extra", ""])] = copy.deepcopy(parent[key])
        elif op == 5:
            parent.insert(key, copy.deepcopy(parent[key]))
        elif op == 6 and isinstance(parent[key], (int, float)) and not isinstance(parent[key], bool):
            parent[key] = rng.choice((parent[key] * 2, parent[key] + 1, -parent[key], parent[key] * 1e6, int(parent[key])))
        else:
            parent[key] = rng.choice(([parent[key]], {"x": parent[key]}, str(parent[key])[:50]))
    return doc


def dumps(doc: Any) -> str:
    """JSON text of a mutated document, with the sentinels turned into the text they stand for."""
    text = json.dumps(doc, allow_nan=True)
    return (text.replace(json.dumps(HUGE_INT), "1" + "0" * 400).replace(json.dumps(HUGE_FLOAT), "1e400")
            .replace(json.dumps(DEEP), "[" * 100_000 + "]" * 100_000))


def damage(text: str, rng: random.Random) -> str:
    """A text-level edit: truncation, a flipped byte, a duplicated or dropped span."""
    if not text:
        return text
    i, j = sorted(rng.randrange(len(text) + 1) for _ in range(2))
    op = rng.randrange(4)
    if op == 0:
        return text[:i]
    if op == 1:
        return text[:i] + chr(rng.randrange(32, 127)) + text[i + 1:]
    if op == 2:
        return text[:j] + text[i:j] + text[j:]
    return text[:i] + text[j:]


def hostile_text(doc: Any, rng: random.Random) -> str:
    """A mutated document's text: mostly structural edits, sometimes text damage on top."""
    text = dumps(mutate(doc, rng))
    return damage(text, rng) if rng.random() < 0.15 else text


# -- using what was accepted ------------------------------------------------------------------------
class AnyWorld(World):
    """A world that reports a valid, varying value for every feature the automaton declares."""

    def __init__(self, features: dict[str, Feature], seed: int) -> None:
        self._declared, self.rng, self._time_s = features, random.Random(seed), 0.0
        self.body = ToyBody()

    @property
    def features(self) -> tuple[Feature, ...]:
        return tuple(self._declared.values())

    def _value(self, f: Feature) -> Any:
        if f.kind == "categorical":
            return self.rng.choice(f.values)
        return self.rng.uniform(-1000, 1000)

    def observe(self) -> dict[str, Any]:
        return {name: self._value(f) for name, f in self._declared.items() if not f.parameters}

    def measure(self, name: str, bindings) -> Any:
        return self._value(self._declared[name])

    def tick(self) -> None:
        self._time_s += 0.1

    @property
    def time_s(self) -> float:
        return self._time_s

    def reset(self, *, seed=None, options=None) -> None:
        self._time_s = 0.0


def _features_below(auto: Automaton) -> dict[str, Feature]:
    out, todo, seen = {}, [auto], set()
    while todo:
        a = todo.pop()
        if id(a) in seen:
            continue
        seen.add(id(a))
        out.update({u.feature.name: u.feature for u in a.feature_uses[:-2]})
        todo += [s.behavior for s in a.states.values() if isinstance(s.behavior, Automaton)]
    return out


def use_library(path: Path, work: Path, seed: int) -> None:
    """List, load, run, refit and save again every automaton of a library, as a user would."""
    out = io.TextIOWrapper(io.BytesIO(), encoding="utf-8")  # strict UTF-8, like a terminal
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
        hfa_main(["library", "ls", str(path)], parser=PARSER)
        out.flush()
    lib = Library(path)
    for name in lib.names()[:5]:
        auto = lib.load(name)
        world = AnyWorld(_features_below(auto), seed)
        for _ in range(2):
            auto.start(world, {p: "target" for p in auto.parameters})
            for _ in range(10):
                auto.pulse(world)
            auto.stop(world)
            if len(auto.examples):
                auto.fit()
        target = work / "again.json"
        target.unlink(missing_ok=True)
        Library(target).save(auto)


def use_demonstration(path: Path, work: Path, seed: int) -> None:
    lib = work / "replayed.json"
    lib.unlink(missing_ok=True)
    if seed % 10 == 0:  # through the command line: a toolkit error must be one line, anything else escapes
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            if hfa_main(["replay", str(path), "--library", str(lib)], parser=PARSER) != 0:
                raise Error("refused on the command line")
        return
    demos.replay(demos.load(path), library=lib)


def use_journal(path: Path, work: Path, seed: int) -> None:
    lib = work / "resumed.json"
    lib.unlink(missing_ok=True)
    shutil.copyfile(work / "seed-lib.json", lib)
    session, _ = resume(path, library=lib)
    try:
        session.step(3)
        session.direct(session.state_names[1 + seed % (len(session.state_names) - 3)])
        session.save()
    finally:
        session.close()


# -- the fuzzing rounds ---------------------------------------------------------------------------------
def fuzz(kind: str, n_cases: int, make: Callable[[random.Random], str], use: Callable[[Path, Path, int], None], work: Path,
         seed: int, hang_s: float, suffix: str) -> dict[str, Any]:
    rng = random.Random(f"{kind}-{seed}")
    counts: Counter = Counter()
    failures: list[dict[str, str]] = []
    worst_cpu = 0.0
    path = work / f"case{suffix}"
    signal.signal(signal.SIGPROF, _on_budget)
    wall = time.monotonic()
    for i in range(n_cases):
        text = make(rng)
        path.write_text(text, encoding="utf-8", errors="surrogatepass")
        start = time.process_time()
        signal.setitimer(signal.ITIMER_PROF, hang_s)
        try:
            use(path, work, i)
            counts["accepted_and_ran"] += 1
        except Error:
            counts["clean_refusal"] += 1
        except Hang:
            counts["hang"] += 1
            failures.append({"case": i, "error": "hang", "text": text[:300]})
        except Exception as exc:  # noqa: BLE001 - counting what escapes is the point
            counts["traceback"] += 1
            if len(failures) < 10:
                failures.append({"case": i, "error": f"{type(exc).__name__}: {str(exc)[:200]}",
                                 "where": traceback.format_exc().strip().splitlines()[-3][:200], "text": text[:300]})
        finally:
            signal.setitimer(signal.ITIMER_PROF, 0)
        worst_cpu = max(worst_cpu, time.process_time() - start)
        counts["over_1s_cpu"] += time.process_time() - start > 1.0
        if (i + 1) % 500 == 0:
            print(f"stress: {kind} {i + 1}/{n_cases} {dict(counts)}", file=sys.stderr, flush=True)
    return {"tried": n_cases, **{k: counts[k] for k in ("clean_refusal", "accepted_and_ran", "traceback", "hang", "over_1s_cpu")},
            "max_case_cpu_s": round(worst_cpu, 3), "wall_s": round(time.monotonic() - wall, 1), "failures": failures}


# -- real processes: kills, two writers, the lost update ------------------------------------------------
def _child(work: Callable[[int], None]) -> tuple[int, int]:
    """Fork a child that runs ``work(write_fd)`` and exits; returns (pid, read end of its pipe)."""
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(r)
        code = 0
        try:
            work(w)
        except BaseException:  # noqa: BLE001 - reported through the exit status
            traceback.print_exc()
            code = 1
        os._exit(code)
    os.close(w)
    return pid, r


def _lines(fd: int, timeout_s: float) -> list[str]:
    data, end = b"", time.monotonic() + timeout_s
    while time.monotonic() < end:
        ready, _, _ = select.select([fd], [], [], max(0.0, end - time.monotonic()))
        if not ready:
            break
        chunk = os.read(fd, 65536)
        if not chunk:
            break
        data += chunk
    return data.decode().splitlines()


def _wait_for(fd: int, word: str) -> None:
    data = b""
    while word.encode() not in data:
        chunk = os.read(fd, 64)
        if not chunk:
            raise RuntimeError(f"the child died before saying {word!r}")
        data += chunk


def _say(fd: int, text: str) -> None:
    os.write(fd, (text + "\n").encode())


def _temps(folder: Path) -> int:
    return sum(1 for p in folder.iterdir() if p.name.endswith(".tmp"))


def kill_saves(n_kills: int, seed_doc: dict, work: Path, seed: int) -> dict[str, Any]:
    """SIGKILL a process at random points while it saves automaton after automaton into one library."""
    rng = random.Random(f"kill-saves-{seed}")
    folder = work / "kill-saves"
    folder.mkdir()
    path = folder / "lib.json"
    base = set(seed_doc["automata"])
    lost = mixed = temps_after_kill = temps_left = 0
    for k in range(n_kills):
        path.write_text(json.dumps(seed_doc))

        def saver(fd: int, k: int = k) -> None:
            lib = Library(path)
            top = lib.load("approach_and_stop")
            for i in range(1000):
                top.name = f"k{k}_{i}"
                lib.save(top)
                _say(fd, f"saved {top.name}")

        pid, r = _child(saver)
        acknowledged = [line.split()[1] for line in _lines(r, rng.uniform(0.02, 0.4))]
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
        acknowledged += [line.split()[1] for line in _lines(r, 0.05)]
        os.close(r)
        try:
            names = set(parse(path.read_text(), str(path)))
        except Error:
            mixed += 1
            continue
        saved = names - base
        expected = {f"k{k}_{i}" for i in range(len(saved))}
        mixed += not base <= names or saved != expected  # the old file plus a prefix of the saves, or it is a mix
        lost += len(set(acknowledged) - names)
        temps_after_kill += _temps(folder)
        Library(path).delete("loop")  # the next write cleans up what the killed one left
        temps_left += _temps(folder)
    return {"kills": n_kills, "lost_records": lost, "mixed_files": mixed, "temp_files_after_kill": temps_after_kill,
            "temp_files_left": temps_left}


def kill_journals(n_kills: int, work: Path, seed: int) -> dict[str, Any]:
    """SIGKILL a journaling session at random points; every acknowledged directive must survive a resume."""
    rng = random.Random(f"kill-journals-{seed}")
    folder = work / "kill-journals"
    folder.mkdir()
    lost = acknowledged_total = failed_resumes = 0
    for k in range(n_kills):
        journal = folder / f"j{k}.jsonl"

        def teacher(fd: int, journal: Path = journal, k: int = k) -> None:
            s = Session(make_world(TOY), name="servo", states=BALL_SERVO_STATES, features=BALL_SERVO_FEATURES, seed=k, start=1,
                        world_spec=TOY, observers=[Journal(journal)])
            states = [st for st in s.state_names if st not in (START, "done", "failed")]
            for i in range(100_000):
                s.step(1 + i % 3)
                s.direct(states[i % len(states)])
                _say(fd, f"ack {len(s.records) - 1}")

        pid, r = _child(teacher)
        lines = _lines(r, rng.uniform(0.05, 0.5))
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
        lines += _lines(r, 0.05)
        os.close(r)
        acked = max((int(line.split()[1]) for line in lines if line.startswith("ack")), default=0)
        acknowledged_total += acked
        try:
            kept = len(read_journal(journal).records) if journal.exists() else 0
            if journal.exists():
                session, _ = resume(journal)
                session.close()
        except Error:
            failed_resumes += 1
            kept = 0
        lost += max(0, acked - kept)
    return {"kills": n_kills, "acknowledged_records": acknowledged_total, "lost_records": lost, "failed_resumes": failed_resumes}


def two_writers(n_rounds: int, seed_doc: dict, work: Path, seed: int) -> dict[str, Any]:
    """Two processes save different automata into one library at once; every entry must land."""
    rng = random.Random(f"two-writers-{seed}")
    folder = work / "two-writers"
    folder.mkdir()
    path = folder / "lib.json"
    lost = 0
    for n in range(n_rounds):
        path.write_text(json.dumps(seed_doc))
        go_r, go_w = os.pipe()

        def saver(fd: int, who: str, delay: float) -> None:
            select.select([go_r], [], [])
            time.sleep(delay)
            lib = Library(path)
            top = lib.load("approach_and_stop")
            for i in range(3):
                top.name = f"{who}{i}"
                lib.save(top)

        children = [_child(lambda fd, who=who: saver(fd, who, rng.uniform(0, 0.005))) for who in "pq"]
        os.write(go_w, b"go")
        for pid, r in children:
            _, status = os.waitpid(pid, 0)
            os.close(r)
        os.close(go_r)
        os.close(go_w)
        names = set(parse(path.read_text(), str(path)))
        lost += len(({f"{w}{i}" for w in "pq" for i in range(3)} | set(seed_doc["automata"])) - names)
    return {"rounds": n_rounds, "lost": lost}


def lost_updates(n_rounds: int, seed_doc: dict, work: Path, seed: int) -> dict[str, Any]:
    """Process A holds a hierarchy; process B retrains its part and saves; A saves the hierarchy.

    The orders are drawn at random (B before A's load, between A's load and save, after, or both
    at once); a round loses if the file ends without B's retrained part or without A's change.
    """
    rng = random.Random(f"lost-update-{seed}")
    folder = work / "lost-update"
    folder.mkdir()
    path = folder / "lib.json"
    lost = refused = 0
    for n in range(n_rounds):
        path.write_text(json.dumps(seed_doc))
        order = rng.choice(("between", "between", "before", "after", "together"))
        a_go_r, a_go_w = os.pipe()

        def holder(fd: int) -> None:
            top = Library(path).load("approach_and_stop")
            _say(fd, "loaded")
            select.select([a_go_r], [], [])
            top.examples.record("halt", "go", {"ball_visible": True, "done": False, "failed": False}, time_s=50.0 + n)
            Library(path).save(top.fit())
            _say(fd, "saved")

        def retrainer(fd: int) -> None:
            sub = Library(path).load("approach")
            sub.examples.record(START, "right", {"ball_x": 1.0 + n, "ball_visible": True, "done": False, "failed": False}, time_s=99.0)
            Library(path).save(sub.fit())
            _say(fd, "saved")

        a_pid = a_r = None
        if order != "before":
            a_pid, a_r = _child(holder)
            _wait_for(a_r, "loaded")
        if order in ("between", "before", "together"):
            if order == "together":
                os.write(a_go_w, b"go")
            b_pid, b_r = _child(retrainer)
            os.waitpid(b_pid, 0)
            os.close(b_r)
        if order == "before":
            a_pid, a_r = _child(holder)
            _wait_for(a_r, "loaded")
        if order != "together":
            os.write(a_go_w, b"go")
        _, status = os.waitpid(a_pid, 0)
        os.close(a_r)
        if order == "after":
            b_pid, b_r = _child(retrainer)
            os.waitpid(b_pid, 0)
            os.close(b_r)
        for fd in (a_go_r, a_go_w):
            os.close(fd)
        refused += status != 0
        entries = parse(path.read_text(), str(path))
        kept_b = any(e["time_s"] == 99.0 for e in entries["approach"]["examples"])
        kept_a = any(e["time_s"] == 50.0 + n for e in entries["approach_and_stop"]["examples"])
        lost += not (kept_a and kept_b)
    return {"rounds": n_rounds, "lost": lost, "refused_saves": refused}


# -- big files ------------------------------------------------------------------------------------------
def layered(n_automata: int, width: int = 10, uses: int = 3) -> dict:
    """A library of ``n_automata`` in layers of ``width``, each using ``uses`` automata of the layer below."""
    automata = {}
    for i in range(n_automata):
        layer = i // width
        below = [f"a{(layer - 1) * width + (i + k) % width}" for k in range(uses)] if layer else []
        states = {f"s{k}": {"behavior": {"automaton": b}} for k, b in enumerate(below)} or {"walk": {"behavior": {"atomic": "walk_forward"}}}
        automata[f"a{i}"] = {"states": states, "features": [{"name": "x", "kind": "continuous"}]}
    return {"format_version": 1, "automata": automata}


def big_files(n_examples: int, seed_doc: dict, work: Path) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for n in (250, 500, 1000):
        text = json.dumps(layered(n))
        start = time.process_time()
        parse(text)
        out[f"validate_{n}_automata_s"] = round(time.process_time() - start, 3)
    doc = copy.deepcopy(seed_doc)
    entry = doc["automata"]["approach"]
    rng = random.Random(0)
    states = list(entry["states"])
    entry["examples"] = [{"state": rng.choice(states), "features": {"ball_x": rng.uniform(0, 640), "ball_visible": rng.random() < 0.8,
                                                                    "done": False, "failed": False},
                          "next": rng.choice(states), "time_s": 0.1 * i, "kind": "directive", "directive": i + 1} for i in range(n_examples)]
    entry["trees"] = None
    path = work / "big.json"
    path.write_text(json.dumps(doc, indent=1))
    out["big_examples"] = n_examples
    out["big_file_mb"] = round(path.stat().st_size / 1e6, 1)

    def timed(what: str, fn: Callable[[], Any]) -> Any:
        start = time.process_time()
        value = fn()
        out[f"{what}_s"] = round(time.process_time() - start, 2)
        return value

    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    lib = Library(path)
    timed("big_validate", lib.names)
    top = timed("big_load", lambda: lib.load("approach_and_stop"))
    top.examples.record("halt", "go", {"ball_visible": False, "done": False, "failed": False}, time_s=1.0)
    timed("big_save", lambda: lib.save(top.fit()))
    out["big_peak_rss_growth_mb"] = round((resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) / 1024, 1)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cases", type=int, default=10_000, help="library files to fuzz; demonstrations and journals get 3/10 of it each")
    parser.add_argument("--kills", type=int, default=100, help="SIGKILLs during saves, and as many during journaling sessions")
    parser.add_argument("--rounds", type=int, default=200, help="two-writer rounds, and as many lost-update rounds")
    parser.add_argument("--big-examples", type=int, default=300_000, help="examples in the big-file timing (0: skip it)")
    parser.add_argument("--hang-s", type=float, default=10.0, help="CPU seconds after which a case counts as a hang")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args(argv)
    shm = Path("/dev/shm")
    work = Path(tempfile.mkdtemp(prefix="hfa-stress-", dir=shm if shm.is_dir() and os.access(shm, os.W_OK) else None))
    wall = time.monotonic()
    try:
        seed = seeds(work)
        n_side = max(1, args.cases * 3 // 10)
        journal_lines = seed["journal"]

        def journal_text(rng: random.Random) -> str:
            lines = list(journal_lines)
            op = rng.randrange(10)
            if op < 7:
                i = rng.randrange(len(lines))
                lines[i] = dumps(mutate(json.loads(lines[i]), rng))
            elif op == 7:
                i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
                lines[i], lines[j] = lines[j], lines[i]
            elif op == 8:
                del lines[rng.randrange(len(lines))]
            else:
                return damage("\n".join(lines) + "\n", rng)
            return "\n".join(lines) + "\n"

        report: dict[str, Any] = {
            "library": fuzz("library", args.cases, lambda rng: hostile_text(seed["library"], rng), use_library, work, args.seed, args.hang_s, ".json"),
            "demonstration": fuzz("demonstration", n_side, lambda rng: hostile_text(seed["demonstration"], rng), use_demonstration, work,
                                  args.seed, args.hang_s, ".demo.json"),
            "journal": fuzz("journal", n_side, journal_text, use_journal, work, args.seed, args.hang_s, ".jsonl"),
        }
        rounds = {"kill_saves": lambda: kill_saves(args.kills, seed["library"], work, args.seed),
                  "kill_journals": lambda: kill_journals(args.kills, work, args.seed),
                  "two_writers": lambda: two_writers(args.rounds, seed["library"], work, args.seed),
                  "lost_update": lambda: lost_updates(args.rounds, seed["library"], work, args.seed)}
        if args.big_examples:
            rounds["big"] = lambda: big_files(args.big_examples, seed["library"], work)
        for name, run in rounds.items():
            print(f"stress: {name}", file=sys.stderr, flush=True)
            start = time.monotonic()
            report[name] = {**run(), "wall_s": round(time.monotonic() - start, 1)}
        fuzzed = [report[k] for k in ("library", "demonstration", "journal")]
        report["totals"] = {
            "tried": sum(f["tried"] for f in fuzzed),
            **{k: sum(f[k] for f in fuzzed) for k in ("clean_refusal", "accepted_and_ran", "traceback", "hang", "over_1s_cpu")},
            "max_case_cpu_s": max(f["max_case_cpu_s"] for f in fuzzed),
            "data_loss": (report["kill_saves"]["lost_records"] + report["kill_saves"]["mixed_files"] + report["kill_journals"]["lost_records"]
                          + report["two_writers"]["lost"] + report["lost_update"]["lost"]),
            "temp_files_left": report["kill_saves"]["temp_files_left"] + _temps(work),
        }
        report["machine"] = f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}"
        report["wall_s"] = round(time.monotonic() - wall, 1)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    if args.json:
        print(json.dumps(report))
    else:
        for key, value in report["totals"].items():
            print(f"{key:<18} {value}")
    return 0 if report["totals"]["traceback"] == report["totals"]["hang"] == report["totals"]["data_loss"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
