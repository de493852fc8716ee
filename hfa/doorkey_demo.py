"""Teaching MiniGrid DoorKey: one ``go_to(target)`` used three times, against a monolithic automaton.

The scripted demonstrators decide from the features alone, the way a person watching the grid
would: :func:`navigate` turns toward the target and walks (walking on while the way ahead is free
and the target is still ahead, turning toward its side otherwise). ``go_to`` is taught once, in
episodes that begin where each of its three uses begins (the world's starts ``key``, ``door`` and
``goal``), and is then a state three times over in the top-level automaton ``doorkey``:
go_to(key), pickup, go_to(door), toggle, go_to(goal), forward (the last step onto the goal).
The monolithic automaton ``doorkey_flat`` learns the whole task over the atomic actions, with the
same features bound to each target, from the same episodes.

``hfa doorkey`` teaches both with growing numbers of episodes and evaluates each on unseen seeds:
success rate, median steps to the goal, and the examples each needed.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from dataclasses import dataclass
from typing import Any, Mapping

from hfa.automaton import FLAGS, START, Automaton, FeatureUse, State
from hfa.behaviors.atomic import make_atomic
from hfa.doorkey import FEATURES, TARGETS, DoorKeyWorld
from hfa.training import Trainer

FREE = ("empty", "door_open", "goal")
GO_TO_STATES = ("left", "right", "forward")
_BY_NAME = {f.name: f for f in FEATURES}


def go_to_automaton(name: str = "go_to") -> Automaton:
    """``go_to(target)``: left, right and forward over where the target is and what is ahead."""
    uses = [FeatureUse(_BY_NAME[n], {"target": "$target"}) for n in ("facing", "ahead_cells", "right_cells")] + [FeatureUse(_BY_NAME["ahead"])]
    return Automaton(name, {s: make_atomic(s) for s in GO_TO_STATES}, uses, parameters=("target",))


def doorkey_automaton(go_to: Automaton, name: str = "doorkey") -> Automaton:
    """The top level: go_to(key), pickup, go_to(door), toggle, go_to(goal), forward."""
    states = {"go_key": State(go_to, {"target": "key"}), "pickup": make_atomic("pickup"), "go_door": State(go_to, {"target": "door"}),
              "toggle": make_atomic("toggle"), "go_goal": State(go_to, {"target": "goal"}), "forward": make_atomic("forward")}
    return Automaton(name, states, [FeatureUse(_BY_NAME["visible"], {"target": "key"}), FeatureUse(_BY_NAME["ahead"])])


def flat_automaton(name: str = "doorkey_flat") -> Automaton:
    """The monolithic automaton: the atomic actions over every feature bound to every target."""
    uses = [FeatureUse(_BY_NAME[n], {"target": t}) for t in TARGETS for n in ("facing", "ahead_cells", "right_cells")]
    uses += [FeatureUse(_BY_NAME["visible"], {"target": "key"}), FeatureUse(_BY_NAME["ahead"]), FeatureUse(_BY_NAME["door_open"])]
    return Automaton(name, {s: make_atomic(s) for s in (*GO_TO_STATES, "pickup", "toggle")}, uses)


def navigate(current: str, facing: bool, ahead_cells: float, right_cells: float, ahead: str) -> str:
    """The go-to rule: at the target, done; walk while it is ahead and the way is free; else turn toward its side."""
    if facing:
        return "done"
    if ahead_cells > 0 and ahead in FREE:
        return "forward"
    return "right" if right_cells > 0 or (right_cells == 0 and current != "left") else "left"


class GoToDemonstrator:
    """Teaches ``go_to(target)`` from its own feature vector (keys bound to ``$target``)."""

    def choose(self, current: str, features: Mapping[str, Any]) -> str:
        def f(name: str) -> Any:
            return features[f"{name}(target=$target)"]

        return navigate(current, f("facing"), f("ahead_cells"), f("right_cells"), features["ahead"])


class DoorKeyDemonstrator:
    """Teaches the top level from the ``done`` flag, whether the key is in view and what is ahead."""

    NEXT = {START: "go_key", "go_key": "pickup", "go_door": "toggle", "go_goal": "forward"}

    def choose(self, current: str, features: Mapping[str, Any]) -> str:
        if current == START or (current in self.NEXT and features["done"]):
            return self.NEXT[current]
        if current == "pickup" and not features["visible(target=key)"]:
            return "go_door"
        if current == "toggle" and features["ahead"] == "door_open":
            return "go_goal"
        return current


class FlatDemonstrator:
    """Teaches the whole task over atomic actions: the same rule, aimed at the key, the door or the goal."""

    ACT = {"key": "pickup", "door": "toggle", "goal": "forward"}

    def choose(self, current: str, features: Mapping[str, Any]) -> str:
        target = "key" if features["visible(target=key)"] else ("door" if not features["door_open"] else "goal")
        move = navigate(current, *(features[f"{n}(target={target})"] for n in ("facing", "ahead_cells", "right_cells")), features["ahead"])
        return self.ACT[target] if move == "done" else move


@dataclass(frozen=True)
class Episode:
    """One teaching episode: the world's seed and start, the binding of ``go_to``, and whether the automaton drives."""

    seed: int
    start: str
    target: str | None = None
    test: bool = False


def go_to_plan(n_episodes: int, *, first_seed: int = 100) -> list[Episode]:
    """Episodes cycling through the three uses' starts; the first three direct every move, later ones correct."""
    return [Episode(first_seed + i, TARGETS[i % 3], TARGETS[i % 3], test=i >= 3) for i in range(n_episodes)]


TOP_PLAN = [Episode(200, "key"), Episode(201, "key", test=True)]
GO_TO_EPISODES = 18
"""Episodes of the shipped go_to demonstration (``hfa doorkey`` shows it is about where the hierarchy reaches 100%)."""
MAX_STEPS = 200


def teach(automaton: Automaton, world: DoorKeyWorld, demonstrator, plan: list[Episode], *, ends_with_flag: bool) -> Automaton:
    """Teach ``automaton`` over ``plan``; returns it fitted.

    An episode ends when the automaton raises its done flag (``ends_with_flag``), when the episode
    is over in the world, or after :data:`MAX_STEPS` ticks.
    """
    trainer = None
    for episode in plan:
        world.reset(seed=episode.seed, options={"start": episode.start})
        bindings = {"target": episode.target} if episode.target else {}
        if trainer is None:
            trainer = Trainer(automaton, world, bindings=bindings)
        else:
            trainer.restart(bindings)
        trainer.test() if episode.test else trainer.train()
        for tick in range(MAX_STEPS):
            if world.terminated or world.truncated:
                break
            if not (episode.test and tick == 0):  # in testing the automaton makes its own first move
                want = demonstrator.choose(automaton.current, automaton.observe(world))
                if want != automaton.current:
                    trainer.direct(want)
                    if want in FLAGS:
                        break
                    if episode.test:
                        trainer.test()
            trainer.step()
            if ends_with_flag and automaton.done:
                break
    return automaton.fit()


def run_task(automaton: Automaton, world: DoorKeyWorld, seed: int, *, max_ticks: int = 400) -> dict[str, Any]:
    """Let ``automaton`` drive from the seed's layout; success and the environment steps taken."""
    world.reset(seed=seed)
    automaton.start(world)
    while world.time_s < max_ticks * world.tick_s - 1e-9 and not (world.terminated or world.truncated):
        automaton.pulse(world)
        world.tick()
    automaton.stop(world)
    return {"seed": seed, "success": world.truth().success, "steps": world.n_steps}


def n_examples(automaton: Automaton) -> int:
    """Examples of an automaton and of the distinct sub-automata it uses."""
    seen, total, todo = set(), 0, [automaton]
    while todo:
        a = todo.pop()
        if id(a) in seen:
            continue
        seen.add(id(a))
        total += len(a.examples)
        todo += [s.behavior for s in a.states.values() if isinstance(s.behavior, Automaton)]
    return total


def evaluate(automaton: Automaton, *, trials: int, seed: int) -> dict[str, Any]:
    """Success rate and median steps over ``trials`` layouts from ``seed`` on."""
    world = DoorKeyWorld()
    try:
        runs = [run_task(automaton, world, seed + i) for i in range(trials)]
    finally:
        world.close()
    steps = [r["steps"] for r in runs if r["success"]]
    return {"success_rate": len(steps) / trials, "median_steps": statistics.median(steps) if steps else None}


EPISODE_COUNTS = (6, 12, 18, 24, 36, 48)


def compare(*, episode_counts: tuple[int, ...] = EPISODE_COUNTS, trials: int = 100, seed: int = 10_000, progress: bool = True) -> dict[str, Any]:
    """Teach both ways with each number of episodes and evaluate each on ``trials`` unseen layouts.

    The hierarchy gets ``n`` go_to episodes (and the two top-level episodes of :data:`TOP_PLAN`);
    the monolithic automaton gets the same ``n`` episodes plus the top-level ones, each played as the
    whole task from its start. Returns the curve and, for each, the first point at 95% or better.
    """
    world = DoorKeyWorld()
    curve = []
    try:
        for n in episode_counts:
            plan = go_to_plan(n)
            go_to = teach(go_to_automaton(), world, GoToDemonstrator(), plan, ends_with_flag=True)
            top = teach(doorkey_automaton(go_to), world, DoorKeyDemonstrator(), TOP_PLAN, ends_with_flag=False)
            flat_plan = [Episode(e.seed, e.start, test=e.test) for e in plan + TOP_PLAN]
            flat = teach(flat_automaton(), world, FlatDemonstrator(), flat_plan, ends_with_flag=False)
            point = {"episodes": n, "hierarchical": {"n_examples": n_examples(top), **evaluate(top, trials=trials, seed=seed)},
                     "monolithic": {"n_examples": n_examples(flat), **evaluate(flat, trials=trials, seed=seed)}}
            curve.append(point)
            if progress:
                print(f"{n} episodes: hierarchical {point['hierarchical']}, monolithic {point['monolithic']}", file=sys.stderr)
    finally:
        world.close()
    first = {kind: next((p for p in curve if p[kind]["success_rate"] >= 0.95), None) for kind in ("hierarchical", "monolithic")}
    return {"trials": trials, "first_seed": seed, "curve": curve,
            "episodes_to_95": {k: p["episodes"] if p else None for k, p in first.items()},
            "examples_to_95": {k: p[k]["n_examples"] if p else None for k, p in first.items()}}


def _run(args: argparse.Namespace) -> int:
    counts = tuple(int(v) for v in args.episodes.split(",") if v.strip())
    if not counts or min(counts) < 1:
        print(f"hfa doorkey: --episodes: expected positive counts like 6,12,18, got {args.episodes!r}", file=sys.stderr)
        return 2
    out = compare(episode_counts=counts, trials=args.trials, seed=args.seed, progress=not args.json)
    if args.json:
        print(json.dumps(out))
    else:
        for p in out["curve"]:
            h, m = p["hierarchical"], p["monolithic"]
            print(f"{p['episodes']:>2} episodes: hierarchical {h['success_rate']:.0%} ({h['n_examples']} examples, median {h['median_steps']} steps)"
                  f"  monolithic {m['success_rate']:.0%} ({m['n_examples']} examples, median {m['median_steps']} steps)")
        print(f"examples to reach 95%: {out['examples_to_95']}")
    return 0


def add_parser(subparsers) -> None:
    """Register ``hfa doorkey``."""
    p = subparsers.add_parser("doorkey", help="MiniGrid DoorKey: one go_to(target) used three times, against a monolithic automaton")
    p.add_argument("--episodes", default=",".join(map(str, EPISODE_COUNTS)), help="go_to teaching episodes of each point of the curve")
    p.add_argument("--trials", type=int, default=100, help="unseen layouts per evaluation")
    p.add_argument("--seed", type=int, default=10_000, help="seed of the first evaluation layout")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_run)
