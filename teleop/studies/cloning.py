"""Behaviour cloning on a demonstration's examples: the baselines the automaton's states are measured against.

Both clones map the features straight to the directed state and ignore which state the
automaton is in, so they are policies pi(f) learned from exactly the examples the automaton was
fitted on: :func:`stateless_tree` (the toolkit's own trees, shared by every state) and
:func:`mlp` (a small scikit-learn multi-layer perceptron over the same encoded features).
Their figures are a comparison, never stored in a library: the MLP's training uses NumPy's
exponentials, so its last digits may differ between CPUs (docs/decisions.md).
"""

from __future__ import annotations

import copy
from typing import Any, Mapping, Sequence

from hfa.automaton import Automaton
from hfa.errors import NotFitted
from hfa.learners.encoding import Encoder
from hfa.learners.examples import Example
from hfa.learners.transition import TransitionLearner


class MLPPolicy:
    """A transition learner that ignores the state: one scikit-learn MLP from features to the next state.

    Args:
        hidden_layer_sizes: Hidden units per layer.
        max_iter: L-BFGS iterations.
        random_state: Seed of the initial weights.
    """

    def __init__(self, *, hidden_layer_sizes: tuple[int, ...] = (16, 16), max_iter: int = 2000, random_state: int = 0) -> None:
        self.hidden_layer_sizes = hidden_layer_sizes
        self.max_iter = max_iter
        self.random_state = random_state

    def get_params(self) -> dict[str, Any]:
        """The constructor arguments, as stored."""
        return {"hidden_layer_sizes": self.hidden_layer_sizes, "max_iter": self.max_iter, "random_state": self.random_state}

    def fit(self, examples: Sequence[Example], encoder: Encoder) -> "MLPPolicy":
        """Fit the network on every example's features and next state; returns self."""
        from sklearn.neural_network import MLPClassifier
        from sklearn.pipeline import make_pipeline
        from sklearn.preprocessing import StandardScaler

        if not examples:
            raise ValueError("MLPPolicy needs at least one example")
        self.encoder_ = encoder
        X = [encoder.encode(e.features) for e in examples]
        y = [e.next_state for e in examples]
        self.classes_ = sorted(set(y))
        self.model_ = None
        if len(self.classes_) > 1:
            self.model_ = make_pipeline(StandardScaler(), MLPClassifier(
                hidden_layer_sizes=self.hidden_layer_sizes, activation="relu", solver="lbfgs", max_iter=self.max_iter,
                random_state=self.random_state)).fit(X, y)
        return self

    def distribution(self, state: str, vector: Mapping[str, Any]) -> dict[str, float]:
        """The network's class probabilities (whatever ``state``)."""
        if not hasattr(self, "classes_"):
            raise NotFitted("MLPPolicy is not fitted yet; call fit() first")
        if self.model_ is None:
            return {self.classes_[0]: 1.0}
        proba = self.model_.predict_proba([self.encoder_.encode(vector)])[0]
        return {str(c): float(p) for c, p in zip(self.model_.classes_, proba)}

    def predict(self, state: str, vector: Mapping[str, Any]) -> str:
        """The most probable next state (whatever ``state``)."""
        if not hasattr(self, "classes_"):
            raise NotFitted("MLPPolicy is not fitted yet; call fit() first")
        if self.model_ is None:
            return self.classes_[0]
        return str(self.model_.predict([self.encoder_.encode(vector)])[0])


def clone(automaton: Automaton, learner: Any) -> Automaton:
    """A copy of ``automaton`` (same states, features and examples) refitted with ``learner``."""
    out = copy.deepcopy(automaton)
    out.learner = learner
    return out.fit()


def stateless_tree(automaton: Automaton) -> Automaton:
    """Behaviour cloning with the automaton's own tree settings, one tree shared by every state."""
    return clone(automaton, TransitionLearner(**{**automaton.learner.get_params(), "stateless": True}))


def mlp(automaton: Automaton, *, random_state: int = 0) -> Automaton:
    """Behaviour cloning with a small MLP over the same encoded features."""
    return clone(automaton, MLPPolicy(random_state=random_state))


CLONES = {"stateless_tree": stateless_tree, "mlp": mlp}
"""The behaviour-cloning baselines by the name the study reports them under."""
