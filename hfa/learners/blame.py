"""Blame: which examples made a transition go wrong (the paper's proposed unlearning).

Given a transition the demonstrator marks wrong, the examples responsible are those of the same
classifier that sit in the same leaf and carry the wrong label: they are what put the wrong state
there. They are returned nearest first (Euclidean distance in the encoded feature space), so the
user can drop the few closest to the mistaken case.
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

from hfa.learners.examples import Example
from hfa.learners.transition import TransitionLearner


def blame(learner: TransitionLearner, examples: Sequence[Example], state: str, features: Mapping[str, Any], chosen: str) -> list[Example]:
    """Examples most responsible for ``T_state(features) = chosen``, nearest first."""
    tree = learner.tree_for(state)
    if tree is None:
        return []
    enc = learner.encoder_
    row = enc.encode(features)
    leaf = tree.leaf(row)
    scored = []
    for e in examples:
        if e.next_state != chosen or (not learner.stateless and e.state != state):
            continue
        other = enc.encode(e.features)
        if tree.leaf(other) == leaf:
            scored.append((math.dist(row, other), e))
    scored.sort(key=lambda pair: pair[0])
    return [e for _, e in scored]

