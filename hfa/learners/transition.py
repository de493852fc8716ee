"""The learned transition function T, split into one classifier per state (or one shared).

``TransitionLearner`` follows scikit-learn's contract: the constructor only stores its keyword
arguments, ``fit`` validates them and returns self, and learned attributes end in ``_``.
"""

from __future__ import annotations

from typing import Any, Mapping, Sequence

import numpy as np

from hfa.errors import NotFitted, brief
from hfa.learners.encoding import Encoder
from hfa.learners.examples import Example
from hfa.learners.tree import TransitionTree, check_params

DECISIONS = ("argmax", "sample")
SHARED = "*"
"""Key of the one classifier that every state uses in stateless mode."""


class TransitionLearner:
    """Learns ``T_S(f) -> S'`` for every state ``S`` from examples.

    Args:
        stateless: If true, every state shares one classifier, making the automaton a policy π(f).
        max_depth, min_samples_leaf, ccp_alpha: Tree size and pruning (see :class:`TransitionTree`;
            ``ccp_alpha="cv"`` chooses each state's pruning by cross-validation on its examples).
        decision: ``"argmax"`` takes the leaf's most probable state; ``"sample"`` draws from the
            leaf distribution with a generator seeded by ``random_state``.
        random_state: Seed of the trees' tie-breaking and of sampling.
    """

    def __init__(self, *, stateless: bool = False, max_depth: int | None = None, min_samples_leaf: int = 1,
                 ccp_alpha: float | str = 0.0, decision: str = "argmax", random_state: int = 0) -> None:
        self.stateless = stateless
        self.max_depth = max_depth
        self.min_samples_leaf = min_samples_leaf
        self.ccp_alpha = ccp_alpha
        self.decision = decision
        self.random_state = random_state

    def get_params(self) -> dict[str, Any]:
        """The constructor arguments, as stored."""
        return {"stateless": self.stateless, "max_depth": self.max_depth, "min_samples_leaf": self.min_samples_leaf,
                "ccp_alpha": self.ccp_alpha, "decision": self.decision, "random_state": self.random_state}

    def tree_params(self) -> dict[str, Any]:
        """The parameters passed on to each :class:`TransitionTree`."""
        return {"max_depth": self.max_depth, "min_samples_leaf": self.min_samples_leaf,
                "ccp_alpha": self.ccp_alpha, "random_state": self.random_state}

    def validate(self) -> None:
        """Raise ValueError naming the first parameter outside its allowed values."""
        if not isinstance(self.stateless, bool):
            raise ValueError(f"stateless must be a bool, got {brief(self.stateless)}")
        if self.decision not in DECISIONS:
            raise ValueError(f"decision must be one of {DECISIONS}, got {brief(self.decision)}")
        check_params(self.tree_params())

    def fit(self, examples: Sequence[Example], encoder: Encoder) -> "TransitionLearner":
        """Fit one tree per state that has examples (one shared tree if stateless); returns self."""
        self.validate()
        self.encoder_ = encoder
        groups: dict[str, tuple[list, list]] = {}
        for e in examples:
            X, y = groups.setdefault(SHARED if self.stateless else e.state, ([], []))
            X.append(encoder.encode(e.features))
            y.append(e.next_state)
        self.trees_ = {s: TransitionTree(**self.tree_params()).fit(X, y) for s, (X, y) in sorted(groups.items())}
        self.rng_ = np.random.default_rng(self.random_state)
        return self

    def set_trees(self, trees: Mapping[str, TransitionTree], encoder: Encoder) -> "TransitionLearner":
        """Install already compiled trees (from a library file) instead of fitting."""
        self.validate()
        self.encoder_ = encoder
        self.trees_ = dict(trees)
        self.rng_ = np.random.default_rng(self.random_state)
        return self

    def tree_for(self, state: str) -> TransitionTree | None:
        """The classifier consulted in ``state``, or None if it has no examples."""
        if not hasattr(self, "trees_"):
            raise NotFitted("TransitionLearner is not fitted yet; call fit() first")
        return self.trees_.get(SHARED if self.stateless else state)

    def distribution(self, state: str, vector: Mapping[str, Any]) -> dict[str, float]:
        """The leaf distribution behind the decision in ``state``; ``{state: 1.0}`` with no examples."""
        tree = self.tree_for(state)
        if tree is None:
            return {state: 1.0}
        return tree.distribution(self.encoder_.encode(vector))

    def predict(self, state: str, vector: Mapping[str, Any]) -> str:
        """The next state; a state with no examples stays where it is."""
        tree = self.tree_for(state)
        if tree is None:
            return state
        row = self.encoder_.encode(vector)
        if self.decision == "argmax":
            return tree.predict_one(row)
        proba = np.asarray(tree.proba_[tree.leaf(row)])
        return tree.classes_[int(self.rng_.choice(len(proba), p=proba / proba.sum()))]  # a stored leaf may be rounded
