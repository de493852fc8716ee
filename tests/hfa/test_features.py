"""Feature declarations, vector validation, and the encodings the trees split on."""

import math

import numpy as np
import pytest

from hfa import START, Automaton, Feature, boolean, categorical, continuous, toroidal
from hfa.errors import FeatureError
from hfa.features import check_vector
from hfa.learners import Encoder, TransitionLearner
from hfa.testing import ScriptedBehaviour

IDLE = {"done": False, "failed": False}


def test_the_three_kinds_and_booleans():
    assert boolean("seen") == Feature("seen", "categorical", values=(False, True))
    assert categorical("colour", ["red", "green"]).values == ("red", "green")
    assert continuous("x").kind == "continuous"
    angle = toroidal("angle", math.tau)
    assert (angle.kind, angle.period) == ("toroidal", math.tau)


@pytest.mark.parametrize("make, message", [
    (lambda: Feature("", "continuous"), "non-empty string"),
    (lambda: Feature("x", "ordinal"), "kind must be one of"),
    (lambda: categorical("c", []), "distinct and non-empty"),
    (lambda: categorical("c", ["a", "a"]), "distinct and non-empty"),
    (lambda: toroidal("t", 0), "positive finite"),
    (lambda: toroidal("t", -1), "positive finite"),
    (lambda: toroidal("t", float("nan")), "positive finite"),
    (lambda: toroidal("t", float("inf")), "positive finite"),
    (lambda: Feature("x", "continuous", values=(1, 2)), "only categorical"),
    (lambda: Feature("x", "continuous", period=1.0), "only toroidal"),
])
def test_bad_declarations_are_refused(make, message):
    with pytest.raises(FeatureError, match=message):
        make()


def test_round_trip_through_dicts_and_unknown_keys_refused():
    for f in (boolean("b"), categorical("c", ["x", "y"]), continuous("d", parameters=("to",)), toroidal("t", 360.0)):
        assert Feature.from_dict(f.to_dict()) == f
    with pytest.raises(FeatureError, match="unknown keys"):
        Feature.from_dict({"name": "x", "kind": "continuous", "unit": "m"})
    with pytest.raises(FeatureError, match="must be an object"):
        Feature.from_dict(["x"])


FEATURES = (continuous("x"), toroidal("angle", math.tau), categorical("colour", ("red", "green", "blue")), boolean("seen"))
GOOD = {"x": 1.5, "angle": 6.0, "colour": "green", "seen": True}


def test_a_good_vector_passes():
    check_vector(FEATURES, GOOD)


@pytest.mark.parametrize("change, message", [
    ({"x": None}, "expected a number"),
    ({"x": "1.5"}, "expected a number"),
    ({"x": True}, "expected a number"),
    ({"x": float("nan")}, "'x': value nan is not finite"),
    ({"angle": float("inf")}, "'angle': value inf is not finite"),
    ({"colour": "purple"}, "'colour': value 'purple' is not one of"),
    ({"colour": float("nan")}, "'colour'"),
    ({"seen": "yes"}, "'seen': value 'yes' is not one of"),
    ({"seen": 2}, "'seen'"),
])
def test_bad_values_are_refused_naming_the_feature(change, message):
    with pytest.raises(FeatureError, match=message):
        check_vector(FEATURES, {**GOOD, **change})


def test_numpy_scalars_are_accepted_as_plain_values():
    plain = check_vector(FEATURES, {"x": np.float32(1.5), "angle": np.int64(6), "colour": np.str_("green"), "seen": np.True_})
    assert plain == {"x": 1.5, "angle": 6.0, "colour": "green", "seen": True}
    assert [type(v) for v in plain.values()] == [float, int, str, bool]
    with pytest.raises(FeatureError, match="expected a number"):
        check_vector(FEATURES, {**GOOD, "x": np.True_})


def test_missing_and_extra_features_are_named():
    vector = {k: v for k, v in GOOD.items() if k != "angle"}
    with pytest.raises(FeatureError, match=r"missing \['angle'\], extra \[\]"):
        check_vector(FEATURES, vector)
    with pytest.raises(FeatureError, match=r"missing \[\], extra \['y'\]"):
        check_vector(FEATURES, {**GOOD, "y": 0.0})


def test_the_encoder_columns():
    enc = Encoder([(f.name, f) for f in FEATURES])
    assert enc.column_names == ("x", "sin(angle)", "cos(angle)", "colour=='red'", "colour=='green'", "colour=='blue'",
                                "seen==False", "seen==True")
    row = enc.encode(GOOD)
    assert row[0] == 1.5 and row[1:3] == pytest.approx([math.sin(6.0), math.cos(6.0)])
    assert row[3:] == [0.0, 1.0, 0.0, 0.0, 1.0]
    degrees = Encoder([("a", toroidal("a", 360.0))])
    assert degrees.encode({"a": 90.0}) == pytest.approx([1.0, 0.0], abs=1e-12)


def fitted(features, rows, *, max_depth=None):
    """An automaton learned from ``(vector, next_state)`` rows in the start state."""
    auto = Automaton("f", {"A": ScriptedBehaviour("A"), "B": ScriptedBehaviour("B")}, features,
                     learner=TransitionLearner(max_depth=max_depth))
    for vector, label in rows:
        auto.examples.record(START, label, {**IDLE, **vector}, time_s=0.0)
    return auto.fit()


def test_a_toroidal_rule_splits_across_the_wrap():
    # "angle within ±0.3 rad of 0 -> A, else B", taught with angles on both sides of the wrap.
    near = [0.02, 0.1, 0.2, 0.28, math.tau - 0.02, math.tau - 0.1, math.tau - 0.2, math.tau - 0.28]
    far = [0.35, 0.5, 1.0, 2.0, 3.0, 4.0, 5.0, math.tau - 0.5, math.tau - 0.35]
    auto = fitted([toroidal("angle", math.tau)], [({"angle": a}, "A") for a in near] + [({"angle": a}, "B") for a in far])
    for a in (0.0, 0.15, 0.25, math.tau - 0.05, math.tau - 0.25, -0.1, math.tau + 0.1):
        assert auto.transition(START, {"angle": a, **IDLE}) == "A", a
    for a in (0.45, 1.5, math.pi, 4.5, math.tau - 0.45):
        assert auto.transition(START, {"angle": a, **IDLE}) == "B", a


def test_a_categorical_feature_is_not_treated_as_ordered():
    # green sits between red and blue in declaration order; one split must still isolate it.
    colour = categorical("colour", ("red", "green", "blue"))
    rows = [({"colour": "red"}, "A"), ({"colour": "blue"}, "A"), ({"colour": "green"}, "B")] * 3
    auto = fitted([colour], rows, max_depth=1)
    assert [auto.transition(START, {"colour": c, **IDLE}) for c in ("red", "green", "blue")] == ["A", "B", "A"]


def test_the_automatic_done_and_failed_features_are_learnable():
    auto = fitted([], [({"done": True}, "A"), ({"failed": True}, "B")])
    assert auto.transition(START, {"done": True, "failed": False}) == "A"
    assert auto.transition(START, {"done": False, "failed": True}) == "B"


def test_what_validates_runs_a_tiny_period_and_huge_values_are_refused_up_front():
    from hfa.features import MAX_MAGNITUDE, PERIOD_RANGE
    with pytest.raises(FeatureError, match="toroidal period"):
        toroidal("t", 5e-324)
    with pytest.raises(FeatureError, match="toroidal period"):
        Feature("t", "toroidal", period=10**400)
    with pytest.raises(FeatureError, match="magnitude"):
        continuous("x").check(10**400)
    with pytest.raises(FeatureError, match="categorical values must be"):
        Feature("c", "categorical", values=([1],))
    # the extremes that are allowed encode to finite numbers, so fit and pulse run

    row = Encoder([("t", toroidal("t", PERIOD_RANGE[0]))]).encode({"t": MAX_MAGNITUDE})
    assert all(math.isfinite(v) for v in row)
