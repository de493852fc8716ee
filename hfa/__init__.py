"""Hierarchical finite-state automata learned from demonstration (Sullivan, Luke, Ziparo).

The core knows no particular robot: worlds implement :class:`hfa.world.World`, behaviours
implement :class:`hfa.behaviors.Behavior`, and automata learned from a demonstrator's examples go
into a :class:`hfa.library.Library` to become states of higher automata.
"""

from hfa.automaton import FLAGS, START, Automaton, FeatureUse, State, trivial
from hfa.behaviors import Behavior
from hfa.features import Feature, boolean, categorical, continuous, toroidal
from hfa.learners import Example, ExampleSet, TransitionLearner, blame
from hfa.training import Trainer
from hfa.world import Body, Motion, World

__all__ = [
    "FLAGS", "START", "Automaton", "Behavior", "Body", "Example", "ExampleSet", "Feature", "FeatureUse", "Motion",
    "State", "Trainer", "TransitionLearner", "World", "blame", "boolean", "categorical", "continuous", "toroidal", "trivial",
]
