"""``hfa bench core``: fit time (pruning chosen by cross-validation too), 3-level tick latency, and one scikit-learn predict as the baseline."""

from __future__ import annotations

import statistics
import time

import numpy as np
from sklearn.tree import DecisionTreeClassifier

from hfa.automaton import trivial
from hfa.demo import ball_servo_automaton, train
from hfa.learners import TransitionLearner, TransitionTree
from hfa.learners.tree import CV
from hfa.toy import ToyWorld


def _median_s(fn, repeats: int, inner: int) -> float:
    """Median over ``repeats`` of the mean CPU time of ``inner`` calls, in seconds.

    CPU time of this process, not wall time, so that other jobs on a shared machine do not
    inflate the figures (the baseline is measured the same way).
    """
    samples = []
    for _ in range(repeats):
        t0 = time.process_time()
        for _ in range(inner):
            fn()
        samples.append((time.process_time() - t0) / inner)
    return statistics.median(samples)


def run(*, repeats: int = 5, progress: bool = True) -> dict:
    """The core figures; the tick goal is 50 µs or less for a 3-level hierarchy."""
    demonstrated = train()
    auto = ball_servo_automaton()
    auto.examples.examples = list(demonstrated.examples.examples[:200])
    fit_s = _median_s(auto.fit, repeats, 5)
    auto.learner = TransitionLearner(ccp_alpha=CV)
    fit_cv_s = _median_s(auto.fit, repeats, 1)
    auto.learner = TransitionLearner()
    rows = [auto.encoder.encode(e.features) for e in demonstrated.examples]
    labels = [e.next_state for e in demonstrated.examples]
    tree_fit_ms = {f"{n}{'_cv' if alpha == CV else ''}": round(1e3 * _median_s(lambda: TransitionTree(ccp_alpha=alpha).fit(rows[:n], labels[:n]),
                                                                            repeats, 1), 2)
                   for n in (40, 300) for alpha in (0.0, CV)}

    world = ToyWorld()
    world.reset(seed=1)
    top = trivial(trivial(demonstrated, "servo_level2"), "servo_level3")
    top.start(world)

    def tick() -> None:
        top.pulse(world)
        world.tick()
        if world.reached():
            world.reset(seed=1)

    for _ in range(100):  # warm up and enter the bottom level
        tick()
    tick_s = _median_s(tick, repeats, 2000)
    world_tick_s = _median_s(world.tick, repeats, 2000)

    X = np.array([[e.features["ball_x"], float(e.features["ball_visible"])] for e in auto.examples])
    y = [e.next_state for e in auto.examples]
    clf = DecisionTreeClassifier(random_state=0).fit(X, y)
    one = X[:1]
    predict_s = _median_s(lambda: clf.predict(one), repeats, 200)
    tick_us = (tick_s - world_tick_s) * 1e6
    return {
        "fit_ms": round(fit_s * 1e3, 3),
        "fit_ms_cv": round(fit_cv_s * 1e3, 3),
        "n_examples_fit": len(auto.examples),
        "tree_fit_ms": tree_fit_ms,
        "tick_us_3level": round(tick_us, 2),
        "sklearn_predict_us": round(predict_s * 1e6, 2),
        "tick_vs_one_predict": round(tick_us / (predict_s * 1e6), 3),
        "repeats": repeats,
    }
