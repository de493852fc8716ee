"""Examples by the paper's rule, undo, per-state and stateless trees, settings, decisions."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hfa import START, Automaton, ExampleSet, Trainer, TransitionLearner, categorical, continuous
from hfa.errors import Error, NotFitted
from hfa.learners import Encoder, Example, TransitionTree
from hfa.testing import ScriptedBehaviour, ScriptedWorld

IDLE = {"done": False, "failed": False}
X = continuous("x")


def vec(x):
    return {"x": x, **IDLE}


def test_a_directive_to_a_new_behaviour_stores_the_transition_and_the_default():
    ex = ExampleSet()
    added = ex.record("a", "b", vec(0.5), time_s=2.5)
    assert added == [Example("a", vec(0.5), "b", 2.5, "directive", 1), Example("b", vec(0.5), "b", 2.5, "default", 1)]
    assert ex.record("b", "b", vec(0.7), time_s=3.0) == []
    assert ex.record("b", "a", vec(0.9), time_s=4.0, correction=True)[0].kind == "correction"
    assert [e.directive for e in ex] == [1, 1, 2, 2] and len(ex) == 4
    assert ex.states() == {"a", "b"}


def test_recorded_features_are_a_copy():
    features = vec(0.5)
    ex = ExampleSet()
    ex.record("a", "b", features, time_s=0.0)
    features["x"] = 9.0
    assert ex.examples[0].features["x"] == 0.5


def test_examples_round_trip_and_bad_fields_are_named():
    ex = ExampleSet()
    ex.record("a", "b", vec(0.5), time_s=1.0)
    again = ExampleSet.from_list(ex.to_list())
    assert again.examples == ex.examples and again.n_directives == 1
    good = ex.to_list()[0]
    for field, bad in (("kind", "typo"), ("time_s", -1.0), ("time_s", float("nan")), ("directive", 1.5), ("state", 3), ("features", [])):
        with pytest.raises(ValueError, match=field):
            Example.from_dict({**good, field: bad})


directives = st.lists(st.tuples(st.sampled_from("abc"), st.sampled_from("abc"), st.floats(-5, 5)), max_size=12)


@settings(max_examples=80, deadline=None, derandomize=True, database=None)
@given(steps=directives, k=st.integers(min_value=0, max_value=14))
def test_property_undo_of_the_last_k_directives_restores_the_exact_example_set(steps, k):
    ex = ExampleSet()
    history = [[]]
    for i, (state, target, x) in enumerate(steps):
        if ex.record(state, target, vec(x), time_s=float(i)):
            history.append(list(ex.examples))
    before = list(ex.examples)
    removed = ex.undo(k)
    expected = history[max(len(history) - 1 - k, 0)]
    assert ex.examples == expected
    assert removed == [e for e in before if e not in expected]


def test_undo_validates_and_skips_directives_already_removed():
    ex = ExampleSet()
    for i, t in enumerate("bab"):
        ex.record("ab"[i % 2], t, vec(float(i)), time_s=float(i))
    with pytest.raises(ValueError, match="non-negative"):
        ex.undo(-1)
    with pytest.raises(ValueError, match="non-negative"):
        ex.undo(1.5)
    ex.remove([e for e in ex if e.directive == 3])
    with pytest.raises(ValueError, match="not in the set"):
        ex.remove([Example("a", vec(7.0), "b", 0.0, "directive", 9)])
    assert {e.directive for e in ex.undo(1)} == {2}
    assert [e.directive for e in ex] == [1, 1]


def test_the_trainer_records_by_the_rule_with_time_and_kind_and_corrections_return_to_training():
    world = ScriptedWorld((X,), {"x": 0.0})
    auto = Automaton("t", {"a": ScriptedBehaviour("a"), "b": ScriptedBehaviour("b")}, [X])
    trainer = Trainer(auto, world)
    for _ in range(3):
        trainer.step()
    world.values["x"] = 1.0
    assert [e.kind for e in trainer.direct("a")] == ["directive", "default"]
    assert auto.current == "a" and auto.examples.examples[0].time_s == pytest.approx(0.3)
    assert trainer.direct("a") == []
    trainer.test()
    assert trainer.mode == "testing"
    trainer.step()
    assert auto.current == "a"  # the default example: stay
    world.values["x"] = 2.0
    assert [e.kind for e in trainer.direct("b")] == ["correction", "default"]
    assert trainer.mode == "training"
    with pytest.raises(Error, match="no state 'c'"):
        trainer.direct("c")


def two_state(**learner):
    """In ``a``, low x -> b; in ``b``, low x -> a: only per-state trees can tell them apart."""
    auto = Automaton("two", {"a": ScriptedBehaviour("a"), "b": ScriptedBehaviour("b")}, [X], learner=TransitionLearner(**learner))
    ex = auto.examples
    for x in (0.1, 0.2, 0.3):
        ex.examples += [Example("a", vec(x), "b", 0.0, "directive", 1), Example("b", vec(x), "a", 0.0, "directive", 1)]
    for x in (0.7, 0.8, 0.9):
        ex.examples += [Example("a", vec(x), "a", 0.0, "default", 1), Example("b", vec(x), "b", 0.0, "default", 1)]
    return auto.fit()


def test_one_tree_per_state():
    auto = two_state()
    assert set(auto.learner.trees_) == {"a", "b"}
    assert auto.transition("a", vec(0.2)) == "b" and auto.transition("b", vec(0.2)) == "a"
    assert auto.transition("a", vec(0.8)) == "a" and auto.transition("b", vec(0.8)) == "b"


def test_stateless_mode_shares_one_classifier():
    auto = two_state(stateless=True)
    assert list(auto.learner.trees_) == ["*"]
    assert auto.learner.tree_for("a") is auto.learner.tree_for("b") is auto.learner.tree_for(START)
    assert auto.transition("a", vec(0.2)) == auto.transition("b", vec(0.2))


def test_a_state_with_no_examples_stays():
    auto = two_state()
    assert auto.transition(START, vec(0.2)) == START
    assert auto.distribution(START, vec(0.2)) == {START: 1.0}


def test_an_automaton_with_no_examples_idles():
    for fit in (False, True):
        auto = Automaton("empty", {"walk": ScriptedBehaviour("walk")})
        if fit:
            auto.fit()
        world = ScriptedWorld()
        auto.start(world)
        for _ in range(5):
            auto.pulse(world)
        assert auto.current == START and auto.states["walk"].behavior.log == []


def mixed(**learner):
    """One feature vector labelled b three times and c once, in state a."""
    auto = Automaton("mixed", {"b": ScriptedBehaviour("b"), "c": ScriptedBehaviour("c")}, [X], learner=TransitionLearner(**learner))
    auto.examples.examples = [Example("a", vec(0.5), label, 0.0, "directive", 1) for label in "bbbc"]
    return auto.fit()


def test_the_leaf_distribution_is_readable():
    auto = mixed()
    assert auto.distribution("a", vec(0.5)) == {"b": 0.75, "c": 0.25}
    tree = auto.learner.tree_for("a")
    assert tree.distribution(auto.encoder.encode(vec(0.5))) == {"b": 0.75, "c": 0.25}


def test_argmax_takes_the_most_probable_state():
    auto = mixed()
    assert {auto.transition("a", vec(0.5)) for _ in range(50)} == {"b"}


def test_seeded_sampling_repeats_and_follows_the_leaf_distribution():
    def draws(seed):
        auto = mixed(decision="sample", random_state=seed)
        return [auto.transition("a", vec(0.5)) for _ in range(400)]

    first = draws(7)
    assert draws(7) == first
    assert draws(8) != first
    assert 0.65 < first.count("b") / len(first) < 0.85


def test_tree_size_settings_take_effect():
    auto = Automaton("s", {"b": ScriptedBehaviour("b"), "c": ScriptedBehaviour("c")}, [X])
    auto.examples.examples = [Example("a", vec(x / 10), "bc"[(x // 2) % 2], 0.0, "directive", 1) for x in range(20)]
    n_nodes = {}
    for label, params in (("full", {}), ("depth1", {"max_depth": 1}), ("leaf5", {"min_samples_leaf": 5}), ("pruned", {"ccp_alpha": 0.5})):
        auto.learner = TransitionLearner(**params)
        tree = auto.fit().learner.tree_for("a")
        n_nodes[label] = len(tree.feature_)
        if label == "leaf5":
            assert len([n for n in tree.left_ if n == -1]) <= 20 // 5
    assert n_nodes["full"] == 19  # ten pure runs of two: ten leaves
    assert n_nodes["depth1"] == 3
    assert n_nodes["leaf5"] < n_nodes["full"]
    assert n_nodes["pruned"] == 1


def one_slip(n=40, slip=0.21):
    """``n`` examples in state a over x in [0, 1): b below 0.5, c above, and one c at ``slip`` (a wrong button)."""
    auto = Automaton("slip", {"b": ScriptedBehaviour("b"), "c": ScriptedBehaviour("c")}, [X])
    auto.examples.examples = [Example("a", vec(i / n), "b" if i / n < 0.5 else "c", 0.0, "directive", 1) for i in range(n)]
    auto.examples.examples.append(Example("a", vec(slip), "c", 0.0, "directive", 2))
    return auto


def test_pruning_chosen_by_cross_validation_cuts_the_leaf_of_a_wrong_example():
    auto = one_slip()
    assert auto.fit().transition("a", vec(0.21)) == "c"  # unpruned, the slip has its own leaf
    auto.learner = TransitionLearner(ccp_alpha="cv")
    tree = auto.fit().learner.tree_for("a")
    assert auto.transition("a", vec(0.21)) == "b" and auto.transition("a", vec(0.8)) == "c"
    assert tree.cv_["ccp_alpha"] > 0 and 0.9 < tree.cv_["accuracy"] <= 1
    assert len(tree.feature_) == 3  # the one split at 0.5 is what the held-out examples support
    assert TransitionLearner(ccp_alpha="cv").fit(auto.examples.examples, auto.encoder).tree_for("a").cv_ == tree.cv_  # seeded folds


def test_cross_validation_leaves_too_few_examples_and_one_label_unpruned_and_takes_a_rare_label_quietly(recwarn):
    for auto in (one_slip(n=8), one_slip(n=40, slip=0.9)):  # 9 examples; 41 but every one labelled alike above 0.5
        if auto.examples.examples[-1].features["x"] == 0.9:
            auto.examples.examples = [e for e in auto.examples.examples if e.next_state == "c"]
        plain = auto.fit().learner.tree_for("a")
        auto.learner = TransitionLearner(ccp_alpha="cv")
        tree = auto.fit().learner.tree_for("a")
        assert tree.cv_ == {"ccp_alpha": 0.0, "accuracy": None} and tree.to_dict() == {**plain.to_dict(), "cv": tree.cv_}
    rare = one_slip()
    rare.examples.examples.append(Example("a", vec(0.33), "d", 0.0, "directive", 3))  # a label rarer than the folds
    rare.learner = TransitionLearner(ccp_alpha="cv")
    assert rare.fit().learner.tree_for("a").cv_["accuracy"] is not None
    assert not [w for w in recwarn if "least populated" in str(w.message)]


@pytest.mark.parametrize("params, name", [
    ({"max_depth": 0}, "max_depth"), ({"max_depth": 2.5}, "max_depth"), ({"max_depth": True}, "max_depth"),
    ({"min_samples_leaf": 0}, "min_samples_leaf"), ({"min_samples_leaf": "3"}, "min_samples_leaf"),
    ({"ccp_alpha": -0.1}, "ccp_alpha"), ({"ccp_alpha": float("nan")}, "ccp_alpha"), ({"ccp_alpha": "CV"}, "ccp_alpha"),
    ({"random_state": -1}, "random_state"), ({"decision": "vote"}, "decision"), ({"stateless": 1}, "stateless"),
])
def test_bad_settings_are_refused_naming_the_parameter(params, name):
    learner = TransitionLearner(**params)
    assert learner.get_params()[name] is params[name]  # the constructor only stores
    with pytest.raises(ValueError, match=name):
        learner.fit([Example("a", vec(0.0), "b", 0.0, "directive", 1)], Encoder([("x", X), ("done", X), ("failed", X)]))
    with pytest.raises(ValueError, match=name):
        TransitionLearner(**params).validate()


def test_predicting_before_fitting_is_refused():
    with pytest.raises(NotFitted):
        TransitionLearner().predict("a", vec(0.0))
    with pytest.raises(NotFitted):
        TransitionTree().leaf([0.0])


def test_a_tree_round_trips_through_its_dict():
    tree = two_state().learner.tree_for("a")
    again = TransitionTree.from_dict(tree.to_dict())
    for x in (0.0, 0.25, 0.5, 0.75, 1.0):
        row = [x, 1.0, 0.0, 1.0, 0.0]
        assert again.distribution(row) == tree.distribution(row)


def test_categorical_values_of_any_hashable_kind_are_learned():
    mode = categorical("mode", (0, "1", 2.5))
    auto = Automaton("m", {"b": ScriptedBehaviour("b"), "c": ScriptedBehaviour("c")}, [mode])
    for value, label in ((0, "b"), ("1", "c"), (2.5, "b")):
        auto.examples.record(START, label, {"mode": value, **IDLE}, time_s=0.0)
    auto.fit()
    assert [auto.transition(START, {"mode": v, **IDLE}) for v in (0, "1", 2.5)] == ["b", "c", "b"]
