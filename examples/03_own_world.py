"""Bring your own world: a corridor with a lamp, registered, checked, taught and judged.

A world is a small class: it declares its features and targets, reports the features, moves by
ticks and is reset with a seed and one start option. This one is a corridor 20 cells long; the
robot sees how far the lamp is (``lamp_cells``, negative behind it) and must stop under it. Its
body has three actions of its own, ``step``, ``back`` and ``stand``, made atomic behaviours by
:func:`hfa.behaviors.action`; a ground truth says when a run succeeded. ``hfa.registry.register``
gives it an id with declared parameters, as a package would through the ``hfa.worlds`` entry
points (``docs/worlds.md``). Run: ``.venv/bin/python examples/03_own_world.py``
"""

import numpy as np

from hfa import Automaton, Trainer
from hfa.behaviors import action, make_atomic
from hfa.features import continuous
from hfa.registry import Param, make, register
from hfa.testing import check_world
from hfa.world import GroundTruth, Truth, World

ACTIONS = (action("step"), action("back"), action("stand"))  # the body's own atomic behaviours, registered by name


class CorridorBody:
    """Holds the action of the next ticks (None: stand)."""

    def __init__(self) -> None:
        self.action = None

    def perform(self, name) -> None:
        self.action = name


class CorridorWorld(World, GroundTruth):
    """A corridor of ``length`` cells with a lamp; the robot starts at a seeded cell, or at ``options["start"]``."""

    def __init__(self, *, length: int = 20) -> None:
        self.length = length
        self.tick_s = 0.5
        self.body = CorridorBody()
        self.reset(seed=0)

    @property
    def features(self):
        return (continuous("lamp_cells"),)

    @property
    def behaviors(self):
        return ("idle", "step", "back", "stand")

    @property
    def starts(self):
        return {"near": 2, "far": self.length - 1}

    def reset(self, *, seed=None, options=None):
        rng = np.random.default_rng(seed)
        start = (options or {}).get("start")
        self.lamp = int(rng.integers(self.length))
        self.robot = self.starts[start] if start in self.starts else int(rng.integers(self.length))
        self.body.action, self.n_ticks = None, 0

    def observe(self):
        return {"lamp_cells": float(self.lamp - self.robot)}

    def tick(self):
        move = {"step": 1, "back": -1}.get(self.body.action, 0)
        self.robot = min(self.length - 1, max(0, self.robot + move))
        self.n_ticks += 1

    @property
    def time_s(self):
        return self.n_ticks * self.tick_s

    def truth(self):
        return Truth(success=self.robot == self.lamp and self.body.action == "stand", progress=abs(self.lamp - self.robot))


class Teacher:
    """Step toward the lamp, stop under it: decided from the feature alone."""

    def choose(self, current, features):
        d = features["lamp_cells"]
        return "step" if d > 0 else "back" if d < 0 else "stand"


def main() -> None:
    register("examples/Corridor-v0", "__main__:CorridorWorld", params=(Param("length", "int", 20, 2, 1000, doc="cells"),))
    world = make("examples/Corridor-v0", length=30)
    check_world(world)  # the contract every registered world keeps

    auto = Automaton("to_lamp", {"step": make_atomic("step"), "back": make_atomic("back"), "stand": make_atomic("stand")}, world.features)
    trainer = Trainer(auto, world)
    for seed in range(8):  # two episodes where the teacher directs every move, then six where it corrects
        world.reset(seed=seed)
        trainer.restart()
        trainer.test() if seed >= 2 else trainer.train()
        for _ in range(60):
            want = Teacher().choose(auto.current, world.observe())
            if want != auto.current:
                trainer.direct(want)  # while testing: a correction, and back to training...
                if seed >= 2:
                    trainer.test()  # ...so refit and let it drive again
            trainer.step()
    auto.fit()

    successes = 0
    for seed in range(100, 120):  # unseen seeds: the automaton drives, the ground truth judges
        world.reset(seed=seed)
        auto.start(world)
        for _ in range(80):
            auto.pulse(world)
            world.tick()
        successes += world.truth().success  # judged while the automaton still runs
        auto.stop(world)
    print(f"to_lamp: {len(auto.examples)} examples, {successes}/20 unseen corridors ended under the lamp")


if __name__ == "__main__":
    main()
