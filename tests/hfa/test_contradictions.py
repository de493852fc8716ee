"""Contradictions: examples a tree cannot tell apart that name different next states."""

import json

from hfa import START, Automaton, continuous, categorical
from hfa.learners import Example, contradictions
from hfa.testing import ScriptedBehaviour

IDLE = {"done": False, "failed": False}
X, SEEN = continuous("x"), categorical("seen", (False, True))


def automaton(rows):
    """``rows``: (state, x, seen, next state), one directive each, recorded in order at t = 1, 2, ..."""
    auto = Automaton("c", {s: ScriptedBehaviour(s) for s in "abc"}, [X, SEEN])
    auto.examples.examples = [Example(state, {"x": x, "seen": seen, **IDLE}, label, float(i + 1), "directive", i + 1)
                              for i, (state, x, seen, label) in enumerate(rows)]
    return auto


def found(auto, **kwargs):
    return contradictions(auto.examples.examples, auto.encoder, **kwargs)


def test_same_features_different_labels_in_one_state_are_one_group_with_who_said_what_when():
    auto = automaton([("a", 0.5, True, "b"), ("a", 0.5, True, "b"), ("a", 0.5, True, "c"), ("a", 0.5, False, "c"),
                      ("b", 0.5, True, "c"), ("a", 0.7, True, "c")])
    (group,) = found(auto)
    assert group.state == "a" and group.features == {"x": 0.5, "seen": True, **IDLE}
    assert {label: [e.directive for e in es] for label, es in group.labels.items()} == {"b": [1, 2], "c": [3]}
    assert list(group.labels) == ["b", "c"]  # the majority first: the outvoted label is the likely slip
    assert json.loads(json.dumps(group.to_dict()))["labels"]["c"] == [{"time_s": 3.0, "kind": "directive", "directive": 3}]
    assert group.text() == ("in a with x=0.5, seen=True: b x2 (directive 1 at 1.0 s, directive 2 at 2.0 s); "
                            "c x1 (directive 3 at 3.0 s)")


def test_values_a_float32_split_cannot_separate_contradict_and_others_do_not():
    assert len(found(automaton([("a", 0.1, True, "b"), ("a", 0.1 + 1e-12, True, "c")]))) == 1
    assert found(automaton([("a", 0.1, True, "b"), ("a", 0.1001, True, "c")])) == []
    assert len(found(automaton([("a", 0.0, True, "b"), ("a", -0.0, True, "c")]))) == 1


def test_stateless_groups_across_states_and_the_newest_group_comes_first():
    auto = automaton([("a", 0.2, True, "b"), ("b", 0.2, True, "c"), ("a", 0.9, True, "b"), ("a", 0.9, True, "c")])
    assert [g.state for g in found(auto)] == ["a"]
    assert [(g.state, g.features["x"]) for g in found(auto, stateless=True)] == [("*", 0.9), ("*", 0.2)]


def test_agreeing_duplicates_and_the_empty_set_are_no_contradiction():
    assert found(automaton([(START, 0.5, True, "a")] * 3)) == []
    assert found(automaton([])) == []
