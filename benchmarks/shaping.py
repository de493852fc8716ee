"""Speed of the shaping classifier system on the Chase task, against the pure-Python ``xcs`` package.

One cycle is the whole loop: the world builds the sensor message, the classifier system (300
classifiers, 6-bit messages, message list of 1) matches, resolves, auctions and learns, the
mouse moves, the trainer judges the move and the light moves. ``xcs`` (XCS, Wilson 1995) runs the
same Chase world through its Scenario interface with the same population bound (300), the same
6-bit situation and the 16 motor commands as actions. Figures are medians over ``repeats`` runs,
each run timing ICS, LCS0 and xcs one after the other. A run's rate is that of its fastest chunk
in CPU seconds of this process (the machine is shared, so wall-clock rates swing with other
people's jobs); the ``_wall`` keys give the wall-clock rates of all chunks of the same runs.
"""

from __future__ import annotations

import os
import random
import statistics
import sys
import time

import numpy as np

from shaping import ClassifierSystem
from shaping.chase import ChaseTask, RPChase

N_CLASSIFIERS = 300
WARMUP_CYCLES = 1000
N_CHUNKS = 10
CHUNK_CYCLES = 500
XCS_WARMUP_STEPS = 1500
XCS_CHUNK_STEPS = 100


def _rates(run_chunk, chunk: int) -> tuple[float, float]:
    """(fastest of N_CHUNKS chunks per CPU second, all chunks per wall-clock second).

    The fastest chunk is the estimate least disturbed by other jobs on the shared machine, as
    timeit recommends the minimum of repeated timings.
    """
    best, wall = 0.0, time.perf_counter()
    for _ in range(N_CHUNKS):
        cpu = time.process_time()
        run_chunk()
        best = max(best, chunk / max(time.process_time() - cpu, 1e-9))
    return best, chunk * N_CHUNKS / (time.perf_counter() - wall)


def _shaping_cycles_per_s(lcs: ClassifierSystem, seed: int) -> tuple[float, float]:
    world, trainer = ChaseTask(random_state=seed), RPChase()
    lcs.set_params(random_state=seed).reset()

    def execute(command: int | None) -> float:
        return trainer.cycle(world, command)

    def cycles(n: int) -> None:
        for _ in range(n):
            lcs.step(world.sense(), execute)

    cycles(WARMUP_CYCLES)  # let the population and the match sets reach working size
    return _rates(lambda: cycles(CHUNK_CYCLES), CHUNK_CYCLES)


class _StimulusResponse:
    """A same-size task for both systems: a uniformly random 6-bit situation each step, 16 actions,
    reward iff the action is the situation's low four bits. Its 64 situations keep xcs's population
    of distinct rules near its 300 bound, where Chase's 4 situations let xcs merge it into few."""

    def __init__(self, seed: int) -> None:
        self._situations = np.random.default_rng(seed).integers(0, 64, size=1 << 16).tolist()
        self._t = 0

    def sense(self) -> int:
        self._t += 1
        return self._situations[self._t % len(self._situations)]

    def execute(self, action: int | None) -> float:
        return 10.0 if action == self._situations[self._t % len(self._situations)] % 16 else -15.0


def _sr_cycles_per_s(seed: int) -> tuple[float, float]:
    task = _StimulusResponse(seed)
    lcs = ClassifierSystem(n_classifiers=N_CLASSIFIERS, random_state=seed).reset()

    def cycles(n: int) -> None:
        for _ in range(n):
            lcs.step(task.sense(), task.execute)

    cycles(WARMUP_CYCLES)
    return _rates(lambda: cycles(CHUNK_CYCLES), CHUNK_CYCLES)


def _xcs_steps_per_s(seed: int, task: str) -> tuple[float, float]:
    """xcs on ``task`` ("chase" or "stimulus-response"), population bound 300, after a warm-up."""
    import xcs
    from xcs.bitstrings import BitString
    from xcs.scenarios import Scenario

    class Steps(Scenario):
        """``n_steps`` of a task given by sense() -> 6-bit int and execute(action) -> reward."""

        def __init__(self, sense, execute, n_steps: int) -> None:
            self._sense, self._execute, self.left = sense, execute, n_steps

        @property
        def is_dynamic(self) -> bool:
            return False

        def get_possible_actions(self) -> tuple[int, ...]:
            return tuple(range(16))

        def reset(self) -> None:
            pass

        def sense(self) -> BitString:
            return BitString(format(self._sense(), "06b"))

        def execute(self, action: int) -> float:
            self.left -= 1
            return 1.0 if self._execute(action) > 0 else 0.0

        def more(self) -> bool:
            return self.left > 0

    if task == "chase":
        world, trainer = ChaseTask(random_state=seed), RPChase()
        sense, execute = world.sense, lambda action: trainer.cycle(world, action)
    else:
        sr = _StimulusResponse(seed)
        sense, execute = sr.sense, sr.execute
    random.seed(seed)  # xcs draws from the global `random` module and offers no seed of its own
    algorithm = xcs.XCSAlgorithm()
    algorithm.max_population_size = N_CLASSIFIERS
    warmup = Steps(sense, execute, XCS_WARMUP_STEPS)
    model = algorithm.new_model(warmup)
    model.run(warmup, learn=True)
    return _rates(lambda: model.run(Steps(sense, execute, XCS_CHUNK_STEPS), learn=True), XCS_CHUNK_STEPS)


def run(*, repeats: int = 5, progress: bool = False) -> dict:
    """Median cycles per second of ICS and LCS0 on Chase, and of xcs on the same task."""
    if not isinstance(repeats, int) or repeats < 1:
        raise ValueError(f"benchmarks.shaping: repeats={repeats!r} must be a positive int")
    ics, lcs0, sr, xcs_sr, xcs_chase = [], [], [], [], []
    for r in range(repeats):
        if progress:
            print(f"shaping bench: repeat {r + 1}/{repeats}", file=sys.stderr)
        ics.append(_shaping_cycles_per_s(ClassifierSystem(n_classifiers=N_CLASSIFIERS), seed=r))
        lcs0.append(_shaping_cycles_per_s(ClassifierSystem.lcs0(n_classifiers=N_CLASSIFIERS), seed=r))
        sr.append(_sr_cycles_per_s(seed=r))
        xcs_sr.append(_xcs_steps_per_s(seed=r, task="stimulus-response"))
        xcs_chase.append(_xcs_steps_per_s(seed=r, task="chase"))

    def median(rates: list[tuple[float, float]], clock: int = 0) -> float:
        return statistics.median(rate[clock] for rate in rates)

    return {
        "task": "Chase (ICS, 300 classifiers, 6-bit messages, message list 1); xcs: same size, 64 situations",
        "cycles_per_s": round(median(ics)),
        "lcs0_cycles_per_s": round(median(lcs0)),
        "xcs_steps_per_s": round(median(xcs_sr)),
        "ratio_vs_xcs": round(median(ics) / median(xcs_sr), 1),
        "sr_cycles_per_s": round(median(sr)),
        "sr_ratio_vs_xcs": round(median(sr) / median(xcs_sr), 1),
        "xcs_chase_steps_per_s": round(median(xcs_chase)),
        "chase_ratio_vs_xcs": round(median(ics) / median(xcs_chase), 1),
        "cycles_per_s_wall": round(median(ics, 1)),
        "xcs_steps_per_s_wall": round(median(xcs_sr, 1)),
        "ratio_vs_xcs_wall": round(median(ics, 1) / median(xcs_sr, 1), 1),
        "clock": "fastest chunk, process CPU time (all chunks, wall-clock, in *_wall)",
        "repeats": repeats,
        "cpu_count": os.cpu_count(),
    }
