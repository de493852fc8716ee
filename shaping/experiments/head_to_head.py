"""``hfa shaping run head-to-head``: a behaviour taught by demonstration (hfa) against the same
behaviour shaped by reinforcement (LCS), in the same world and judged by the same trainer.

- **Chase**: an automaton over forward / left / right taught by a scripted demonstrator against
  a monolithic LCS shaped by RP-Chase (the Table 4.2 task in :class:`~shaping.worlds.ChaseWorld`).
- **Chase/Escape**: a demonstrated hierarchy — ``chase`` and ``escape`` automata taught one at a
  time, then a top automaton that picks one from ``predator_heard`` — against the Table 4.5
  modular switch (long), both tested by the Chase/Escape RP.
"""

from __future__ import annotations

import statistics
from pathlib import Path
from typing import Any, Callable, Mapping


from hfa.automaton import Automaton
from hfa.behaviors.atomic import Stop, TurnLeft, TurnRight, WalkForward
from hfa.runner import run_trials
from hfa.training import Trainer
from hfa.world import World
from shaping.architectures import Architecture, monolithic
from shaping.experiments.report import cycles as scaled, mean_sd, write_table
from shaping.experiments.settings import ARCH_PARAMS
from shaping.forgetful import BackUp
from shaping.policies import holistic
from shaping.sessions import Session, Tally
from shaping.trainers import ChaseEscapeTrainer, ChaseTrainer
from shaping.worlds import ChaseEscapeWorld, ChaseWorld

JUDGE = "intention"
DEMONSTRATED_EPISODES = 4
EPISODE_CYCLES = 150
CHASE_ESCAPE_EPISODES = {"chase": (2, 150), "escape": (3, 150), "chase_escape": (2, 600)}
"""Demonstrated episodes and cycles per automaton of the Chase/Escape hierarchy, taught in order."""
MODULAR_CYCLES = 5000
"""Cycles per phase of the compared modular switch (Table 4.5, long: 3 x 5,000)."""


def demonstrate(trainer: Trainer, world: World, demonstrator: Callable[[str, Mapping[str, Any]], str], cycles: int) -> int:
    """One demonstrated episode: each tick the demonstrator names the state it wants from the
    automaton's features; returns how many directives it gave."""
    directives = 0
    for _ in range(cycles):
        want = demonstrator(trainer.automaton.current, trainer.automaton.observe(world))
        if want != trainer.automaton.current:
            trainer.direct(want)
            directives += 1
        trainer.step()
    return directives


def chase_demonstrator(current: str, features: Mapping[str, Any]) -> str:
    """A scripted demonstrator for Chase: go for the light where the eyes see it; when it is
    behind, keep turning the way the mouse already turns (left by default)."""
    seen = features["light_position"]
    if seen == "ahead":
        return "forward"
    if seen in ("left", "right"):
        return seen
    return current if current in ("left", "right") else "left"


def escape_demonstrator(current: str, features: Mapping[str, Any]) -> str:
    """Escape (RP-Escape, L363): wait in the lair; outside it go where the eyes see it, backing up
    when it is behind."""
    if not features["lair_far"]:
        return "wait"
    return {"ahead": "forward", "left": "left", "right": "right"}.get(features["lair_position"], "back")


def chase_escape_demonstrator(current: str, features: Mapping[str, Any]) -> str:
    """The top of the hierarchy: Escape while the predator is heard, else Chase (L180)."""
    return "escape" if features["predator_heard"] else "chase"


def _judged(world: World, trainer: ChaseTrainer | ChaseEscapeTrainer, drive: Callable[[], int | None], cycles: int) -> Tally:
    tally = Tally()
    for _ in range(cycles):
        verdict = trainer.judge_move(world.execute(drive()))
        if verdict is not None:
            tally.add(verdict.goal, verdict.correct)
    return tally


def _drive(auto: Automaton, world: World) -> Callable[[], int | None]:
    auto.start(world)

    def drive() -> int | None:
        auto.pulse(world)
        return world.body.command

    return drive


def head_to_head_trial(seed: int, *, lcs_cycles: int, test_cycles: int, episodes: int, episode_cycles: int) -> dict[str, Any]:
    """Chase taught by demonstration to an automaton vs learned by the LCS from the trainer."""
    world = ChaseWorld()
    auto = Automaton("chase", {"forward": WalkForward(), "left": TurnLeft(), "right": TurnRight()}, world.features)
    teacher = Trainer(auto, world)
    for episode in range(episodes):
        world.reset(seed=seed * 1000 + episode)
        teacher.restart()
        demonstrate(teacher, world, chase_demonstrator, episode_cycles)
    auto.fit()
    world.reset(seed=seed * 1000 + 999)
    automaton_p = _judged(world, ChaseTrainer(judge=JUDGE), _drive(auto, world), test_cycles).performance()["global"]
    arch = Architecture(monolithic(["light_position"]), sensors=world.sensor_widths, motor_bits=world.motor_bits,
                        n_classifiers=300, random_state=seed, **ARCH_PARAMS)
    session = Session(ChaseWorld, ChaseTrainer(judge=JUDGE), arch, seed=seed).train(holistic(arch, lcs_cycles))
    lcs_p = session.test(test_cycles).performance()["global"]
    return {"automaton": automaton_p, "n_examples": len(auto.examples), "demonstrated_cycles": episodes * episode_cycles,
            "lcs": lcs_p, "lcs_cycles": lcs_cycles}


def chase_escape_hierarchy(world: ChaseEscapeWorld) -> Automaton:
    """``chase_escape`` over ``predator_heard``, with the ``chase`` and ``escape`` automata as states."""
    features = {f.name: f for f in world.features}
    chase = Automaton("chase", {"forward": WalkForward(), "left": TurnLeft(), "right": TurnRight()},
                      [features["light_position"]])
    escape = Automaton("escape", {"forward": WalkForward(), "left": TurnLeft(), "right": TurnRight(), "back": BackUp(),
                                  "wait": Stop()}, [features["lair_position"], features["lair_far"]])
    return Automaton("chase_escape", {"chase": chase, "escape": escape}, [features["predator_heard"]])


def chase_escape_trial(seed: int, *, test_cycles: int, scale: float) -> dict[str, Any]:
    """Chase/Escape: the demonstrated hierarchy vs the modular switch (long), the same test."""
    from shaping import reproductions

    world = ChaseEscapeWorld()
    top = chase_escape_hierarchy(world)
    lessons = {"chase": ({"predator": False}, chase_demonstrator), "escape": ({"predator": True}, escape_demonstrator),
               "chase_escape": ({}, chase_escape_demonstrator)}
    effort = {"demonstrated_cycles": 0, "directives": 0, "examples": 0}
    for lesson, (name, (options, demonstrator)) in enumerate(lessons.items()):
        auto = top if name == "chase_escape" else top.states[name].behavior
        teacher = Trainer(auto, world)
        n_episodes, cycles = CHASE_ESCAPE_EPISODES[name]
        for episode in range(n_episodes):
            world.reset(seed=seed * 1000 + 10 * lesson + episode, options=options)
            teacher.restart()
            effort["directives"] += demonstrate(teacher, world, demonstrator, scaled(cycles, scale))
            effort["demonstrated_cycles"] += scaled(cycles, scale)
        auto.fit()
        effort["examples"] += len(auto.examples)
    world.reset(seed=seed * 1000 + 999)
    automaton = _judged(world, ChaseEscapeTrainer(judge=JUDGE), _drive(top, world), test_cycles).performance()
    cycles = scaled(MODULAR_CYCLES, scale)
    lcs = reproductions.chase_escape_trial(seed, condition="modular-switch-long", cycles=cycles, test_cycles=test_cycles)
    return {"automaton": automaton, **effort, "lcs": lcs["test"], "lcs_cycles": sum(p["cycles"] for p in lcs["phases"])}


def head_to_head(*, runs: int = 5, seed: int = 0, scale: float = 1.0, out_dir: Path, progress: bool = True,
                 n_jobs: int = -1) -> dict[str, Any]:
    """Chase and Chase/Escape taught by demonstration (hfa) and shaped by reinforcement (LCS)."""
    test_cycles = scaled(1000, scale)
    trials = run_trials(head_to_head_trial, runs, seed=seed, n_jobs=n_jobs, progress=progress, description="head to head",
                        lcs_cycles=scaled(1000, scale), test_cycles=test_cycles, episodes=DEMONSTRATED_EPISODES,
                        episode_cycles=scaled(EPISODE_CYCLES, scale))
    auto_m, auto_s = mean_sd([t["automaton"] for t in trials])
    lcs_m, lcs_s = mean_sd([t["lcs"] for t in trials])
    rows = [["Chase", "automaton taught by demonstration", auto_m, auto_s, None, None,
             f"{trials[0]['demonstrated_cycles']} demonstrated cycles, "
             f"{statistics.fmean(t['n_examples'] for t in trials):.1f} examples"],
            ["Chase", "LCS shaped by RP-Chase", lcs_m, lcs_s, None, None, f"{trials[0]['lcs_cycles']} reinforced cycles"]]
    pairs = run_trials(chase_escape_trial, runs, seed=seed, n_jobs=n_jobs, progress=progress,
                       description="head to head, Chase/Escape", test_cycles=test_cycles, scale=scale)
    chase_escape = {}
    for learner in ("automaton", "lcs"):
        chase_escape[learner] = {k: dict(zip(("mean", "sd"), mean_sd([t[learner].get(k) for t in pairs])))
                                 for k in ("global", "chase", "escape")}
    effort = {k: statistics.fmean(t[k] for t in pairs) for k in ("demonstrated_cycles", "directives", "examples")}
    for learner, label, cost in (("automaton", "hierarchy taught by demonstration (chase, escape, then the top)",
                                  f"{effort['demonstrated_cycles']:.0f} demonstrated cycles, {effort['directives']:.1f} "
                                  f"directives, {effort['examples']:.1f} examples"),
                                 ("lcs", "modular switch shaped by the Chase/Escape RP (Table 4.5, long)",
                                  f"{pairs[0]['lcs_cycles']} reinforced cycles")):
        r = chase_escape[learner]
        rows.append(["Chase/Escape", label, r["global"]["mean"], r["global"]["sd"], r["chase"]["mean"], r["escape"]["mean"],
                     cost])
    files = write_table(out_dir, "head-to-head", ["task", "learner", "P (test)", "sd", "chasing", "escaping",
                                                  "teaching effort"], rows,
                        f"Mean over {runs} runs; test sessions of {test_cycles} cycles judged by RP-Chase or the "
                        "Chase/Escape RP (intention). The demonstrator must know the answer (what to do for every "
                        "input, and when to switch behaviour); the trainer only judges each move against the goal.")
    return {"experiment": "head-to-head", "runs": runs, "seed": seed, "scale": scale,
            "results": {"automaton": {"mean": auto_m, "sd": auto_s}, "lcs": {"mean": lcs_m, "sd": lcs_s},
                        "chase_escape": {**chase_escape, "effort": effort, "lcs_cycles": pairs[0]["lcs_cycles"]}},
            "trials": trials, "files": files}
