"""An installed package adds a world and an atomic behaviour through the ``hfa.worlds`` and
``hfa.behaviors`` entry points alone: a module and its ``*.dist-info`` (what pip installs) in a
temporary directory on ``PYTHONPATH``, seen by ``hfa worlds``, taught, saved and run by ``hfa eval``
in fresh processes (the entry points are read once per process)."""

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

PLUGIN = textwrap.dedent('''
    """A line of cells; the robot hops right until it is on the goal cell."""
    import numpy as np

    from hfa.behaviors.base import Behavior
    from hfa.features import continuous
    from hfa.registry import Param, register
    from hfa.world import GroundTruth, Truth, World


    class Hop(Behavior):
        """One cell to the right on every tick it runs."""

        name = "hop"

        def on_start(self, world):
            world.body.hopping = True

        def on_pulse(self, world):
            world.body.hopping = True

        def on_stop(self, world):
            world.body.hopping = False


    class Body:
        hopping = False


    class LineWorld(World, GroundTruth):
        def __init__(self, *, length=8):
            self.length, self.tick_s, self.body = length, 0.5, Body()
            self.reset(seed=0)

        @property
        def features(self):
            return (continuous("cells_to_goal"),)

        @property
        def behaviors(self):
            return ("idle", "hop")

        def reset(self, *, seed=None, options=None):
            start = (options or {}).get("start")
            self.cell = int(start[0]) if start is not None else int(np.random.default_rng(seed).integers(self.length - 1))
            self.body.hopping, self.n_ticks = False, 0

        def observe(self):
            return {"cells_to_goal": float(self.length - 1 - self.cell)}

        def tick(self):
            self.cell = min(self.length - 1, self.cell + self.body.hopping)
            self.n_ticks += 1

        @property
        def time_s(self):
            return self.n_ticks * self.tick_s

        def truth(self):
            return Truth(success=self.cell == self.length - 1, progress=float(self.length - 1 - self.cell))


    def register_worlds():
        register("plugdemo/Line-v0", "plugdemo:LineWorld", doc="A line of cells to hop along.",
                 params=(Param("length", "int", 8, 2, 100, doc="cells"),))
''')

ENTRY_POINTS = """\
[hfa.worlds]
plugdemo = plugdemo:register_worlds

[hfa.behaviors]
plugdemo = plugdemo:Hop
"""

TEACH = textwrap.dedent('''
    import sys
    from hfa import Automaton, Trainer, registry
    from hfa.behaviors import make_atomic
    from hfa.library import Library
    from hfa.testing import check_world

    world = registry.make("plugdemo/Line-v0", length=6)
    check_world(world)
    auto = Automaton("hopper", {"hop": make_atomic("hop")}, world.features)
    trainer = Trainer(auto, world)
    world.reset(seed=0)
    trainer.restart()
    trainer.train()
    trainer.direct("hop")
    for _ in range(3):
        trainer.step()
    auto.fit()
    Library(sys.argv[1]).save(auto)
''')


@pytest.fixture
def site(tmp_path):
    """The package as pip would leave it: the module and its metadata, nothing registered by hand."""
    (tmp_path / "plugdemo.py").write_text(PLUGIN)
    info = tmp_path / "plugdemo-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: plugdemo\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(ENTRY_POINTS)
    return tmp_path


def run(site, *args):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(site), os.environ.get("PYTHONPATH", "")]).rstrip(os.pathsep)}
    done = subprocess.run(args, capture_output=True, text=True, env=env, cwd=site, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "skipping" not in done.stderr, done.stderr  # a broken plugin is only reported
    return done.stdout


def test_an_installed_package_adds_a_world_and_a_behaviour_through_entry_points(site):
    hfa = [sys.executable, "-m", "hfa.cli"]
    listed = {w["id"]: w for w in json.loads(run(site, *hfa, "worlds", "--json"))["worlds"]}
    line = listed["plugdemo/Line-v0"]
    assert "error" not in line and line["behaviors"] == ["idle", "hop"]
    assert line["params"] == [{"name": "length", "type": "int", "default": 8, "doc": "cells", "range": [2, 100]}]
    run(site, sys.executable, "-c", TEACH, str(site / "lib.json"))  # "hop" found through hfa.behaviors
    figures = json.loads(run(site, *hfa, "eval", "hopper", "--library", str(site / "lib.json"), "--world", "plugdemo/Line-v0",
                             "--param", "length=6", "--starts", "random", "--trials", "3", "--time-limit", "10", "--jobs", "1",
                             "--json").strip().splitlines()[-1])
    assert figures["success_rate"] == 1.0 and figures["per_start"]["random"]["n_trials"] == 3
