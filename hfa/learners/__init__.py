"""Learning transition functions from a demonstrator's examples."""

from hfa.learners.blame import blame
from hfa.learners.contradictions import Contradiction, contradictions
from hfa.learners.encoding import Encoder
from hfa.learners.examples import Example, ExampleSet
from hfa.learners.transition import TransitionLearner
from hfa.learners.tree import TransitionTree

__all__ = ["Contradiction", "Encoder", "Example", "ExampleSet", "TransitionLearner", "TransitionTree", "blame", "contradictions"]
