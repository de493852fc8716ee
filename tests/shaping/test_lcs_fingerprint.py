"""Fixed-seed runs reproduce, bit for bit, the results of the pure-Python/NumPy implementation.

The digests were first computed before the per-cycle work moved to compiled kernels
(shaping/_kernels.py): any change of the random stream, of an operation's order or of a rounding shows up here. The
experiments built on the classifier system rely on this. Re-pinned once for an intended change (issue 6): internal
messages are posted with the internal tag, and a frozen cycle (every 97th here) runs no cover detector. Re-pinned
again for portability (issue 11): the auction's winners and mutespec's weakest classifiers no longer come from
``np.argpartition``, whose order depends on the SIMD code NumPy runs, so the old digests held on one CPU only.
``tests/test_portability.py`` checks them under lower CPU levels.
"""

import hashlib

import numpy as np
import pytest

from shaping import ClassifierSystem
from shaping.chase import ChaseTask, RPChase

CONFIGS = {
    "ics": ({}, "05698958a42d7899"),
    "lcs0": ({"ga_trigger": "period", "mutespec_threshold": None, "inhibition_threshold": None},
             "2d85dcaa1b3ca189"),
    "message_list_2": ({"message_list_length": 2}, "e7cffbdff7ebe4a9"),
    "message_list_4": ({"message_list_length": 4}, "5803081c4fd70e44"),
    "no_effector_messages": ({"match_effector_messages": False}, "14eee750d85917fe"),
    "whole_reinforcement": ({"share_reinforcement": False}, "bc79646659d77b04"),
    "specificity_bids": ({"bid_specificity_exponent": 1.5}, "7f9b21b186c48add"),
    "lcs0_list_3_specificity": ({"ga_trigger": "period", "ga_period": 200, "mutespec_threshold": None,
                                 "inhibition_threshold": None, "message_list_length": 3,
                                 "bid_specificity_exponent": 0.5}, "1e4939e5e0c59ce1"),
}


def fingerprint(params: dict, seed: int = 3, cycles: int = 2000) -> str:
    """SHA-256 of a Chase run: final population and strengths, every executed command, GA cycles
    and cover/mutespec counts. Every 5th cycle adds a random second environment message, every
    97th is frozen, every 211th gets no reinforcement."""
    lcs = ClassifierSystem(random_state=seed, **params).reset()
    world, trainer, extra = ChaseTask(random_state=seed + 100), RPChase(), np.random.default_rng(seed + 7)
    commands = []
    for t in range(cycles):
        messages = world.sense()
        if t % 5 == 0:
            messages = [messages, int(extra.integers(0, 64))]
        action, _ = lcs.step(messages, lambda c: None if t % 211 == 3 else trainer.cycle(world, c),
                             learning=t % 97 != 5)
        commands.append(-1 if action is None else action)
    digest = hashlib.sha256()
    for array in (lcs.strength_, lcs.care_, lcs.value_, lcs.action_, np.array(commands), np.array(lcs.ga_cycles_),
                  np.array([lcs.n_covered_, lcs.n_mutespec_]), lcs.match_set_.classifiers):
        digest.update(np.ascontiguousarray(array).tobytes())
    return digest.hexdigest()[:16]


@pytest.mark.parametrize("name", CONFIGS)
def test_fixed_seed_runs_are_unchanged(name):
    params, expected = CONFIGS[name]
    assert fingerprint(params) == expected
