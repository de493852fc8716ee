"""Matching against a naive string reference, and the match-set semantics of L80 and L351."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from shaping import ClassifierSystem, MessageList

EMPTY = np.zeros(0, dtype=np.int64)


def matches(condition: str, message: str) -> bool:
    """Naive reference: every symbol of the condition is # or equals the message bit."""
    return all(c == "#" or c == m for c, m in zip(condition, message, strict=True))


@st.composite
def populations(draw):
    k = draw(st.integers(3, 14))
    n = draw(st.integers(2, 12))
    ternary = st.text("01#", min_size=k, max_size=k)
    binary = st.text("01", min_size=k, max_size=k)
    rules = draw(st.lists(st.tuples(ternary, ternary, binary), min_size=n, max_size=n))
    messages = draw(st.lists(binary, min_size=1, max_size=4))
    return k, rules, messages


@settings(max_examples=150, deadline=None)
@given(populations())
def test_match_equals_naive_reference(case):
    k, rules, messages = case
    lcs = ClassifierSystem(n_classifiers=len(rules), message_length=k, effector_length=1, ga_n_replaced=1,
                           random_state=0).reset(rules=rules)
    values = np.array([int(m, 2) for m in messages], dtype=np.int64)
    match_set = lcs.match(MessageList(values, EMPTY, [], 0))
    expected = {i for i, (c1, c2, _) in enumerate(rules)
                if any(matches(c1, m) for m in messages) and any(matches(c2, m) for m in messages)}
    assert set(match_set.classifiers.tolist()) == expected
    effector = {i for i in expected if rules[i][2][:2] == "10"}
    assert set(match_set.effector.tolist()) == effector
    assert set(match_set.internal.tolist()) == expected - effector
    for j, m in enumerate(messages):
        for i, (c1, c2, _) in enumerate(rules):
            assert match_set.hits[j, i] == matches(c1, m)
            assert match_set.hits[j, len(rules) + i] == matches(c2, m)


def test_both_conditions_may_use_different_messages_or_the_same():
    rules = [("00####", "01####", "100000"),   # needs an environment and an internal message
             ("00##1#", "00####", "100000"),   # one message can satisfy both conditions
             ("11####", "00####", "100000")]   # first condition matched by nothing
    lcs = ClassifierSystem(n_classifiers=3, ga_n_replaced=1, random_state=0).reset(rules=rules)
    env = np.array([0b000010], dtype=np.int64)
    alone = lcs.match(MessageList(env, EMPTY, [], 0))
    assert alone.classifiers.tolist() == [1]
    with_internal = lcs.match(MessageList(env, np.array([0b010000]), [[2]], 1))
    assert with_internal.classifiers.tolist() == [0, 1]


def test_classifier_of_nine_bit_messages_has_27_symbols():
    lcs = ClassifierSystem(message_length=9, random_state=0).reset()
    c1, c2, action, _ = lcs.classifiers()[0]
    assert len(c1 + c2 + action) == 27
    assert set(action) <= {"0", "1"}


def test_inhibited_classifiers_are_not_matched():
    rules = [("00####", "00####", "101010")] * 4
    lcs = ClassifierSystem(n_classifiers=4, ga_n_replaced=1, inhibition_threshold=0.3, random_state=0).reset(rules=rules)
    lcs.strength_[:] = [100.0, 100.0, 100.0, 10.0]  # 10 < 0.3 * mean(77.5)
    active = lcs.inhibition()
    assert active.tolist() == [True, True, True, False]
    match_set = lcs.match(MessageList(np.array([0]), EMPTY, [], 0), active)
    assert match_set.classifiers.tolist() == [0, 1, 2]


def test_inhibited_effectors_stand_in_when_no_active_one_matches():
    rules = [("00####", "00####", "101010"),  # weak effector: inhibited
             ("00####", "00####", "010000"),  # strong internal classifier
             ("11####", "11####", "100101")]  # strong effector that does not match
    lcs = ClassifierSystem(n_classifiers=3, ga_n_replaced=1, inhibition_threshold=0.3, random_state=0).reset(rules=rules)
    lcs.strength_[:] = [1.0, 100.0, 100.0]
    assert lcs.inhibition().tolist() == [False, True, True]
    assert lcs.act(0) == 0b1010
    assert lcs.winners_[0].tolist() == [0]


@pytest.mark.parametrize("feedback", [True, False])
def test_effector_messages_are_matched_next_cycle_only_when_asked(feedback):
    # every rule answers the sensor message; the "10####" conditions are matched only by an effector message
    rules = [("00####", "00####", "101111")] * 3 + [("00####", "10####", "100101")] * 3
    lcs = ClassifierSystem(n_classifiers=6, ga_n_replaced=1, match_effector_messages=feedback, random_state=0).reset(rules=rules)
    assert lcs.act(0b000100) == 0b1111  # first cycle: no MLEFF yet, only the first three rules match
    lcs.learn(None)
    lcs.act(0b000100)
    assert lcs.message_list_.messages == ([0b000100, 0b101111] if feedback else [0b000100])
    assert len(lcs.match_set_) == (6 if feedback else 3)


def test_cached_matches_follow_rewritten_classifiers():
    """Covers and mutespec patch the cached per-message matches, the GA empties the cache: after a
    learning run every message must still match as the naive reference says."""
    from shaping.chase import ChaseTask, RPChase

    lcs = ClassifierSystem(n_classifiers=40, ga_n_replaced=4, energy_window=10, random_state=1).reset()
    world, trainer = ChaseTask(random_state=1), RPChase()
    for _ in range(600):
        lcs.step([world.sense(), world.sense() ^ 0b000100], lambda a: trainer.cycle(world, a))
    assert lcs.n_mutespec_ > 0 and lcs.n_covered_ > 0 and lcs.ga_cycles_
    rules = [r[:3] for r in lcs.classifiers()]
    for value in range(64):
        m = format(value, "06b")
        match_set = lcs.match(MessageList([value], EMPTY, [], 0))
        expected = {i for i, (c1, c2, _) in enumerate(rules) if matches(c1, m) and matches(c2, m)}
        assert set(match_set.classifiers.tolist()) == expected
