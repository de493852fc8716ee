"""Blame: the examples behind a wrong transition, and unlearning them."""

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from hfa import START, Automaton, TransitionLearner, blame, continuous
from hfa.testing import ScriptedBehaviour

IDLE = {"done": False, "failed": False}
X, Y = continuous("x"), continuous("y")


def taught(rows, *, stateless=False):
    auto = Automaton("b", {s: ScriptedBehaviour(s) for s in "abc"}, [X, Y], learner=TransitionLearner(stateless=stateless))
    for state, x, y, label in rows:
        auto.examples.record(state, label, {"x": x, "y": y, **IDLE}, time_s=0.0)
    return auto.fit()


def rule_with_typos():
    """From start: x < 1 -> a, else b; but two careless directives taught b at x = 0.3 and 0.35."""
    rows = [(START, x / 10, 0.0, "a") for x in range(0, 10, 2)] + [(START, 1 + x / 10, 0.0, "b") for x in range(0, 10, 2)]
    rows += [(START, 0.3, 0.05, "b"), (START, 0.35, 0.0, "b")]
    return taught(rows)


def test_blamed_examples_share_the_leaf_and_the_wrong_label_nearest_first():
    auto = rule_with_typos()
    case = {"x": 0.34, "y": 0.0, **IDLE}
    assert auto.transition(START, case) == "b"
    blamed = blame(auto.learner, auto.examples.examples, START, case, "b")
    tree, enc = auto.learner.tree_for(START), auto.encoder
    leaf = tree.leaf(enc.encode(case))
    assert blamed and all(e.state == START and e.next_state == "b" for e in blamed)
    assert all(tree.leaf(enc.encode(e.features)) == leaf for e in blamed)
    in_leaf = [e for e in auto.examples if e.state == START and e.next_state == "b" and tree.leaf(enc.encode(e.features)) == leaf]
    assert sorted(map(id, blamed)) == sorted(map(id, in_leaf))
    distances = [math.dist(enc.encode(case), enc.encode(e.features)) for e in blamed]
    assert distances == sorted(distances)
    assert blamed[0].features["x"] == 0.35


def test_removing_the_blamed_examples_and_adding_the_correction_fixes_the_case():
    auto = rule_with_typos()
    case = {"x": 0.34, "y": 0.0, **IDLE}
    auto.examples.remove(blame(auto.learner, auto.examples.examples, START, case, "b"))
    auto.examples.record(START, "a", case, time_s=9.0, correction=True)
    auto.fit()
    assert auto.transition(START, case) == "a"
    assert auto.transition(START, {"x": 1.5, "y": 0.0, **IDLE}) == "b"


def test_blame_in_a_state_without_a_tree_is_empty():
    auto = rule_with_typos()
    assert blame(auto.learner, auto.examples.examples, "c", {"x": 0.0, "y": 0.0, **IDLE}, "c") == []


def test_stateless_blame_looks_at_examples_of_every_state():
    auto = taught([("a", 0.0, 0.0, "b"), ("c", 0.1, 0.0, "b"), ("a", 5.0, 0.0, "c")], stateless=True)
    case = {"x": 0.05, "y": 0.0, **IDLE}
    blamed = blame(auto.learner, auto.examples.examples, START, case, auto.transition(START, case))
    assert {e.state for e in blamed} >= {"a", "c"}


coords = st.floats(min_value=-3, max_value=3, allow_nan=False)


@settings(max_examples=60, deadline=None, derandomize=True, database=None)
@given(rows=st.lists(st.tuples(st.sampled_from((START, "a")), coords, coords, st.sampled_from("abc")), min_size=1, max_size=25),
       case=st.tuples(coords, coords), correct=st.sampled_from("abc"))
def test_property_after_unlearning_the_blamed_examples_the_corrected_case_goes_right(rows, case, correct):
    auto = taught(rows)
    if auto.learner.tree_for(START) is None:
        return
    vector = {"x": case[0], "y": case[1], **IDLE}
    if any(e.features == vector for e in auto.examples):
        return  # an identical earlier example with a third label would make the leaf a tie
    chosen = auto.transition(START, vector)
    if chosen == correct:
        return
    blamed = blame(auto.learner, auto.examples.examples, START, vector, chosen)
    assert blamed, "the leaf that chose a state must hold an example labelled with it"
    auto.examples.remove(blamed)
    auto.examples.record(START, correct, vector, time_s=1.0, correction=True)
    auto.fit()
    assert auto.transition(START, vector) == correct
