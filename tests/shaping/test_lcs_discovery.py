"""Rule discovery: the GA, the cover detector and cover effector, mutespec, the energy trigger."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from shaping import ClassifierSystem, MessageList, is_steady_state

EMPTY = np.zeros(0, dtype=np.int64)


def matches(condition: str, message: str) -> bool:
    return all(c == "#" or c == m for c, m in zip(condition, message, strict=True))


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10**6), m=st.integers(1, 10))
def test_ga_replaces_the_m_weakest_with_crossovers_of_the_m_strongest(seed, m):
    n = 24
    lcs = ClassifierSystem(n_classifiers=n, ga_n_replaced=m, mutation_probability=0.0, random_state=seed).reset()
    lcs.strength_[:] = np.random.default_rng(seed).permutation(n) + 1.0  # distinct strengths
    before = lcs.classifiers()
    order = np.argsort(lcs.strength_)
    weakest, strongest = set(order[:m].tolist()), order[-m:].tolist()
    parent_genomes = ["".join(before[i][:3]) for i in strongest]
    lcs.ga()
    after = lcs.classifiers()
    assert len(after) == n
    for i in range(n):
        if i not in weakest:
            assert after[i] == before[i]
            continue
        child = "".join(after[i][:3])
        # one-point crossover: a prefix of one strong parent and the suffix of another (or a copy)
        assert any(child[:cut] == a[:cut] and child[cut:] == b[cut:]
                   for a in parent_genomes for b in parent_genomes for cut in range(len(child) + 1))
    assert lcs.ga_cycles_ == [0]


def test_ga_offspring_strength_is_the_parents_mean():
    lcs = ClassifierSystem(n_classifiers=10, ga_n_replaced=2, random_state=1).reset()
    lcs.strength_[:] = np.arange(10.0)
    lcs.ga()
    assert sorted(lcs.strength_[:2].tolist()) == [8.5, 8.5]


def test_mutation_changes_symbols_within_their_alphabets():
    lcs = ClassifierSystem(n_classifiers=40, ga_n_replaced=20, mutation_probability=1.0, crossover_probability=0.0,
                           random_state=2).reset()
    lcs.strength_[:] = np.arange(40.0)
    before = lcs.classifiers()
    lcs.ga()
    for i in range(20):
        c1, c2, action, _ = lcs.classifiers()[i]
        assert set(c1 + c2) <= set("01#") and set(action) <= set("01")
    # with Pm = 1 every symbol of every child differs from its parent's
    parents = {"".join(r[:3]) for r in before[20:]}
    for i in range(20):
        child = "".join(lcs.classifiers()[i][:3])
        assert any(all(x != y for x, y in zip(child, p)) for p in parents)


def test_cover_detector_creates_a_classifier_matching_the_environment():
    rules = [("11####", "11####", "101010")] * 5  # nothing matches a 00-tagged message
    lcs = ClassifierSystem(n_classifiers=5, ga_n_replaced=1, random_state=0).reset(rules=rules)
    lcs.act(0b000100)
    assert lcs.n_covered_ == 1
    (new,) = [i for i, r in enumerate(lcs.classifiers()) if r[0] != "11####" or r[1] != "11####"]
    c1, c2, _, _ = lcs.classifiers()[new]
    assert matches(c1, "000100") and matches(c2, "000100")
    assert new in lcs.match_set_.classifiers


def test_cover_detector_does_not_fire_when_the_environment_is_matched():
    rules = [("00####", "00####", "101010")] * 5
    lcs = ClassifierSystem(n_classifiers=5, ga_n_replaced=1, random_state=0).reset(rules=rules)
    lcs.act(0b000100)
    assert lcs.n_covered_ == 0


def test_a_frozen_cycle_runs_no_cover_detector():
    rules = [("11####", "11####", "101010")] * 5  # nothing matches a 00-tagged message
    lcs = ClassifierSystem(n_classifiers=5, ga_n_replaced=1, random_state=0).reset(rules=rules)
    before = lcs.classifiers()
    action, _ = lcs.step(0b000100, lambda command: 10.0, learning=False)
    assert action is None and lcs.n_covered_ == 0 and lcs.classifiers() == before
    lcs.step(0b000100, lambda command: 10.0)  # learning again: the cover detector answers the stimulus
    assert lcs.n_covered_ == 1


def test_cover_effector_creates_a_producer_of_a_missing_action():
    rules = [("00####", "00####", "101010")] * 5
    lcs = ClassifierSystem(n_classifiers=5, ga_n_replaced=1, cover_effector_probability=1.0,
                           random_state=0).reset(rules=rules)
    row = lcs.cover_effector()
    action = lcs.classifiers()[row][2]
    assert action[:2] == "10" and action[2:] != "1010"


def test_cover_effector_is_idle_when_every_action_has_a_producer():
    rules = [("00####", "00####", "10" + format(c, "04b")) for c in range(16)]
    lcs = ClassifierSystem(n_classifiers=16, ga_n_replaced=1, cover_effector_probability=1.0,
                           random_state=0).reset(rules=rules)
    assert lcs.cover_effector() is None


def test_mutespec_splits_the_hash_of_an_oscillating_classifier():
    rules = [("00#000", "00#000", "101010"),  # oscillates: its reward depends on the # bit
             ("001000", "001000", "100101"),  # steady reward
             ("000000", "000000", "100110")] + [("111111", "111111", "010000")] * 5
    lcs = ClassifierSystem(n_classifiers=8, ga_n_replaced=1, random_state=0).reset(rules=rules)
    lcs.strength_[3:] = [1.0, 2.0, 3.0, 50.0, 60.0]
    for t in range(12):
        lcs.reinforce(10.0 if t % 2 else -15.0, np.array([0]))
        lcs.reinforce(10.0, np.array([1]))
    assert lcs.mutespec() == 0
    after = lcs.classifiers()
    assert after[0][:3] == rules[0]  # the parent stays
    children = sorted(after[i][:2] for i in (3, 4))  # the two weakest were replaced
    assert children in ([("000000", "00#000"), ("001000", "00#000")], [("00#000", "000000"), ("00#000", "001000")])
    assert lcs.strength_[3] == lcs.strength_[4] == lcs.strength_[0]
    assert lcs.mutespec() is None  # the parent's statistics restart


def test_mutespec_ignores_steady_classifiers():
    rules = [("00#000", "00#000", "101010")] * 2 + [("111111", "111111", "010000")] * 2
    lcs = ClassifierSystem(n_classifiers=4, ga_n_replaced=1, random_state=0).reset(rules=rules)
    for _ in range(12):
        lcs.reinforce(10.0, np.array([0, 1]))
    assert lcs.mutespec() is None


@pytest.mark.parametrize("trace, expected", [
    (list(range(100)), False),                       # rising energy
    (list(range(100, 0, -1)), False),                # falling
    ([5.0 + (t % 3) for t in range(100)], True),     # flat within the band
    ([5.0] * 50 + [5.0, 9.0] * 25, False),           # recent values leave the older band
    ([1.0] * 99, False),                             # fewer than 2k values
])
def test_energy_steady_state(trace, expected):
    assert is_steady_state(trace, 50) is expected


def test_energy_trigger_calls_the_ga_after_two_windows_of_flat_energy():
    rules = [("00####", "00####", "101010")] * 20  # all propose the same action, matched by MLENV only
    lcs = ClassifierSystem(n_classifiers=20, ga_n_replaced=2, energy_window=5, life_tax=0.0,
                           cover_effector_probability=0.0, random_state=0).reset(rules=rules)
    for _ in range(12):
        lcs.act(0)
        lcs.learn(200.0)  # each of the 20 pays a bid of 10 and receives 200 / 20: energy stays flat
    assert lcs.ga_cycles_[0] == 10  # the first cycle with 2k energies on record


def test_energy_trigger_waits_while_energy_falls():
    rules = [("00####", "00####", "101010")] * 20
    lcs = ClassifierSystem(n_classifiers=20, ga_n_replaced=2, energy_window=5, life_tax=0.0,
                           cover_effector_probability=0.0, random_state=0).reset(rules=rules)
    for _ in range(40):
        lcs.act(0)
        lcs.learn(0.0)  # bids are lost to the environment: energy falls every cycle
    assert lcs.ga_cycles_ == []


def test_lcs0_calls_the_ga_every_q_cycles():
    lcs = ClassifierSystem.lcs0(n_classifiers=30, ga_n_replaced=3, ga_period=7, random_state=0).reset()
    for t in range(30):
        lcs.act((t % 4) << 2)
        lcs.learn(1.0)
    assert lcs.ga_cycles_ == [7, 14, 21, 28]  # cycles completed when the GA ran


def test_ga_max_period_caps_the_wait_for_a_steady_state():
    rules = [("00####", "00####", "101010")] * 20
    lcs = ClassifierSystem(n_classifiers=20, ga_n_replaced=2, energy_window=50, ga_max_period=7, life_tax=0.0,
                           cover_effector_probability=0.0, random_state=0).reset(rules=rules)
    for _ in range(15):
        lcs.act(0)
        lcs.learn(0.0)  # energy falls: never steady, the cap decides
    assert lcs.ga_cycles_ == [7, 14]
