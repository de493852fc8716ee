"""Bucket brigade accounting (bids, payments to suppliers), reinforcement and life tax."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from shaping import ClassifierSystem, message_string

QUIET = dict(life_tax=0.0, ga_trigger="period", ga_period=10**9, cover_effector_probability=0.0,
             mutespec_threshold=None, inhibition_threshold=None)


def matches(condition: str, message: str) -> bool:
    return all(c == "#" or c == m for c, m in zip(condition, message, strict=True))


def expected_deltas(lcs: ClassifierSystem) -> tuple[np.ndarray, float]:
    """Naive bucket brigade of the open cycle: per-classifier strength change and the amount lost
    to environment messages."""
    rules = lcs.classifiers()
    k = lcs.message_length
    ml = lcs.message_list_
    messages = [message_string(v, k) for v in ml.values.tolist()]
    n_env = len(ml.environment)
    delta = np.zeros(lcs.n_classifiers)
    lost = 0.0
    for w in np.concatenate(lcs.winners_).tolist():
        c1, c2, _, strength = rules[w]
        bid = lcs.bid_coefficient * max(strength, 0.0)
        delta[w] -= bid
        matching = [j for j, m in enumerate(messages) if matches(c1, m) or matches(c2, m)]
        for j in matching:
            share = bid / len(matching)
            posters = [] if j < n_env else ml.posters[j - n_env]
            if not posters:  # environment messages, or posters replaced by a cover this cycle
                lost += share
            else:
                for p in posters:
                    delta[p] += share / len(posters)
    return delta, lost


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10**6), stimuli=st.lists(st.integers(0, 3), min_size=3, max_size=12),
       capacity=st.integers(1, 3))
def test_bucket_brigade_pays_suppliers_and_conserves_energy(seed, stimuli, capacity):
    lcs = ClassifierSystem(n_classifiers=40, ga_n_replaced=2, message_list_length=capacity, hash_probability=0.6,
                           effector_fraction=0.5, random_state=seed, **QUIET).reset()
    for s in stimuli:
        lcs.act(s << 2)  # tag 00, two payload bits, two padding bits
        before = lcs.strength_.copy()
        delta, lost = expected_deltas(lcs)
        lcs.learn(0.0)
        np.testing.assert_allclose(lcs.strength_ - before, delta, atol=1e-9)
        assert lcs.strength_.sum() == pytest.approx(before.sum() - lost, abs=1e-9)


def test_reinforcement_is_split_among_the_classifiers_that_selected_the_action():
    rules = [("00####", "00####", "101010")] * 3 + [("11####", "11####", "010000")]
    lcs = ClassifierSystem(n_classifiers=4, ga_n_replaced=1, random_state=0, **QUIET).reset(rules=rules)
    action = lcs.act(0)
    assert action == 0b1010
    before = lcs.strength_.copy()
    lcs.learn(30.0)
    bid = 0.1 * 100.0
    np.testing.assert_allclose(lcs.strength_ - before, [10.0 - bid] * 3 + [0.0])
    copy = ClassifierSystem(n_classifiers=4, ga_n_replaced=1, random_state=0, share_reinforcement=False,
                            **QUIET).reset(rules=rules)
    copy.act(0)
    copy.learn(30.0)
    np.testing.assert_allclose(copy.strength_[:3], 100.0 - bid + 30.0)


def test_life_tax_shrinks_unused_classifiers_geometrically():
    rules = [("00####", "00####", "101010"), ("11####", "11####", "100000")]
    params = {**QUIET, "life_tax": 0.01}
    lcs = ClassifierSystem(n_classifiers=2, ga_n_replaced=1, random_state=0, **params).reset(rules=rules)
    for _ in range(10):
        lcs.act(0)
        lcs.learn(0.0)
    assert lcs.strength_[1] == pytest.approx(100.0 * 0.99**10)


def test_frozen_cycle_changes_no_strength():
    lcs = ClassifierSystem(random_state=3).reset()
    before = lcs.strength_.copy()
    for s in range(8):
        lcs.act((s % 4) << 2)
        lcs.learn(None)
    np.testing.assert_array_equal(lcs.strength_, before)


def test_specificity_exponent_scales_bids_by_specificity():
    rules = [("000000", "000000", "101010"), ("00####", "######", "101010")]  # specificity 1 and 1/6
    lcs = ClassifierSystem(n_classifiers=2, ga_n_replaced=1, bid_specificity_exponent=1.0, random_state=0,
                           **QUIET).reset(rules=rules)
    lcs.act(0)
    before = lcs.strength_.copy()
    lcs.learn(0.0)
    np.testing.assert_allclose(before - lcs.strength_, [0.1 * 100.0 * 1.0, 0.1 * 100.0 * 2 / 12])
