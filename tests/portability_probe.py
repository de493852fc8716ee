"""Digests of every fixed-seed result the project pins or replays, printed as one JSON object.

``tests/test_portability.py`` runs this in subprocesses under other CPU feature levels and compares
the digests. Run it by hand as ``python tests/portability_probe.py [--part NAME]``.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[0] = str(ROOT)  # not tests/, whose hfa/, shaping/ ... folders would shadow the packages
sys.path.append(str(ROOT / "tests" / "shaping"))


def _digest(value) -> str:
    """SHA-256 (16 hex digits) of a JSON-able value; floats by their exact repr."""
    return hashlib.sha256(json.dumps(value, sort_keys=True).encode()).hexdigest()[:16]


def shaping_fingerprints() -> dict[str, str]:
    """The classifier-system fingerprints of ``tests/shaping/test_lcs_fingerprint.py``."""
    from test_lcs_fingerprint import CONFIGS, fingerprint

    return {name: fingerprint(params) for name, (params, _) in CONFIGS.items()}


def shaping_experiments() -> str:
    """Short trials of the Table 4.2/4.5, CFE, ICS and Table 5.1 experiments (their tables' rows)."""
    from shaping import experiments, reproductions as r

    rows = {
        "4.2": experiments.chase_performance(seed=1, message_list_length=2, n_learning_cycles=300, n_test_cycles=200),
        "4.5": r.chase_escape_trial(1, condition="holistic-switch", cycles=400, test_cycles=200),
        "cfe": r.cfe_trial(1, condition="two-level-switch-modular", cycles=300, test_cycles=200),
        "ics": {k: v for k, v in r.chase_lcs_trial(1, variant="LCS0+energy+mutespec", cycles=600).items()
                if k != "cycles_per_s"},
        "5.1": r.search_trial(1, granularity=4, cycles=300),
    }
    return _digest(rows)


def hfa_trees() -> str:
    """The toy-world demo's fitted automaton, as the library file stores it (the trees' node arrays)."""
    from hfa import demo
    from hfa.library import Library

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "lib.json"
        Library(path).save(demo.train())
        return _digest(json.loads(path.read_text()))


def humanoid_trajectory() -> dict[str, str]:
    """The features seen and the ground-truth poses while the humanoid walks, turns and walks,
    with servo noise (a seeded random stream) on: the poses exactly, and in micrometres and
    microradians (see ``LIBM_LEVELS`` in ``tests/test_portability.py``)."""
    from hfa.world import Motion
    from humanoid.world import HumanoidWorld

    world = HumanoidWorld(seed=5, servo_noise=True)
    try:
        world.reset(seed=5, options={"start": 1})
        features, poses = [], []
        for motion, ticks in ((Motion.FORWARD, 20), (Motion.LEFT, 15), (Motion.FORWARD, 15)):
            world.body.locomote(motion)
            for _ in range(ticks):
                world.tick()
                features.append(world.observe())
                poses.append(world.robot.base_pose())
        return {"features": _digest(features), "poses_um": _digest([[round(v, 6) for v in p] for p in poses]),
                "poses_bits": _digest(poses)}
    finally:
        world.close()


def demo_replay(name: str = "ball-servo") -> dict:
    """``hfa replay demos/NAME.json``: whether every replayed example equals the recorded one, and
    the digest of the automaton saved."""
    from teleop.demonstration import load, replay

    with tempfile.TemporaryDirectory() as tmp:
        library = Path(tmp) / "lib.json"
        phases = replay(load(ROOT / "demos" / f"{name}.json"), library=library)
        return {"examples_match": all(p["examples_match"] for p in phases),
                "library": _digest(json.loads(library.read_text()))}


PARTS = {"shaping_fingerprints": shaping_fingerprints, "shaping_experiments": shaping_experiments,
         "hfa_trees": hfa_trees, "humanoid_trajectory": humanoid_trajectory, "demo_replay": demo_replay}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--part", action="append", choices=sorted(PARTS), help="only these parts (repeatable)")
    args = parser.parse_args()
    print(json.dumps({name: PARTS[name]() for name in args.part or PARTS}))


if __name__ == "__main__":
    main()
