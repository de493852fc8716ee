"""The compiled cycle (two kernel calls, shaping._kernels.perform and .close) against the Python
methods it stands for: a subclass that overrides one of them runs the cycle method by method, and
every fixed-seed run must be the same bit for bit, draws, rewrites and message lists included."""

import numpy as np
import pytest

from shaping import ClassifierSystem
from shaping.architectures import StimulusResponseLCS
from shaping.chase import ChaseTask, RPChase
from shaping.system import _CYCLE_METHODS


class MethodByMethod(ClassifierSystem):
    """Overrides a procedure of the cycle (without changing it), so no step runs compiled."""

    def mutespec(self):
        return super().mutespec()


CONFIGS = {
    "ics": {},
    "lcs0": {"ga_trigger": "period", "ga_period": 150, "mutespec_threshold": None, "inhibition_threshold": None},
    "message_list_3": {"message_list_length": 3},
    "specificity_bids": {"bid_specificity_exponent": 1.5, "match_effector_messages": False},
    "small_capped": {"n_classifiers": 40, "ga_n_replaced": 4, "ga_max_period": 60, "message_length": 8,
                     "effector_length": 4},
}


def run(cls, params: dict, seed: int = 5, cycles: int = 1500) -> list:
    """Every cycle's command, winners, message list and strength digest, then the final state."""
    lcs = cls(random_state=seed, **params).reset()
    world, trainer = ChaseTask(message_length=lcs.message_length, random_state=seed), RPChase()
    extra, trace = np.random.default_rng(seed), []
    for t in range(cycles):
        messages = world.sense()
        if t % 7 == 0:  # a second sensor message, so that the cover detector has work
            messages = [messages, int(extra.integers(0, 1 << lcs.message_length))]
        action, _ = lcs.step(messages, lambda c: None if t % 101 == 3 else trainer.cycle(world, c),
                             learning=t % 89 != 5)
        if t % 3 == 0:  # reading the lazily built attributes must not change the run
            ml = lcs.message_list_
            trace.append((ml.messages, ml.posters, ml.n_internal, [w.tolist() for w in lcs.winners_],
                          lcs.match_set_.classifiers.tolist()))
        trace.append((action, lcs.strength_.tobytes()))
    trace.append((lcs.classifiers(), lcs.ga_cycles_, lcs.n_cycles_, lcs.n_covered_, lcs.n_mutespec_))
    return trace


class StimulusResponseMethodByMethod(StimulusResponseLCS):
    def mutespec(self):
        return super().mutespec()


def test_stimulus_response_module_runs_compiled_with_the_same_results():
    assert StimulusResponseLCS().reset()._compiled
    params = {"effector_fraction": 0.7}  # internal classifiers that match but never post
    assert run(StimulusResponseLCS, params) == run(StimulusResponseMethodByMethod, params)


@pytest.mark.parametrize("name", CONFIGS)
def test_compiled_cycle_equals_the_methods_one_by_one(name):
    compiled, python = ClassifierSystem(), MethodByMethod()
    compiled.reset(), python.reset()
    assert compiled._compiled and not python._compiled
    assert run(ClassifierSystem, CONFIGS[name]) == run(MethodByMethod, CONFIGS[name])


def test_overriding_any_cycle_method_turns_the_compiled_cycle_off():
    for name in _CYCLE_METHODS:
        lcs = type("Override", (ClassifierSystem,), {name: lambda self, *args: None})().reset()
        assert not lcs._compiled, name


def test_set_params_reaches_the_compiled_cycle():
    rules = [("00####", "00####", "101010"), ("11####", "11####", "100000")]
    lcs = ClassifierSystem(n_classifiers=2, ga_n_replaced=1, random_state=0, mutespec_threshold=None,
                           cover_effector_probability=0.0, energy_window=1000).reset(rules=rules)
    lcs.set_params(life_tax=0.5)
    lcs.act(0)
    lcs.learn(0.0)
    assert lcs.strength_[1] == 50.0  # the unused classifier paid the new tax


def test_two_draws_across_a_refill_take_the_last_buffered_uniform_first():
    """Conflict resolution and the auction draw one uniform each; with one left in the buffer the
    compiled cycle refills first, and must still use that one before the new block."""
    rules = [("00####", "######", "100000"), ("00####", "######", "101111"),
             ("00####", "######", "010000"), ("00####", "######", "011111")]
    results = []
    for cls in (ClassifierSystem, MethodByMethod):
        lcs = cls(n_classifiers=4, ga_n_replaced=1, random_state=2, inhibition_threshold=None).reset(rules=rules)
        lcs.strength_[:] = [10.0, 30.0, 20.0, 40.0]
        for _ in range(1023):
            lcs._uniform()
        trace = []
        for _ in range(3):
            lcs.act(0)
            trace.append([w.tolist() for w in lcs.winners_])
            lcs.learn(None)
        results.append((trace, lcs._uniform(), lcs.rng_.random()))
    assert results[0] == results[1]
