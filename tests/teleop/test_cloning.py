"""Behaviour cloning on the very examples an automaton was fitted on: a stateless tree and a small MLP."""

from hfa.learners.transition import TransitionLearner
from teleop.recording import record
from teleop.studies.cloning import MLPPolicy, mlp, stateless_tree
from teleop.worlds import make_world, reset


def test_clones_learn_from_the_same_examples_and_ignore_the_state(tmp_path):
    from hfa.library import Library

    lib = tmp_path / "library.json"
    record("ball-servo", world={"kind": "toy", "params": {}}, library=lib)
    auto = Library(lib).load("ball_servo")
    tree, net = stateless_tree(auto), mlp(auto)
    assert isinstance(tree.learner, TransitionLearner) and tree.learner.stateless and not auto.learner.stateless
    assert isinstance(net.learner, MLPPolicy)
    for clone in (tree, net):
        assert clone.examples.to_list() == auto.examples.to_list() and clone is not auto
    world = make_world({"kind": "toy", "params": {}})
    reset(world, seed=1, start=1)
    vector = auto.observe(world)
    for clone in (tree, net):
        assert len({clone.transition(s, vector) for s in ("left", "right", "forwardL", "forwardR")}) == 1
    assert abs(sum(net.distribution("left", vector).values()) - 1) < 1e-9
    assert mlp(auto).transition("left", vector) == net.transition("left", vector)  # seeded
