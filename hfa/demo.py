"""``hfa demo``: learn the paper's 4-state ball-servoing automaton in the toy world.

A scripted demonstrator (the forwardL/forwardR protocol) trains the automaton over a few seeded
episodes; the learned automaton then runs on its own from new seeded starts, side by side with the
same examples learned as a stateless policy, which shows why state helps when the ball leaves the
view.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from typing import Any

from hfa.automaton import Automaton
from hfa.behaviors.atomic import TurnLeft, TurnRight, WalkForward
from hfa.demonstrators import ForwardLRDemonstrator
from hfa.learners.transition import TransitionLearner
from hfa.runner import run_trials
from hfa.toy import FEATURES, ToyWorld
from hfa.training import Trainer


def ball_servo_automaton(*, stateless: bool = False, name: str = "ball_servo") -> Automaton:
    """The paper's automaton: left, right, forwardL and forwardR over the ball features."""
    # The ball's x and visibility are the features the servoing needs; its size would let the
    # trees split on distance, which few demonstrations cannot cover (see docs/decisions.md).
    states = {"left": TurnLeft(), "right": TurnRight(), "forwardL": WalkForward(), "forwardR": WalkForward()}
    return Automaton(name, states, (FEATURES[0], FEATURES[2]), learner=TransitionLearner(stateless=stateless))


def demonstrate(automaton: Automaton, world: ToyWorld, *, seeds: list[int], n_training: int,
                time_limit_s: float = 60.0, demonstrator=None) -> Automaton:
    """Train ``automaton`` with the scripted demonstrator, one episode per seed; returns it fitted.

    The first ``n_training`` episodes are pure training (the demonstrator directs every move); in
    the others the automaton drives and the demonstrator corrects it whenever it disagrees, as the
    paper's demonstrators did in testing mode. ``demonstrator.choose(current, features)`` gives
    the state to direct (default: the forwardL/forwardR protocol).
    """
    trainer = Trainer(automaton, world)
    demonstrator = demonstrator or ForwardLRDemonstrator()
    for episode, seed in enumerate(seeds):
        world.reset(seed=seed)
        trainer.restart()
        if episode >= n_training:
            trainer.test()
        while world.time_s < time_limit_s and not world.reached():
            want = demonstrator.choose(automaton.current, world.observe())
            if want != automaton.current:
                trainer.direct(want)
                if episode >= n_training:
                    trainer.test()
            trainer.step()
    return automaton.fit()


def run_episode(automaton: Automaton, world: ToyWorld, *, time_limit_s: float) -> dict[str, Any]:
    """Let the automaton drive until the ball is reached or time runs out."""
    automaton.start(world)
    while world.time_s < time_limit_s and not world.reached():
        automaton.pulse(world)
        world.tick()
    automaton.stop(world)
    return {"reached": world.reached(), "time_s": round(world.time_s, 3), "final_distance_m": round(world.distance(), 3)}


TRAINING_SEEDS = list(range(1000, 1012))


def train(*, stateless: bool = False) -> Automaton:
    """The automaton learned from the standard scripted demonstration (12 episodes, 6 corrected)."""
    return demonstrate(ball_servo_automaton(stateless=stateless), ToyWorld(), seeds=TRAINING_SEEDS, n_training=6)


def _trial(seed: int, *, automaton: Automaton, start: str, time_limit_s: float) -> dict[str, Any]:
    world = ToyWorld()
    world.reset(seed=seed, options={"start": start})
    return run_episode(automaton, world, time_limit_s=time_limit_s)


def compare(n_starts: int, *, seed: int = 0, start: str = "side", time_limit_s: float = 120.0, progress: bool = True,
            automaton: Automaton | None = None) -> dict[str, Any]:
    """Success rate and median time of the stateful automaton and of the stateless policy.

    ``automaton`` is the stateful one if already trained (by :func:`train`); the stateless policy
    is always learned here from the same demonstration.
    """
    out: dict[str, Any] = {"n_starts": n_starts, "seed": seed, "start": start}
    for label, stateless in (("hfa", False), ("stateless", True)):
        auto = automaton if automaton is not None and not stateless else train(stateless=stateless)
        trials = run_trials(_trial, n_starts, seed=seed, n_jobs=1, progress=progress, description=label,
                            automaton=auto, start=start, time_limit_s=time_limit_s)
        times = [t["time_s"] for t in trials if t["reached"]]
        out[label] = {"success_rate": len(times) / n_starts, "median_time_s": statistics.median(times) if times else None,
                      "n_examples": len(auto.examples)}
    return out


def _main(args: argparse.Namespace) -> int:
    auto = train()
    figures = compare(args.starts, seed=args.seed, progress=not args.json, automaton=auto)
    figures["n_examples"] = len(auto.examples)
    if args.library:
        from hfa.library import Library

        Library(args.library).save(auto)
        figures["saved_to"] = args.library
    if args.json:
        print(json.dumps(figures))
    else:
        print(f"trained {auto.name!r} from {len(auto.examples)} examples ({len(TRAINING_SEEDS)} demonstrated episodes)")
        for label in ("hfa", "stateless"):
            r = figures[label]
            print(f"{label:>9}: reached the ball in {r['success_rate']:.0%} of {args.starts} starts, median {r['median_time_s']} s")
        if args.library:
            print(f"saved to {args.library}", file=sys.stderr)
    return 0


def add_parser(subparsers) -> None:
    """Register ``hfa demo``."""
    p = subparsers.add_parser("demo", help="learn the 4-state ball-servo automaton in the toy world")
    p.add_argument("--starts", type=int, default=40, help="seeded starts to evaluate from")
    p.add_argument("--seed", type=int, default=0, help="seed of the first start")
    p.add_argument("--library", help="also save the learned automaton to this library file")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_main)
