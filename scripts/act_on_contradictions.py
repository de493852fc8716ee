"""What acting on the flagged contradictions buys in the novices study, and what pruning chosen by
cross-validation does to each state's tree (docs/studies.md).

Each of the study's people (``hfa study novices`` with the defaults, seed 0) teaches as in the
study; then, as a person reading ``hfa library show`` or the panel's tree view before saving, drops
the examples a flag points at: in a group with a majority, every outvoted label; in a tie of two
examples from consecutive directives (a press corrected at once), the earlier one; any other tie
is left (nothing tells the slip). The automaton is refitted, its transition function compared with
the taught one on a grid of ``ball_x`` (0 to 640 px in 0.01 px steps, and the ball out of view), and
only an automaton whose function changed is evaluated again, as the study does (the same starts,
trials and seeds), with its ratio to the oracle beside the taught automaton's. Per state, the
taught examples are also fitted with ``ccp_alpha="cv"``: nodes, what was chosen, and the CPU time
of one fit against the unpruned one.

    python scripts/act_on_contradictions.py --demonstrators 6 --starts 1,2,3 --trials 2 --json

Prints one line per person (or one JSON object with --json).
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from hfa.learners import Contradiction, TransitionTree
from teleop import worlds
from teleop.evaluation import oracle_times, run_trials_from
from teleop.recording import BALL_SERVO_FEATURES, BALL_SERVO_STATES
from teleop.session import Session
from teleop.studies import novices


def slips(flags: list[Contradiction]) -> list:
    """The examples a person acting on ``flags`` drops (the rule above)."""
    drop = []
    for c in flags:
        sizes = {len(group) for group in c.labels.values()}
        if len(sizes) > 1:
            drop += [e for group in c.labels.values() if len(group) < max(sizes) for e in group]
        elif len(c.examples) == 2 and abs(c.examples[0].directive - c.examples[1].directive) == 1:
            drop.append(min(c.examples, key=lambda e: e.directive))
    return drop  # every example is in one group at most, so none is dropped twice


def _cpu_ms(fit, repeats: int = 3) -> float:
    samples = []
    for _ in range(repeats):
        t0 = time.process_time()
        fit()
        samples.append(time.process_time() - t0)
    return round(1e3 * statistics.median(samples), 1)


def pruning(auto) -> dict:
    """Per state: examples, nodes unpruned and with ccp_alpha="cv", the choice, and the fit CPU ms of each."""
    groups: dict[str, tuple[list, list]] = {}
    for e in auto.examples:
        X, y = groups.setdefault(e.state, ([], []))
        X.append(auto.encoder.encode(e.features))
        y.append(e.next_state)
    out = {}
    for state, (X, y) in sorted(groups.items()):
        plain, cv = TransitionTree().fit(X, y), TransitionTree(ccp_alpha="cv").fit(X, y)
        out[state] = {"n_examples": len(y), "nodes": len(plain.feature_), "nodes_cv": len(cv.feature_), "cv": cv.cv_,
                      "fit_cpu_ms": _cpu_ms(lambda: TransitionTree().fit(X, y)),
                      "fit_cpu_ms_cv": _cpu_ms(lambda: TransitionTree(ccp_alpha="cv").fit(X, y))}
    return out


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--demonstrators", type=int, default=6)
    p.add_argument("--starts", default="1,2,3")
    p.add_argument("--trials", type=int, default=2)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--json", action="store_true")
    args = p.parse_args()
    spec = novices.study_world()
    starts = [worlds.check_start(s, "starts") for s in worlds.parse_starts(args.starts)]
    oracle = oracle_times(spec, starts, trials=args.trials, seed=args.seed, time_limit_s=90.0, n_jobs=1, progress=False)
    grid = [{"ball_x": float(x), "ball_visible": True, "done": False, "failed": False} for x in np.arange(0.0, 640.005, 0.01)]
    grid.append({"ball_x": -1.0, "ball_visible": False, "done": False, "failed": False})
    world = worlds.make_world(spec)
    rows = []
    for i, person in enumerate(novices.demonstrators(args.demonstrators, seed=args.seed)):
        with tempfile.TemporaryDirectory() as tmp:
            taught = novices.teach(person, world=spec, budget_s=300.0, seed=person.seed, library=Path(tmp) / "library.json")["automaton"]
        session = Session(world, name="ball_servo", states=BALL_SERVO_STATES, features=BALL_SERVO_FEATURES,
                          examples=taught.examples.to_list())
        flags = session.contradictions()
        drop = slips(flags)
        session.forget(drop)
        acted = session.automaton.fit()
        changed = sum(taught.transition(s, v) != acted.transition(s, v) for s in taught.learner.trees_ for v in grid)
        row = {"demonstrator": i, "profile": person.profile.name, "n_examples": len(taught.examples), "n_flags": len(flags),
               "n_dropped": len(drop), "grid_points_changed": changed, "flags": [c.text() for c in flags],
               "pruning": pruning(taught)}
        if changed:
            for key, auto in (("taught", taught), ("acted", acted)):
                trials = run_trials_from(auto, world=spec, starts=starts, trials=args.trials, seed=args.seed, time_limit_s=90.0,
                                         n_jobs=1, progress=False)
                figures = novices._figures(trials, starts, oracle)
                row[key] = {"success_rate": figures["success_rate"], "median_time_ratio_to_oracle": figures["median_time_ratio_to_oracle"]}
        session.close()
        rows.append(row)
        if not args.json:
            print(json.dumps({k: v for k, v in row.items() if k != "flags"}), flush=True)
    worlds.close(world)
    if args.json:
        print(json.dumps({"demonstrators": rows}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
