"""Reproductions of the book's experiments on the classifier system and the simulated worlds.

Table 4.2 (§4.2.1, L266-L277): in the Chase environment, rewards-and-punishments against
rewards-only, for message-list lengths 1, 2, 4 and 8. Each run learns for 1,000 cycles, then a
1,000-cycle test session runs with learning off (actions still drawn by strength, L219); the
figure is the mean over 20 runs of the test performance P = rewarded moves / moves.
"""

from __future__ import annotations

import statistics
from typing import Callable

import numpy as np
from scipy.stats import mannwhitneyu

from shaping.chase import ChaseTask, RPChase
from shaping.errors import ParameterError
from shaping.system import ClassifierSystem

BOOK_TABLE_4_2 = {
    1: {"rewards_and_punishments": (0.904, 0.021), "only_rewards": (0.744, 0.022)},
    2: {"rewards_and_punishments": (0.883, 0.023), "only_rewards": (0.729, 0.028)},
    4: {"rewards_and_punishments": (0.883, 0.026), "only_rewards": (0.726, 0.027)},
    8: {"rewards_and_punishments": (0.851, 0.026), "only_rewards": (0.682, 0.025)},
}
"""Mean and standard deviation of the test performance in the book (L266-L276)."""


def chase_performance(*, seed: int, message_list_length: int = 1, punishment: float = -15.0,
                      n_learning_cycles: int = 1000, n_test_cycles: int = 1000, **params) -> float:
    """Test performance P of one Chase run: learn, then count rewarded moves with learning off.

    A move counts as correct iff RP-Chase would reward it (L217-L219), so the rewards-only runs are
    scored by the same judgement as the others. ``params`` go to :class:`ClassifierSystem`.
    """
    lcs = ClassifierSystem(message_list_length=message_list_length, random_state=seed, **params).reset()
    world = ChaseTask(random_state=seed)
    trainer = RPChase(punishment=punishment)
    judge = RPChase()

    def learn(command: int | None) -> float:
        return trainer.cycle(world, command)

    for _ in range(n_learning_cycles):
        lcs.step(world.sense(), learn)
    correct = 0
    for _ in range(n_test_cycles):
        _, reinforcement = lcs.step(world.sense(), lambda command: judge.cycle(world, command), learning=False)
        correct += reinforcement > 0
    return correct / n_test_cycles


def table_4_2(*, n_runs: int = 20, seed: int = 0, message_list_lengths: tuple[int, ...] = (1, 2, 4, 8),
              n_learning_cycles: int = 1000, n_test_cycles: int = 1000,
              progress: Callable[[], None] | None = None) -> dict:
    """Rewards-and-punishments against rewards-only for each message-list length (Table 4.2).

    Run i of every condition uses seed ``seed + i`` (same worlds and initial populations across
    conditions, as a paired design). ``progress`` is called after every run.

    Returns:
        A JSON-ready dict: per length, mean and s.d. of P for both trainers, the Mann-Whitney
        p-value of their difference, and the book's figures.
    """
    if not isinstance(n_runs, int) or n_runs < 2:
        raise ParameterError(f"table_4_2: n_runs={n_runs!r} must be an int >= 2")
    rows = []
    for length in message_list_lengths:
        results = {}
        for condition, punishment in (("rewards_and_punishments", -15.0), ("only_rewards", 0.0)):
            scores = []
            for i in range(n_runs):
                scores.append(chase_performance(seed=seed + i, message_list_length=length, punishment=punishment,
                                                n_learning_cycles=n_learning_cycles, n_test_cycles=n_test_cycles))
                if progress is not None:
                    progress()
            results[condition] = scores
        rows.append({
            "message_list_length": length,
            **{f"{c}_mean": round(statistics.mean(v), 3) for c, v in results.items()},
            **{f"{c}_sd": round(statistics.stdev(v), 3) for c, v in results.items()},
            "mann_whitney_p": float(mannwhitneyu(results["rewards_and_punishments"], results["only_rewards"]).pvalue),
            "book": BOOK_TABLE_4_2.get(length),
            "scores": {c: [round(x, 4) for x in v] for c, v in results.items()},
        })
    return {"experiment": "table-4.2", "n_runs": n_runs, "seed": seed, "n_learning_cycles": n_learning_cycles,
            "n_test_cycles": n_test_cycles, "rows": rows}


def random_policy_performance(*, seed: int = 0, n_cycles: int = 2000) -> float:
    """P of a mouse drawing motor commands uniformly: the chance level of Table 4.2."""
    world, judge = ChaseTask(random_state=seed), RPChase()
    rng = np.random.default_rng(seed)
    return sum(judge.cycle(world, int(c)) > 0 for c in rng.integers(0, 16, size=n_cycles)) / n_cycles
