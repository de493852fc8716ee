"""Speed of the shaping classifier system on the Chase task, against the pure-Python ``xcs`` package.

One cycle is the whole loop: the world builds the sensor message, the classifier system (300
classifiers, 6-bit messages, message list of 1) matches, resolves, auctions and learns, the
mouse moves, the trainer judges the move and the light moves. ``xcs`` (XCS, Wilson 1995) runs the
same Chase world through its Scenario interface with the same population bound (300), the same
6-bit situation and the 16 motor commands as actions. Figures are medians over ``repeats`` runs.
"""

from __future__ import annotations

import os
import random
import statistics
import sys
import time

from shaping import ClassifierSystem
from shaping.chase import ChaseTrainer, ChaseWorld

N_CLASSIFIERS = 300
WARMUP_CYCLES = 1000
TIMED_CYCLES = 5000
XCS_WARMUP_STEPS = 1500
XCS_TIMED_STEPS = 1000


def _shaping_cycles_per_s(lcs: ClassifierSystem, seed: int) -> float:
    world, trainer = ChaseWorld(random_state=seed), ChaseTrainer()
    lcs.set_params(random_state=seed).reset()

    def execute(command: int | None) -> float:
        return trainer.cycle(world, command)

    for _ in range(WARMUP_CYCLES):  # let the population and the match sets reach working size
        lcs.step(world.sense(), execute)
    start = time.perf_counter()
    for _ in range(TIMED_CYCLES):
        lcs.step(world.sense(), execute)
    return TIMED_CYCLES / (time.perf_counter() - start)


def _xcs_steps_per_s(seed: int) -> float:
    import xcs
    from xcs.bitstrings import BitString
    from xcs.scenarios import Scenario

    class ChaseScenario(Scenario):
        """The Chase world as an xcs Scenario: 6-bit sensor message in, 4-bit motor command out."""

        def __init__(self, world: ChaseWorld, n_steps: int) -> None:
            self.world, self.trainer, self.left = world, ChaseTrainer(), n_steps

        @property
        def is_dynamic(self) -> bool:
            return False

        def get_possible_actions(self) -> tuple[int, ...]:
            return tuple(range(16))

        def reset(self) -> None:
            pass

        def sense(self) -> BitString:
            return BitString(format(self.world.sense(), "06b"))

        def execute(self, action: int) -> float:
            self.left -= 1
            return 1.0 if self.trainer.cycle(self.world, action) > 0 else 0.0

        def more(self) -> bool:
            return self.left > 0

    random.seed(seed)  # xcs draws from the global `random` module and offers no seed of its own
    algorithm = xcs.XCSAlgorithm()
    algorithm.max_population_size = N_CLASSIFIERS
    world = ChaseWorld(random_state=seed)
    warmup = ChaseScenario(world, XCS_WARMUP_STEPS)
    model = algorithm.new_model(warmup)
    model.run(warmup, learn=True)
    timed = ChaseScenario(world, XCS_TIMED_STEPS)
    start = time.perf_counter()
    model.run(timed, learn=True)
    return XCS_TIMED_STEPS / (time.perf_counter() - start)


def run(*, repeats: int = 5, progress: bool = False) -> dict:
    """Median cycles per second of ICS and LCS0 on Chase, and of xcs on the same task."""
    if not isinstance(repeats, int) or repeats < 1:
        raise ValueError(f"benchmarks.shaping: repeats={repeats!r} must be a positive int")
    ics, lcs0, xcs_rates = [], [], []
    for r in range(repeats):
        if progress:
            print(f"shaping bench: repeat {r + 1}/{repeats}", file=sys.stderr)
        ics.append(_shaping_cycles_per_s(ClassifierSystem(n_classifiers=N_CLASSIFIERS), seed=r))
        lcs0.append(_shaping_cycles_per_s(ClassifierSystem.lcs0(n_classifiers=N_CLASSIFIERS), seed=r))
        xcs_rates.append(_xcs_steps_per_s(seed=r))
    cycles_per_s = statistics.median(ics)
    xcs_steps_per_s = statistics.median(xcs_rates)
    return {
        "task": "Chase, 300 classifiers, 6-bit messages, message list 1",
        "cycles_per_s": round(cycles_per_s),
        "lcs0_cycles_per_s": round(statistics.median(lcs0)),
        "xcs_steps_per_s": round(xcs_steps_per_s),
        "ratio_vs_xcs": round(cycles_per_s / xcs_steps_per_s, 1),
        "repeats": repeats,
        "cpu_count": os.cpu_count(),
    }
