"""Parameters, the cycle protocol, determinism and small learning tasks."""

import math

import numpy as np
import pytest
from sklearn.base import clone

from shaping import ClassifierSystem, MessageError, NotInitialised, ParameterError, encode_message
from shaping.chase import ChaseTask, RPChase


@pytest.mark.parametrize("name, value", [
    ("n_classifiers", 1), ("message_length", 70), ("bid_coefficient", 0.0), ("life_tax", 1.0),
    ("ga_trigger", "sometimes"), ("mutespec_threshold", -1.0), ("inhibition_threshold", 1.5),
    ("random_state", "seed"), ("share_reinforcement", 1), ("ga_n_replaced", 2.5),
])
def test_bad_parameter_is_named_with_its_value(name, value):
    lcs = ClassifierSystem(**{name: value})
    with pytest.raises(ParameterError, match=f"{name}={value!r}"):
        lcs.reset()


def test_inconsistent_parameters_are_refused():
    with pytest.raises(ParameterError, match="ga_n_replaced"):
        ClassifierSystem(n_classifiers=10, ga_n_replaced=6).reset()
    with pytest.raises(ParameterError, match="effector_length"):
        ClassifierSystem(message_length=6, effector_length=5).reset()
    with pytest.raises(ParameterError, match="internal_tag and effector_tag"):
        ClassifierSystem(internal_tag=2, effector_tag=2).reset()


def test_constructor_only_stores_and_clones():
    lcs = ClassifierSystem(n_classifiers=-5)  # no validation before reset
    assert clone(lcs).get_params()["n_classifiers"] == -5
    assert ClassifierSystem.lcs0().get_params()["ga_trigger"] == "period"


def test_cycle_protocol_errors():
    lcs = ClassifierSystem(random_state=0)
    with pytest.raises(NotInitialised):
        lcs.classifiers()
    lcs.act(0)  # the first act initialises
    with pytest.raises(MessageError, match="not closed"):
        lcs.act(0)
    lcs.learn(1.0)
    with pytest.raises(MessageError, match="no cycle is open"):
        lcs.learn(1.0)
    with pytest.raises(MessageError, match="6-bit"):
        lcs.act(64)
    with pytest.raises(MessageError, match="finite"):
        lcs.act(0)
        lcs.learn(math.nan)


def test_rules_must_fit_the_population():
    with pytest.raises(MessageError, match="2 rules"):
        ClassifierSystem(n_classifiers=3, ga_n_replaced=1).reset(rules=[("0" * 6, "0" * 6, "1" * 6)] * 2)
    with pytest.raises(MessageError, match="condition"):
        ClassifierSystem(n_classifiers=2, ga_n_replaced=1).reset(rules=[("0#2", "0" * 6, "1" * 6)] * 2)


def chase_run(seed: int, n_learn: int, n_test: int, **params) -> tuple[np.ndarray, ClassifierSystem]:
    lcs = ClassifierSystem(random_state=seed, **params).reset()
    world, trainer = ChaseTask(random_state=seed), RPChase()
    rewarded = []
    for t in range(n_learn + n_test):
        _, r = lcs.step(world.sense(), lambda c: trainer.cycle(world, c), learning=t < n_learn)
        rewarded.append(r > 0)
    return np.array(rewarded), lcs


def test_same_seed_same_run_and_different_seed_different_run():
    a, lcs_a = chase_run(11, 400, 0)
    b, lcs_b = chase_run(11, 400, 0)
    c, lcs_c = chase_run(12, 400, 0)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(lcs_a.strength_, lcs_b.strength_)
    assert lcs_a.classifiers() == lcs_b.classifiers()
    assert not np.array_equal(lcs_a.strength_, lcs_c.strength_)


def test_learns_chase_well_above_chance():
    """Table 4.2 protocol: 1,000 learning cycles, then a 1,000-cycle test with learning off.

    Averaged over five seeds: one run's P varies widely (0.79-0.99 for seeds 0-4; seed 5 gives
    0.34), so a single seed would test that seed's luck."""
    test_p = [chase_run(seed, 1000, 1000)[0][1000:].mean() for seed in range(5)]
    random_policy = 0.40  # a random motor command moves toward the light about 3 times in 8
    assert np.mean(test_p) > 0.8 > random_policy + 0.3


def test_learns_a_one_bit_stimulus_response_task():
    lcs = ClassifierSystem(n_classifiers=60, message_length=4, effector_length=1, ga_n_replaced=6,
                           random_state=5).reset()
    stimuli = np.random.default_rng(5).integers(0, 2, size=1500).tolist()
    rewarded = []
    for s in stimuli:
        _, r = lcs.step(encode_message(0, s, payload_length=1, message_length=4),
                        lambda a: 10.0 if a == s else -15.0)
        rewarded.append(r > 0)
    assert np.mean(rewarded[-500:]) > 0.75  # chance is 0.5; 500 cycles give a s.d. of 0.022


def test_to_dict_round_trip_through_json():
    import json

    _, lcs = chase_run(2, 300, 0)
    data = json.loads(json.dumps(lcs.to_dict()))
    copy = ClassifierSystem.from_dict(data)
    assert copy.classifiers() == lcs.classifiers()
    assert copy.get_params() == lcs.get_params()


@pytest.mark.parametrize("data, message", [
    ({"params": {}, "classifiers": []}, "format_version"),
    ({"format_version": 99, "params": {}, "classifiers": []}, "format_version=99"),
    ({"format_version": 1, "params": {"colour": 1}, "classifiers": []}, "colour"),
    ({"format_version": 1, "params": {"n_classifiers": 2, "ga_n_replaced": 1},
      "classifiers": [["000000", "000000", "101010", 1.0], ["000000"]]}, r"classifiers\[1\]"),
])
def test_from_dict_names_the_bad_key(data, message):
    with pytest.raises(MessageError, match=message):
        ClassifierSystem.from_dict(data)
