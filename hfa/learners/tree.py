"""A decision tree with probabilistic leaves, compiled to plain arrays.

Fitting wraps scikit-learn's ``DecisionTreeClassifier``; the fitted tree is then copied to flat
Python lists (feature, threshold, children, leaf distribution), which makes one prediction a
handful of list lookups (a few microseconds, against ~50 µs for ``predict`` on one sample) and
gives the library an explicit, non-executable form to store.

``ccp_alpha="cv"`` chooses the pruning strength per tree by stratified k-fold cross-validation
over the tree's own cost-complexity path (scikit-learn's ``cost_complexity_pruning_path`` and
``GridSearchCV``), so that a leaf grown for a few wrong examples is cut when the held-out
examples say it does not help. The choice is kept with the tree (``cv_``, stored in the library).
"""

from __future__ import annotations

import warnings
from typing import Any, Mapping, Sequence

import numpy as np

from hfa.errors import NotFitted, brief
from hfa.features import MAX_MAGNITUDE

CV = "cv"
"""The ``ccp_alpha`` that asks for the pruning strength to be chosen by cross-validation."""
CV_FOLDS = 5
"""Folds of that cross-validation. A tree with one label or fewer than ``2 * CV_FOLDS`` examples is
not pruned (too few to hold any out); a label with fewer examples than folds is missing from some."""


def _alpha(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and 0.0 <= v <= 1.0


_CONSTRAINTS = {
    "max_depth": lambda v: v is None or (isinstance(v, int) and not isinstance(v, bool) and 1 <= v <= 64),
    "min_samples_leaf": lambda v: isinstance(v, int) and not isinstance(v, bool) and 1 <= v <= 10_000,
    "ccp_alpha": lambda v: v == CV if isinstance(v, str) else _alpha(v),
    "random_state": lambda v: isinstance(v, int) and not isinstance(v, bool) and 0 <= v < 2**32,
}


def check_params(params: Mapping[str, Any]) -> None:
    """Raise ValueError naming the first tree parameter outside its allowed range."""
    for name, ok in _CONSTRAINTS.items():
        if name in params and not ok(params[name]):
            raise ValueError(f"tree parameter {name}={brief(params[name])} is out of range")


class TransitionTree:
    """Classifier from encoded rows to next-state labels.

    Args:
        max_depth: Maximum depth of the tree (None: grow until leaves are pure).
        min_samples_leaf: Minimum number of examples in a leaf.
        ccp_alpha: Cost-complexity pruning strength from 0 (no pruning) to 1, or ``"cv"``: the
            strength on this tree's pruning path with the best mean accuracy over
            :data:`CV_FOLDS` stratified folds (the strongest among equals), folds shuffled with
            ``random_state``.
        random_state: Seed of scikit-learn's feature permutation (ties between equal splits) and
            of the cross-validation's folds.

    Attributes:
        cv_: With ``ccp_alpha="cv"``, what was chosen: ``{"ccp_alpha": A, "accuracy": mean held-out
            accuracy}`` (accuracy None: too few examples or one label, not pruned); else None.
    """

    def __init__(self, *, max_depth: int | None = None, min_samples_leaf: int = 1, ccp_alpha: float | str = 0.0, random_state: int = 0) -> None:
        self.max_depth = max_depth
        self.min_samples_leaf = min_samples_leaf
        self.ccp_alpha = ccp_alpha
        self.random_state = random_state

    def get_params(self) -> dict[str, Any]:
        """The constructor arguments, as stored."""
        return {"max_depth": self.max_depth, "min_samples_leaf": self.min_samples_leaf, "ccp_alpha": self.ccp_alpha, "random_state": self.random_state}

    def fit(self, X: Sequence[Sequence[float]], y: Sequence[str]) -> "TransitionTree":
        """Fit on encoded rows ``X`` and labels ``y``; returns self."""
        from sklearn.tree import DecisionTreeClassifier  # only fitting needs scikit-learn; loading is fast

        check_params(self.get_params())
        if len(X) != len(y) or len(y) == 0:
            raise ValueError(f"need as many rows as labels and at least one, got {len(X)} rows and {len(y)} labels")
        X_arr = np.asarray(X, dtype=float).reshape(len(y), -1)
        if X_arr.shape[1] == 0:  # no features: the tree is its root, the label frequencies
            X_arr = np.zeros((len(y), 1))
        labels = np.asarray(y, dtype=object)
        params = self.get_params()
        self.cv_ = None
        if self.ccp_alpha == CV:
            self.cv_ = _cross_validated_alpha(DecisionTreeClassifier(**{**params, "ccp_alpha": 0.0}), X_arr, labels, self.random_state)
            params["ccp_alpha"] = self.cv_["ccp_alpha"]
        clf = DecisionTreeClassifier(**params).fit(X_arr, labels)
        t = clf.tree_
        self.classes_ = [str(c) for c in clf.classes_]
        self.feature_ = [int(f) for f in t.feature]
        self.threshold_ = [float(v) for v in t.threshold]
        self.left_ = [int(c) for c in t.children_left]
        self.right_ = [int(c) for c in t.children_right]
        counts = t.value[:, 0, :]
        self.proba_ = [[float(p) for p in row / row.sum()] for row in counts]
        self.n_features_in_ = int(np.asarray(X).reshape(len(y), -1).shape[1])
        return self

    def _check_fitted(self) -> None:
        if not hasattr(self, "classes_"):
            raise NotFitted("TransitionTree is not fitted yet; call fit() first")

    def leaf(self, row: Sequence[float]) -> int:
        """Index of the leaf that ``row`` falls in."""
        self._check_fitted()
        feature, threshold, left, right = self.feature_, self.threshold_, self.left_, self.right_
        node = 0
        while left[node] != -1:
            node = left[node] if row[feature[node]] <= threshold[node] else right[node]
        return node

    def distribution(self, row: Sequence[float]) -> dict[str, float]:
        """Leaf distribution over labels for ``row``."""
        return dict(zip(self.classes_, self.proba_[self.leaf(row)]))

    def predict_one(self, row: Sequence[float]) -> str:
        """The most probable label (ties: the first class in sorted order, as scikit-learn)."""
        proba = self.proba_[self.leaf(row)]
        return self.classes_[max(range(len(proba)), key=proba.__getitem__)]

    def to_dict(self) -> dict[str, Any]:
        """The compiled tree as JSON-ready arrays."""
        self._check_fitted()
        return {
            "classes": self.classes_, "n_features": self.n_features_in_, "feature": self.feature_,
            "threshold": self.threshold_, "left": self.left_, "right": self.right_, "proba": self.proba_,
            **({"cv": dict(self.cv_)} if self.cv_ is not None else {}),
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], *, params: Mapping[str, Any] | None = None) -> "TransitionTree":
        """Rebuild a compiled tree, checking that the arrays form a valid tree; ValueError names the field."""
        tree = cls(**(params or {}))
        try:
            classes, n_features = list(data["classes"]), data["n_features"]
            feature, threshold = list(data["feature"]), list(data["threshold"])
            left, right, proba = list(data["left"]), list(data["right"]), [list(p) for p in data["proba"]]
        except (KeyError, TypeError) as exc:
            raise ValueError(f"tree is missing or has a malformed field: {exc}") from None
        n = len(feature)
        if not classes or not all(isinstance(c, str) for c in classes):
            raise ValueError("tree.classes must be a non-empty list of state names")
        if not isinstance(n_features, int) or isinstance(n_features, bool) or not 0 <= n_features <= 10_000:
            raise ValueError(f"tree.n_features={brief(n_features)} is out of range")
        if n == 0 or not (len(threshold) == len(left) == len(right) == len(proba) == n):
            raise ValueError("tree arrays feature/threshold/left/right/proba must be non-empty and of equal length")
        for i in range(n):
            leaf = left[i] == -1
            if leaf != (right[i] == -1):
                raise ValueError(f"tree node {i}: a node has both children or none")
            f, th = feature[i], threshold[i]
            if not leaf:
                for child, side in ((left[i], "left"), (right[i], "right")):
                    if not isinstance(child, int) or not i < child < n:
                        raise ValueError(f"tree.{side}[{i}]={brief(child)}: children must come after their parent")
                if not isinstance(f, int) or not 0 <= f < max(n_features, 1):
                    raise ValueError(f"tree.feature[{i}]={brief(f)} is not a column index")
            elif isinstance(f, bool) or not isinstance(f, int) or not -2 <= f < max(n_features, 1):  # unused, but saved again
                raise ValueError(f"tree.feature[{i}]={brief(f)}: a leaf's feature must be -2 (scikit-learn's mark) or a column index")
            if isinstance(th, bool) or not isinstance(th, (int, float)) or not -MAX_MAGNITUDE <= th <= MAX_MAGNITUDE:
                raise ValueError(f"tree.threshold[{i}]={brief(th)} is not finite, or of magnitude above {MAX_MAGNITUDE:g}")
            p = proba[i]
            if len(p) != len(classes) or not all(isinstance(x, (int, float)) and not isinstance(x, bool) and 0 <= x <= 1 for x in p) or abs(sum(p) - 1) > 1e-6:
                raise ValueError(f"tree.proba[{i}] is not a distribution over {len(classes)} classes")
        tree.cv_ = _check_cv(data.get("cv"), tree.ccp_alpha == CV)
        tree.classes_, tree.n_features_in_ = classes, n_features
        tree.feature_, tree.threshold_ = feature, [float(t) for t in threshold]
        tree.left_, tree.right_, tree.proba_ = left, right, proba
        return tree


def pruning_text(cv: Mapping[str, Any] | None) -> str:
    """What cross-validation chose for a tree (its ``cv_``, or a stored tree's ``cv``), for a person; "" if it was not asked."""
    if cv is None:
        return ""
    if cv["accuracy"] is None:
        return "unpruned: too few examples or one label to cross-validate"
    return f"ccp_alpha={cv['ccp_alpha']:.3g} by cross-validation, held-out accuracy {cv['accuracy']:.2f}"


def _check_cv(cv: Any, wanted: bool) -> dict[str, Any] | None:
    """A stored tree's ``cv`` field: there exactly when the learner's ccp_alpha is "cv"; ValueError names it."""
    if not wanted:
        if cv is not None:
            raise ValueError("tree.cv: only a tree whose learner has ccp_alpha='cv' says what cross-validation chose")
        return None
    if not isinstance(cv, dict) or set(cv) != {"ccp_alpha", "accuracy"}:
        raise ValueError(f"tree.cv: must be {{'ccp_alpha': A, 'accuracy': S or null}} (the learner has ccp_alpha='cv'), got {brief(cv)}")
    accuracy = cv["accuracy"]
    if not _alpha(cv["ccp_alpha"]) or not (accuracy is None or _alpha(accuracy)):
        raise ValueError(f"tree.cv: ccp_alpha and accuracy must be numbers from 0 to 1 (accuracy may be null), got {brief(cv)}")
    return {"ccp_alpha": float(cv["ccp_alpha"]), "accuracy": None if accuracy is None else float(accuracy)}


def _cross_validated_alpha(tree: Any, X: np.ndarray, y: np.ndarray, seed: int) -> dict[str, Any]:
    """The strongest pruning on ``tree``'s cost-complexity path whose mean held-out accuracy is the best."""
    from sklearn.model_selection import GridSearchCV, StratifiedKFold

    if len(set(y)) < 2 or len(y) < 2 * CV_FOLDS:
        return {"ccp_alpha": 0.0, "accuracy": None}
    alphas = np.unique(np.clip(tree.cost_complexity_pruning_path(X, y).ccp_alphas, 0.0, 1.0))  # float error makes some -1e-17
    search = GridSearchCV(tree, {"ccp_alpha": [float(a) for a in alphas]}, refit=False,
                          cv=StratifiedKFold(CV_FOLDS, shuffle=True, random_state=seed))
    with warnings.catch_warnings():  # a label rarer than the folds is a wrong press or two, the case pruning is for
        warnings.filterwarnings("ignore", message="The least populated class", category=UserWarning)
        search.fit(X, y)
    scores = search.cv_results_["mean_test_score"]
    best = int(np.flatnonzero(scores >= scores.max() - 1e-12)[-1])
    return {"ccp_alpha": float(alphas[best]), "accuracy": round(float(scores[best]), 6)}
