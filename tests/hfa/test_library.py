"""The behaviour library: round trips, atomic and concurrent writes, and refusing bad files."""

import json
import math
import os
import subprocess
import sys
import textwrap
import warnings

import numpy as np
import pytest

import hfa.library
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from hfa import START, Automaton, FeatureUse, State, Trainer, boolean, categorical, continuous, toroidal, trivial
from hfa.behaviors import Stop, TurnLeft, TurnRight, WalkForward
from hfa.errors import FormatMigrated, LibraryError, RecursionRefused, SaveConflict
from hfa.library import FORMAT_VERSION, MAX_DEPTH, Library, migrate, parse, to_entry
from hfa.registry import make
from hfa.learners import TransitionLearner
from hfa.testing import ScriptedBehaviour, ScriptedWorld

IDLE = {"done": False, "failed": False}
COLOURS = ("red", "green", "blue")
DIST = FeatureUse(continuous("distance_to", parameters=("to",)), {"to": "$thing"})
APPROACH_STATES = ("walk", "left", "right")


def approach(seed=0, **learner):
    """A parameterised automaton over every feature kind, taught from seeded random examples."""
    auto = Automaton("approach", {"walk": WalkForward(), "left": TurnLeft(), "right": TurnRight(), "unused": Stop()},
                     [continuous("ball_x"), toroidal("heading", math.tau), categorical("colour", COLOURS), boolean("seen"), DIST],
                     parameters=("thing",), learner=TransitionLearner(**learner))
    rng = np.random.default_rng(seed)
    state = START
    for i in range(40):
        target = str(rng.choice([*APPROACH_STATES, "done"]))
        auto.examples.record(state, target, random_vector(rng), time_s=0.1 * i)
        state = START if target == "done" else target
    return auto.fit()


def random_vector(rng):
    return {"ball_x": float(rng.uniform(0, 640)), "heading": float(rng.uniform(0, math.tau)), "colour": str(rng.choice(COLOURS)),
            "seen": bool(rng.integers(2)), DIST.key: float(rng.uniform(0, 3)), "done": bool(rng.integers(2)), "failed": False}


def fetch(sub):
    auto = Automaton("fetch", {"go": State(sub, {"thing": "$obj"}), "halt": Stop()}, [boolean("seen")], parameters=("obj",))
    auto.examples.record(START, "go", {"seen": True, **IDLE}, time_s=0.0)
    auto.examples.record("go", "halt", {"seen": False, **IDLE}, time_s=1.0)
    return auto.fit()


def current(automata):
    """Hand-written entries (states without bindings, no world) as a document of the current version."""
    return migrate({"format_version": 1, "automata": automata})


@pytest.fixture
def lib(tmp_path):
    library = Library(tmp_path / "lib.json")
    library.save(fetch(approach()))
    return library


def test_the_file_is_versioned_readable_json(lib):
    doc = json.loads(lib.path.read_text())
    assert doc["format_version"] == FORMAT_VERSION == 2
    assert sorted(doc["automata"]) == ["approach", "fetch"] == lib.names()
    assert doc["automata"]["fetch"]["states"]["go"] == {"behavior": {"automaton": "approach"}, "bindings": {"thing": "$obj"}}
    assert doc["automata"]["approach"]["features"][-1] == {"name": "distance_to", "kind": "continuous", "parameters": ["to"],
                                                         "bindings": {"to": "$thing"}}


def test_an_entry_names_the_world_it_was_taught_in(tmp_path):
    world = make("hfa/Toy-v0", drift_deg_s=2.0)
    auto = Automaton("servo", {"walk": WalkForward(), "left": TurnLeft()}, [boolean("ball_visible")])
    trainer = Trainer(auto, world)
    trainer.direct("walk")
    lib = Library(tmp_path / "lib.json")
    lib.save(auto.fit())
    assert lib.entry("servo")["world"] == {"id": "hfa/Toy-v0", "params": {"drift_deg_s": 2.0}}
    assert lib.load("servo").world == {"id": "hfa/Toy-v0", "params": {"drift_deg_s": 2.0}}


def as_version_1(path):
    """Write the library at ``path`` as version 1 wrote it: no world in the entries, and (as version 1
    allowed) a state without its empty bindings."""
    doc = json.loads(path.read_text())
    for entry in doc["automata"].values():
        del entry["world"]
    del doc["automata"]["approach"]["states"]["walk"]["bindings"]
    doc["format_version"] = 1
    old = path.with_name("v1.json")
    old.write_text(json.dumps(doc, indent=1))
    return old


def test_a_version_1_file_loads_with_one_notice_and_the_same_automata(lib):
    old = as_version_1(lib.path)
    before = old.read_bytes()
    with pytest.warns(FormatMigrated) as caught:
        fetch_v1 = Library(old).load("fetch")
    assert len(caught) == 1 and str(caught[0].message) == (
        f"{old}: library format version 1, read as version 2 (its entries name no world); "
        "the file becomes version 2 at its next save, or now with `hfa library migrate`")
    assert old.read_bytes() == before  # reading never writes
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the notice is given once per file and process
        assert Library(old).names() == ["approach", "fetch"]
    assert fetch_v1.world is None and fetch_v1.states["go"].bindings == {"thing": "$obj"}
    sub = fetch_v1.states["go"].behavior
    assert sub.states["walk"].bindings == {} and sub.feature_uses[4].bindings == {"to": "$thing"}
    assert to_entry(sub) == {**lib.entry("approach"), "world": None}  # the same automaton, examples and trees
    rng = np.random.default_rng(7)
    fresh = lib.load("approach")
    for _ in range(200):
        vector, state = random_vector(rng), str(rng.choice([START, *APPROACH_STATES]))
        assert sub.transition(state, vector) == fresh.transition(state, vector)


def test_a_save_to_a_version_1_file_writes_version_2_and_keeps_every_entry(lib):
    old = as_version_1(lib.path)
    with pytest.warns(FormatMigrated):
        Library(old).save(trivial(Stop(), "halt"))
    doc = json.loads(old.read_text())
    assert doc["format_version"] == 2 and sorted(doc["automata"]) == ["approach", "fetch", "halt"]
    assert doc["automata"]["approach"]["states"]["walk"]["bindings"] == {} and doc["automata"]["fetch"]["world"] is None
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # version 2 now: no notice
        assert Library(old).names() == ["approach", "fetch", "halt"]


def test_migrate_rewrites_a_version_1_file_atomically_and_names_its_world(lib, monkeypatch):
    old = as_version_1(lib.path)
    replaced = []
    real = os.replace
    monkeypatch.setattr(os, "replace", lambda a, b: (replaced.append((a, b)), real(a, b))[1])
    done = Library(old).migrate({"id": "hfa/Toy-v0", "params": {}})
    assert done == {"from_version": 1, "n_automata": 2, "n_named": 2}
    assert len(replaced) == 1 and str(replaced[0][1]) == str(old)  # written beside and renamed over: never half-written
    assert sorted(p.name for p in old.parent.iterdir()) == ["lib.json", "lib.json.lock", "v1.json", "v1.json.lock"]
    doc = json.loads(old.read_text())
    assert doc["format_version"] == 2 and {e["world"]["id"] for e in doc["automata"].values()} == {"hfa/Toy-v0"}
    assert Library(old).migrate() == {"from_version": 2, "n_automata": 2, "n_named": 0}


def test_migrate_refuses_a_malformed_world_and_leaves_the_file(lib):
    old = as_version_1(lib.path)
    before = old.read_bytes()
    with pytest.raises(LibraryError, match=r"v1.json: cannot name the world: world.id: must look like 'namespace/Name-v0', got 'toy'"):
        Library(old).migrate({"id": "toy", "params": {}})
    assert old.read_bytes() == before


@pytest.mark.parametrize("version, says", [(3, "says 3 (a newer toolkit wrote it: upgrade to read it)"), (0, "says 0"), ("2", "says '2'")])
def test_an_unknown_version_is_refused_naming_the_file_the_field_and_the_value(lib, version, says):
    doc = json.loads(lib.path.read_text())
    doc["format_version"] = version
    lib.path.write_text(json.dumps(doc))
    with pytest.raises(LibraryError) as info:
        Library(lib.path).names()
    assert str(info.value) == f"{lib.path}: format_version: this toolkit reads versions 1, 2, the file {says}"
    with pytest.raises(LibraryError, match="format_version"):
        Library(lib.path).migrate()


def test_saving_discards_unused_states(lib):
    assert sorted(lib.entry("approach")["states"]) == sorted(APPROACH_STATES)
    assert "unused" not in lib.load("approach").states


def test_saving_discards_the_automata_of_unused_states(tmp_path):
    spare = Automaton("spare", {"dance": ScriptedBehaviour("dance")})  # would not even be savable
    top = fetch(approach())
    top.add_state("spare", spare)
    library = Library(tmp_path / "lib.json")
    library.save(top)
    assert library.names() == ["approach", "fetch"]


vectors = st.fixed_dictionaries({
    "ball_x": st.floats(-100, 800), "heading": st.floats(-10, 10), "colour": st.sampled_from(COLOURS), "seen": st.booleans(),
    DIST.key: st.floats(0, 5), "done": st.booleans(), "failed": st.booleans()})


@pytest.fixture(scope="module")
def saved_pair(tmp_path_factory):
    original = approach(seed=3)
    library = Library(tmp_path_factory.mktemp("rt") / "lib.json")
    library.save(original)
    return original, library.load("approach")


@settings(max_examples=200, deadline=None, derandomize=True, database=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(vector=vectors, state=st.sampled_from((START, *APPROACH_STATES, "unused")))
def test_property_a_loaded_automaton_makes_every_transition_of_the_saved_one(saved_pair, vector, state):
    original, loaded = saved_pair
    assert loaded.transition(state, vector) == original.transition(state, vector)
    assert loaded.distribution(state, vector) == original.distribution(state, vector)


@settings(max_examples=25, deadline=None, derandomize=True, database=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 2**32 - 1), stateless=st.booleans(), queries=st.lists(vectors, min_size=1, max_size=5))
def test_property_round_trip_of_randomly_taught_automata(tmp_path, seed, stateless, queries):
    original = approach(seed=seed, stateless=stateless, max_depth=int(seed % 5) + 1)
    library = Library(tmp_path / f"rt-{seed}-{stateless}.json")
    library.save(original)
    loaded = library.load("approach")
    assert loaded.examples.examples == original.examples.examples
    assert loaded.learner.get_params() == original.learner.get_params()
    for vector in queries:
        for state in (START, *APPROACH_STATES):
            assert loaded.transition(state, vector) == original.transition(state, vector)


def test_a_loaded_hierarchy_runs_like_the_saved_one(lib):
    loaded = lib.load("fetch")
    go = loaded.states["go"]
    assert isinstance(go.behavior, Automaton) and go.bindings == {"thing": "$obj"}
    assert go.behavior.parameters == ("thing",)
    assert loaded.transition("go", {"seen": False, **IDLE}) == "halt"
    assert lib.load("fetch") is not loaded  # each load is a fresh instance


def test_saving_an_unregistered_behaviour_is_refused_and_leaves_the_file(lib):
    before = lib.path.read_text()
    auto = Automaton("custom", {"dance": ScriptedBehaviour("dance")})
    auto.examples.record(START, "dance", IDLE, time_s=0.0)
    with pytest.raises(LibraryError, match="unknown atomic behaviour 'dance'"):
        lib.save(auto.fit())
    assert lib.path.read_text() == before


def test_examples_recorded_from_a_world_reporting_numpy_scalars_can_be_saved(tmp_path):
    seen = boolean("seen")
    world = ScriptedWorld((seen, continuous("x")), {"seen": np.True_, "x": np.float32(0.25)})
    auto = Automaton("np", {"walk": WalkForward()}, [seen, continuous("x")])
    trainer = Trainer(auto, world)
    trainer.direct("walk")
    library = Library(tmp_path / "lib.json")
    library.save(auto.fit())
    assert library.load("np").examples.examples[0].features == {"seen": True, "x": 0.25, **IDLE}


def test_saving_replaces_an_entry_and_keeps_the_others(lib):
    lib.save(approach(seed=9))
    assert lib.names() == ["approach", "fetch"]
    assert lib.load("approach").examples.examples == approach(seed=9).examples.examples


def test_saving_into_a_corrupt_library_is_refused_and_leaves_it(lib):
    lib.path.write_text(lib.path.read_text()[:-40])
    before = lib.path.read_text()
    with pytest.raises(LibraryError, match="not a valid JSON document"):
        lib.save(trivial(WalkForward(), "walk2"))
    assert lib.path.read_text() == before


def test_delete_refuses_an_automaton_still_in_use(lib):
    with pytest.raises(LibraryError, match="used by"):
        lib.delete("approach")
    lib.delete("fetch")
    lib.delete("approach")
    assert lib.names() == []
    with pytest.raises(LibraryError, match="no automaton named 'x'"):
        lib.load("x")


def test_pruning_chosen_by_cross_validation_is_saved_with_each_tree(tmp_path):
    library = Library(tmp_path / "lib.json")
    auto = approach(ccp_alpha="cv")
    library.save(auto)
    entry = json.loads(library.path.read_text())["automata"]["approach"]
    assert entry["learner"]["ccp_alpha"] == "cv"
    assert {k: t["cv"] for k, t in entry["trees"].items()} == {k: t.cv_ for k, t in auto.learner.trees_.items()}
    loaded = library.load("approach")
    assert {k: t.cv_ for k, t in loaded.learner.trees_.items()} == {k: t.cv_ for k, t in auto.learner.trees_.items()}
    rng = np.random.default_rng(1)
    for _ in range(50):
        vector = random_vector(rng)
        assert all(loaded.transition(s, vector) == auto.transition(s, vector) for s in (START, *APPROACH_STATES))


def test_trivial_automata_round_trip(tmp_path):
    library = Library(tmp_path / "lib.json")
    library.save(trivial(WalkForward(), "walk2"))
    loaded = library.load("walk2")
    assert loaded.transition(START, IDLE) == "walk_forward"
    assert loaded.transition("walk_forward", {"done": True, "failed": False}) == "done"


# -- atomic and concurrent writes -------------------------------------------------------------
@pytest.mark.parametrize("victim", ["replace", "fsync", "dumps"])
def test_a_failing_write_leaves_the_previous_file_and_no_temporary(lib, monkeypatch, victim):
    before = lib.path.read_text()

    def boom(*args, **kwargs):
        raise OSError("disk on fire")

    if victim == "dumps":  # a serialiser bug: what would be written does not read back
        monkeypatch.setattr(hfa.library, "dumps", lambda *args, **kwargs: '{"format_version": 1, "automata": ')
        error = LibraryError
    else:
        monkeypatch.setattr(os, victim, boom)
        error = LibraryError  # naming the file: the command line shows one line, not a traceback
    with pytest.raises(error):
        lib.save(trivial(WalkForward(), "walk2"))
    monkeypatch.undo()
    assert lib.path.read_text() == before
    assert sorted(p.name for p in lib.path.parent.iterdir()) == ["lib.json", "lib.json.lock"]


CRASH = textwrap.dedent("""
    import os, signal, sys
    from hfa import trivial
    from hfa.behaviors import WalkForward
    from hfa.library import Library
    victim = sys.argv[2]
    def die(*args, **kwargs):
        os.kill(os.getpid(), signal.SIGKILL)
    if victim == "replace":
        os.replace = die
    else:
        os.fsync = die
    Library(sys.argv[1]).save(trivial(WalkForward(), "walk2"))
""")


@pytest.mark.parametrize("victim", ["replace", "fsync"])
def test_a_process_killed_while_saving_leaves_the_previous_file(lib, victim):
    before = lib.path.read_text()
    proc = subprocess.run([sys.executable, "-c", CRASH, str(lib.path), victim], capture_output=True, text=True, timeout=60)
    assert proc.returncode == -9, proc.stderr
    assert lib.path.read_text() == before
    assert lib.names() == ["approach", "fetch"]


SAVER = textwrap.dedent("""
    import sys
    from hfa import trivial
    from hfa.behaviors import TurnLeft, WalkForward
    from hfa.library import Library
    lib, who = Library(sys.argv[1]), sys.argv[2]
    for i in range(6):
        lib.save(trivial(WalkForward() if i % 2 else TurnLeft(), f"{who}{i}"))
""")


def test_two_processes_saving_to_one_library_keep_every_entry(lib):
    procs = [subprocess.Popen([sys.executable, "-c", SAVER, str(lib.path), who], stderr=subprocess.PIPE, text=True) for who in "pq"]
    for proc in procs:
        _, err = proc.communicate(timeout=120)
        assert proc.returncode == 0, err
    assert lib.names() == sorted(["approach", "fetch", *(f"{w}{i}" for w in "pq" for i in range(6))])


# -- refusing bad files -----------------------------------------------------------------------
def _doc(lib):
    return json.loads(lib.path.read_text())


def _set(doc, path, value):
    *parents, last = path
    node = doc
    for key in parents:
        node = node[key]
    node[last] = value
    return doc


A = ("automata", "approach")
TREE = (*A, "trees", START)
BAD = {
    "not JSON": (lambda text, doc: "{format_version: 1}", ["not a valid JSON document", "line 1"]),
    "truncated": (lambda text, doc: text[: len(text) // 2], ["not a valid JSON document"]),
    "empty": (lambda text, doc: "", ["not a valid JSON document"]),
    "top level list": (lambda text, doc: "[]", ["top level must be an object"]),
    "future version": (lambda text, doc: json.dumps(_set(doc, ("format_version",), 3)), ["format_version", "versions 1, 2", "says 3"]),
    "no version": (lambda text, doc: json.dumps({"automata": {}}), ["format_version", "has no format_version"]),
    "boolean version": (lambda text, doc: json.dumps(_set(doc, ("format_version",), True)), ["format_version", "says True"]),
    "float version": (lambda text, doc: json.dumps(_set(doc, ("format_version",), 1.0)), ["format_version", "says 1.0"]),
    "unknown top key": (lambda text, doc: json.dumps({**doc, "extra": 1}), ["unknown top-level keys ['extra']"]),
    "duplicate key": (lambda text, doc: text.replace('"format_version": 2', '"format_version": 2, "format_version": 2'),
                      ["duplicate key 'format_version'"]),
    "duplicate feature": (lambda text, doc: json.dumps(_set(doc, (*A, "features", 1), doc["automata"]["approach"]["features"][0])),
                          ["automata.approach", "unique"]),
    "unknown behaviour": (lambda text, doc: json.dumps(_set(doc, (*A, "states", "walk", "behavior"), {"atomic": "fly"})),
                          ["automata.approach", "states.walk.behavior", "unknown atomic behaviour 'fly'"]),
    "missing automaton": (lambda text, doc: json.dumps(_set(doc, (*A, "states", "walk", "behavior"), {"automaton": "ghost"})),
                          ["automata.approach", "no automaton named 'ghost'"]),
    "recursion": (lambda text, doc: json.dumps(_set(doc, (*A, "states", "walk", "behavior"), {"automaton": "fetch"})),
                  ["recursion refused", "approach -> fetch -> approach"]),
    "self recursion": (lambda text, doc: json.dumps(_set(doc, (*A, "states", "walk", "behavior"), {"automaton": "approach"})),
                       ["recursion refused", "approach -> approach"]),
    "wrong feature kind": (lambda text, doc: json.dumps(_set(doc, (*A, "features", 0, "kind"), "ordinal")),
                           ["automata.approach", "features[0]", "kind must be one of"]),
    "reserved state": (lambda text, doc: json.dumps(_set(doc, (*A, "states", "start"), {"behavior": {"atomic": "idle"}, "bindings": {}})),
                       ["automata.approach", "reserved"]),
    "unknown binding": (lambda text, doc: json.dumps(_set(doc, ("automata", "fetch", "states", "go", "bindings"), {"thing": "$obj", "speed": "fast"})),
                        ["automata.fetch", "unknown parameter 'speed'"]),
    "feature bound to a missing parameter": (
        lambda text, doc: json.dumps(_set(_set(_set(doc, (*A, "features", 4, "bindings"), {"to": "$nope"}),
                                               (*A, "examples"), []), (*A, "trees"), None)),
        ["automata.approach", "feature 'distance_to' binds 'to' to '$nope', not a parameter"]),
    "unbound state parameter": (lambda text, doc: json.dumps(_set(doc, ("automata", "fetch", "states", "go", "bindings"), {})),
                                ["automata.fetch", "states.go.bindings", "behaviour 'approach' has the parameters ['thing'], not bound"]),
    "unbound feature parameter": (lambda text, doc: json.dumps(_set(doc, (*A, "features", 4, "bindings"), {})),
                                  ["automata.approach", "features[4].bindings", "feature 'distance_to' has the parameters ['to']"]),
    "state without bindings": (lambda text, doc: json.dumps(_set(doc, (*A, "states", "walk"), {"behavior": {"atomic": "walk_forward"}})),
                               ["automata.approach", "states.walk.bindings: missing"]),
    "no world": (lambda text, doc: json.dumps({**doc, "automata": {k: {f: v for f, v in e.items() if f != "world"} for k, e in doc["automata"].items()}}),
                 ["automata.approach", "world: missing"]),
    "world not an id": (lambda text, doc: json.dumps(_set(doc, (*A, "world"), {"id": "toy", "params": {}})),
                        ["automata.approach", "world.id", "'toy'"]),
    "world parameter": (lambda text, doc: json.dumps(_set(doc, (*A, "world"), {"id": "hfa/Toy-v0", "params": {"drift": [1]}})),
                        ["automata.approach", "world.params.drift", "[1]"]),
    "learner key": (lambda text, doc: json.dumps(_set(doc, (*A, "learner", "depth"), 3)), ["automata.approach", "learner"]),
    "absurd depth": (lambda text, doc: json.dumps(_set(doc, (*A, "learner", "max_depth"), 10**6)), ["automata.approach", "max_depth"]),
    "example state": (lambda text, doc: json.dumps(_set(doc, (*A, "examples", 0, "next"), "fly")),
                      ["automata.approach", "examples[0]", "unknown state 'fly'"]),
    "example feature missing": (lambda text, doc: json.dumps(_set(doc, (*A, "examples", 2, "features"), {"ball_x": 1.0})),
                                ["automata.approach", "examples[2]", "missing"]),
    "example categorical": (lambda text, doc: json.dumps(_set(doc, (*A, "examples", 1, "features", "colour"), "pink")),
                            ["automata.approach", "examples[1]", "'colour'", "pink"]),
    "example wrong kind": (lambda text, doc: json.dumps(_set(doc, (*A, "examples", 1, "features", "ball_x"), "left")),
                           ["automata.approach", "examples[1]", "'ball_x'", "expected a number"]),
    "absurd time": (lambda text, doc: json.dumps(_set(doc, (*A, "examples", 0, "time_s"), 1e300)), ["examples[0]", "time_s"]),
    "negative directive": (lambda text, doc: json.dumps(_set(doc, (*A, "examples", 0, "directive"), -1)), ["examples[0]", "directive"]),
    "overflowing number": (lambda text, doc: json.dumps(doc).replace('"time_s": 0.0', '"time_s": 1e999', 1), ["examples[0]", "time_s"]),
    "huge integer": (lambda text, doc: json.dumps(doc).replace('"directive": 1', '"directive": 1' + "0" * 5000, 1),
                     ["examples[0]", "'directive'"]),
    "NaN": (lambda text, doc: json.dumps(doc).replace('"time_s": 0.0', '"time_s": NaN', 1), ["NaN is not a number JSON allows"]),
    "tree threshold": (lambda text, doc: json.dumps(_set(doc, (*TREE, "threshold", 0), 12345.5)).replace("12345.5", "1e999"),
                       ["trees.start", "threshold[0]=inf"]),
    "tree loop": (lambda text, doc: json.dumps(_set(doc, (*TREE, "left", 0), 0)), ["trees.start", "children must come after"]),
    "tree width": (lambda text, doc: json.dumps(_set(doc, (*TREE, "n_features"), 20)), ["trees.start", "does not fit"]),
    "tree features absurd": (lambda text, doc: json.dumps(_set(doc, (*TREE, "n_features"), 10**9)), ["trees.start", "n_features"]),
    "tree proba": (lambda text, doc: json.dumps(_set(doc, (*TREE, "proba", 0), [0.5] * 9)), ["trees.start", "proba[0]"]),
    "cv without cv": (lambda text, doc: json.dumps(_set(doc, (*TREE, "cv"), {"ccp_alpha": 0.1, "accuracy": 0.9})),
                      ["trees.start", "tree.cv: only a tree whose learner has ccp_alpha='cv'"]),
    "cv learner, tree without": (lambda text, doc: json.dumps(_set(doc, (*A, "learner", "ccp_alpha"), "cv")),
                                 ["automata.approach", "tree.cv: must be", "got None"]),
    "ccp_alpha word": (lambda text, doc: json.dumps(_set(doc, (*A, "learner", "ccp_alpha"), "auto")),
                       ["automata.approach", "ccp_alpha='auto' is out of range"]),
    "tree state": (lambda text, doc: json.dumps(_set(doc, (*A, "trees", "fly"), doc["automata"]["approach"]["trees"][START])),
                   ["trees.fly", "no such state"]),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_a_bad_file_is_refused_naming_the_file_the_place_and_the_reason(lib, case):
    corrupt, fragments = BAD[case]
    lib.path.write_text(corrupt(lib.path.read_text(), _doc(lib)))
    with pytest.raises(LibraryError) as info:
        lib.names()
    message = str(info.value)
    assert message.startswith(f"{lib.path}: ")
    for fragment in fragments:
        assert fragment in message, (fragment, message)


def test_a_file_that_is_not_text_is_refused(lib):
    lib.path.write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(LibraryError, match="cannot be read"):
        lib.load("fetch")


def test_a_deep_shared_hierarchy_is_validated_without_rebuilding_shared_parts(tmp_path):
    # 40 levels, each using the one below twice: rebuilding shared parts would take 2**40 builds.
    automata = {"level0": {"states": {"walk": {"behavior": {"atomic": "walk_forward"}}}}}
    for i in range(1, 40):
        automata[f"level{i}"] = {"states": {s: {"behavior": {"automaton": f"level{i - 1}"}} for s in ("one", "two")}}
    path = tmp_path / "deep.json"
    path.write_text(json.dumps(current(automata)))
    assert len(Library(path).names()) == 40
    top = Library(path).load("level39")
    assert isinstance(top.states["one"].behavior, Automaton)


def test_sampling_from_a_loaded_leaf_whose_probabilities_are_rounded(lib):
    doc = _doc(lib)
    entry = doc["automata"]["approach"]
    entry["learner"]["decision"] = "sample"
    entry["trees"] = {START: {"classes": ["left", "walk"], "n_features": 13, "feature": [0], "threshold": [0.0],
                              "left": [-1], "right": [-1], "proba": [[0.3333333, 0.6666666]]}}
    lib.path.write_text(json.dumps(doc))
    auto = lib.load("approach")
    assert {auto.transition(START, random_vector(np.random.default_rng(0))) for _ in range(50)} == {"left", "walk"}


# -- fuzzing: a mutated good file is loaded fully or refused with LibraryError -------------------
json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-3, 10**20) | st.floats(allow_nan=False, allow_infinity=False) | st.text(max_size=6)
    | st.sampled_from(["start", "done", "walk", "approach", "fetch", "$obj", "$thing", "continuous", "toroidal", "categorical"]),
    lambda children: st.lists(children, max_size=3) | st.dictionaries(st.text(max_size=6), children, max_size=3),
    max_leaves=6)


def _paths(node, prefix=()):
    yield prefix
    if isinstance(node, dict):
        for key, value in node.items():
            yield from _paths(value, (*prefix, key))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from _paths(value, (*prefix, i))


@pytest.fixture(scope="module")
def good_text(tmp_path_factory):
    library = Library(tmp_path_factory.mktemp("fuzz") / "lib.json")
    small = approach(seed=5, max_depth=2)
    small.examples.examples = small.examples.examples[:6]
    library.save(fetch(small.fit()))
    return library.path.read_text()


def _loads_fully_or_refuses(path, text):
    path.write_text(text)
    library = Library(path)
    try:
        names = library.names()
    except LibraryError as exc:
        assert str(exc).startswith(f"{path}: ")
        event("refused")
        return
    event("loaded")
    for name in names:
        auto = library.load(name)
        for e in auto.examples:
            auto.transition(e.state, e.features)


@pytest.mark.filterwarnings("ignore::hfa.errors.FormatMigrated")  # a mutation may make it version 1
@settings(max_examples=300, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(data=st.data())
def test_property_a_mutated_document_is_loaded_or_refused_with_library_error(good_text, tmp_path, data):
    doc = json.loads(good_text)
    paths = list(_paths(doc))
    for _ in range(data.draw(st.integers(1, 3))):
        path = data.draw(st.sampled_from(paths[1:]))
        *parents, last = path
        node = doc
        try:
            for key in parents:
                node = node[key]
            op = data.draw(st.sampled_from(["number", "value", "delete"]))
            if op == "number":  # numbers keep most documents valid, so trees and examples get exercised
                node[last] = data.draw(st.integers(-2, 20) | st.floats(-1e3, 1e3) | st.sampled_from([0.5, 1.0, 1e-300, 2**53]))
            elif op == "value":
                node[last] = data.draw(json_values)
            elif isinstance(node, dict):
                del node[last]
            else:
                node.pop(last)
        except (KeyError, IndexError, TypeError, AttributeError):
            continue  # an earlier mutation removed or replaced this place
    _loads_fully_or_refuses(tmp_path / "mutated.json", json.dumps(doc))


@settings(max_examples=300, deadline=None, derandomize=True, database=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_property_a_corrupted_text_is_loaded_or_refused_with_library_error(good_text, tmp_path, data):
    text = good_text
    for _ in range(data.draw(st.integers(1, 4))):
        at = data.draw(st.integers(0, len(text)))
        cut = data.draw(st.integers(0, 8))
        text = text[:at] + data.draw(st.text(alphabet='{}[]",:0123456789.-eE trufalsnNI\\', max_size=4)) + text[at + cut:]
    _loads_fully_or_refuses(tmp_path / "corrupted.json", text)


def test_recursion_is_refused_when_building_in_memory_too():
    a = approach()
    top = fetch(a)
    with pytest.raises(RecursionRefused, match="approach -> fetch -> approach"):
        a.add_state("loop", top)


@settings(max_examples=80, deadline=None, derandomize=True, database=None)
@given(data=st.data())
def test_property_library_graphs_with_a_cycle_are_always_refused(data):
    n = data.draw(st.integers(1, 6))
    edges = data.draw(st.sets(st.tuples(st.integers(0, n - 1), st.integers(0, n - 1)), max_size=12))
    cycle = data.draw(st.lists(st.integers(0, n - 1), min_size=1, max_size=n, unique=True))
    edges |= {(cycle[i], cycle[(i + 1) % len(cycle)]) for i in range(len(cycle))}
    automata = {}
    for i in range(n):
        states = {f"to{j}": {"behavior": {"automaton": f"a{j}"}} for (k, j) in sorted(edges) if k == i}
        automata[f"a{i}"] = {"states": states or {"walk": {"behavior": {"atomic": "walk_forward"}}}}
    with pytest.raises(LibraryError, match=r"recursion refused, cycle (a\d+)( -> a\d+)* -> \1$"):
        parse(json.dumps(current(automata)), "graph.json")


# -- lost updates (issue 14, item 1) ---------------------------------------------------------
RETRAIN = textwrap.dedent("""
    import sys
    from hfa import START
    from hfa.library import Library
    lib = Library(sys.argv[1])
    sub = lib.load("approach")
    sub.examples.record(START, "left", {"ball_x": 1.0, "heading": 0.5, "colour": "red", "seen": True, "distance_to(to=$thing)": 1.0,
                                        "done": False, "failed": False}, time_s=99.0)
    lib.save(sub.fit())
""")


def _retrain_in_another_process(lib):
    proc = subprocess.run([sys.executable, "-c", RETRAIN, str(lib.path)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr


def test_saving_a_hierarchy_keeps_a_sub_automaton_another_process_retrained_meanwhile(lib):
    top = lib.load("fetch")  # process A holds fetch, with approach inside
    _retrain_in_another_process(lib)  # process B retrains approach and saves it
    retrained = lib.entry("approach")
    top.examples.record("halt", "go", {"seen": True, **IDLE}, time_s=2.0)
    lib.save(top.fit())
    assert lib.entry("approach") == retrained
    assert len(lib.entry("fetch")["examples"]) == 6
    assert lib.load("fetch").states["go"].behavior.examples.examples[-1].time_s == 99.0


def test_saving_an_automaton_changed_here_and_in_another_process_is_refused_unless_asked(lib):
    mine = lib.load("approach")
    mine.examples.undo(1)
    _retrain_in_another_process(lib)
    theirs = lib.entry("approach")
    with pytest.raises(SaveConflict, match="'approach'.*changed in the file since this process read it"):
        lib.save(mine.fit())
    assert lib.entry("approach") == theirs
    lib.save(mine, overwrite=True)
    assert lib.entry("approach")["examples"] == mine.examples.to_list()


def test_a_sub_automaton_changed_here_and_in_another_process_is_refused_with_its_name(lib):
    top = lib.load("fetch")
    top.states["go"].behavior.examples.undo(1)
    _retrain_in_another_process(lib)
    with pytest.raises(SaveConflict, match="approach"):
        lib.save(top)


def test_saving_twice_from_one_process_is_no_conflict(lib):
    mine = lib.load("approach")
    for _ in range(2):
        mine.examples.undo(1)
        lib.save(mine.fit())
    assert lib.entry("approach")["examples"] == mine.examples.to_list()


def test_load_with_entry_gives_the_entry_the_automaton_was_built_from(lib):
    auto, entry = lib.load_with_entry("approach")
    assert entry == lib.entry("approach") and auto.examples.to_list() == entry["examples"]


# -- linear validation, depth, paths and side effects (issue 14, items 2, 5, 9, 10) -------------
def layered(n_automata, width=50, uses=3):
    """A library document of ``n_automata`` in layers of ``width``, each using ``uses`` of the layer below."""
    automata = {}
    for i in range(n_automata):
        layer, below = divmod(i, width)[0], []
        if layer:
            below = [f"a{(layer - 1) * width + (i + k) % width}" for k in range(uses)]
        states = {f"s{k}": {"behavior": {"automaton": b}} for k, b in enumerate(below)} or {"walk": {"behavior": {"atomic": "walk_forward"}}}
        automata[f"a{i}"] = {"states": states, "features": [{"name": "x", "kind": "continuous"}]}
    return current(automata)


def test_validating_a_thousand_automata_takes_under_a_second(tmp_path):
    import time
    path = tmp_path / "big.json"
    path.write_text(json.dumps(layered(1000)))
    t0 = time.process_time()
    assert len(Library(path).names()) == 1000
    assert time.process_time() - t0 < 1.0


def test_a_chain_deeper_than_the_limit_is_refused_without_recursion_error(tmp_path):
    automata = {f"a{i}": {"states": {"s": {"behavior": {"automaton": f"a{i + 1}"}}}} for i in range(999)}
    automata["a999"] = {"states": {"walk": {"behavior": {"atomic": "walk_forward"}}}}
    path = tmp_path / "chain.json"
    path.write_text(json.dumps(current(automata)))
    with pytest.raises(LibraryError, match=f"nested .* deep; at most {MAX_DEPTH} levels"):
        Library(path).names()


def test_a_chain_at_the_depth_limit_loads_and_runs(tmp_path):
    automata = {f"a{i}": {"states": {"s": {"behavior": {"automaton": f"a{i + 1}"}}},
                          "examples": [{"state": "start", "features": IDLE, "next": "s", "time_s": 0.0, "kind": "directive", "directive": 1}]}
                for i in range(MAX_DEPTH - 1)}
    automata[f"a{MAX_DEPTH - 1}"] = {"states": {"walk": {"behavior": {"atomic": "walk_forward"}}}}
    path = tmp_path / "chain.json"
    path.write_text(json.dumps(current(automata)))
    top = Library(path).load("a0")
    world = ScriptedWorld()
    top.start(world)
    for _ in range(3):
        top.pulse(world)


def test_saving_keeps_the_file_mode_and_writes_through_a_symbolic_link(lib, tmp_path):
    os.chmod(lib.path, 0o664)
    link = tmp_path / "link.json"
    link.symlink_to(lib.path)
    Library(link).save(trivial(WalkForward(), "walk2"))
    assert link.is_symlink() and "walk2" in lib.names()
    assert os.stat(lib.path).st_mode & 0o777 == 0o664


def test_a_temporary_file_left_by_a_killed_save_is_removed_by_the_next_save(lib):
    proc = subprocess.run([sys.executable, "-c", CRASH, str(lib.path), "replace"], capture_output=True, text=True, timeout=60)
    assert proc.returncode == -9
    assert len(list(lib.path.parent.glob(".lib.json.*.tmp"))) == 1
    lib.save(trivial(WalkForward(), "walk3"))
    assert sorted(p.name for p in lib.path.parent.iterdir()) == ["lib.json", "lib.json.lock"]


@pytest.mark.parametrize("name_length", [252, 255, 300])
def test_long_file_names_save_or_are_refused_with_library_error(tmp_path, name_length):
    path = tmp_path / ("n" * (name_length - 5) + ".json")
    if name_length <= 255:
        Library(path).save(trivial(WalkForward(), "walk"))
        assert Library(path).names() == ["walk"]
    else:
        with pytest.raises(LibraryError, match="longer than 255 bytes"):
            Library(path).save(trivial(WalkForward(), "walk"))
        with pytest.raises(LibraryError, match="cannot be read"):
            Library(path).names()


def test_a_folder_empty_or_nul_path_is_refused_with_library_error(tmp_path):
    with pytest.raises(LibraryError, match="is a folder"):
        Library(tmp_path).save(trivial(WalkForward(), "walk"))
    assert not (tmp_path.parent / (tmp_path.name + ".lock")).exists()
    for bad in ("", "a\0b"):
        with pytest.raises(LibraryError, match="not a usable path"):
            Library(bad)


def test_a_refusal_cuts_a_huge_value(tmp_path):
    path = tmp_path / "lib.json"
    name = "x" * 5_000_000
    path.write_text(json.dumps(current({"a": {"states": {"s": {"behavior": {"atomic": name}}}}})))
    with pytest.raises(LibraryError) as info:
        Library(path).names()
    assert len(str(info.value)) < 1000 and "5000000 characters" in str(info.value)
