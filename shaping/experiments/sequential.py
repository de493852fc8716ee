"""``hfa shaping run head-to-head-sequential``: {αβ}* taught by demonstration vs shaped into an LCS.

The same forgetful world (Fig. 6.1) and the same test (:func:`shaping.experiments.ch6.judged_test`:
4,000 cycles, Maintain and Switch judged from behaviour by the chapter's RP) for:

- an **hfa automaton**: one parameterised ``approach(target)`` automaton (forward / left / right
  over the feature ``position(target)``) under a ``sequence`` automaton whose states are
  ``approach_A`` and ``approach_B``. Its memory of the phase is its state, as forwardL/forwardR
  remember the ball's side in the HFA paper. Two hierarchies are taught:

  - *signal*: ``sequence`` reads the microphone and changes state when it sounds;
  - *done flag*: ``approach`` raises ``done`` when the signal sounds (with result-based signals,
    on arrival) and ``sequence`` changes state on its child's ``done``. A flag is seen by the
    parent on its next pulse, and the child idles in its start state meanwhile, so this one
    stands still for the cycle after each signal (HFA paper §IV.A semantics).

  A scripted demonstrator that sees only the features teaches both: first ``approach`` bound to A
  and to B in turn, then ``sequence`` over the learned ``approach``;
- the **best chapter-6 LCS** for the task (:data:`BEST_LCS`, from ``hfa shaping run ch6-expN``),
  trained by the chapter's protocol with the same seeds.
"""

from __future__ import annotations

import statistics
from functools import partial
from pathlib import Path
from typing import Any, Mapping

from hfa.automaton import Automaton, FeatureUse, State
from hfa.behaviors.atomic import TurnLeft, TurnRight, WalkForward
from hfa.features import boolean, categorical
from hfa.runner import run_trials
from hfa.training import Trainer
from shaping import autonomouse as am
from shaping.experiments import ch6
from shaping.experiments.head_to_head import demonstrate
from shaping.experiments.report import cycles as scaled, mean_sd, write_table
from shaping.forgetful import BackUp, ForgetfulWorld, other

BEST_LCS = {"external": "exp3", "result": "exp6"}
"""The chapter-6 LCS compared for each kind of transition: the best test Maintain + Switch of
Exp. 1-3 and of Exp. 4-6 (docs/shaping-reproduction.md, chapter 6)."""
APPROACH_EPISODES, APPROACH_CYCLES = 16, 75
"""``approach`` is demonstrated in short episodes bound to A and B in turn, from random poses: it
restarts in its start state at every change of phase, so its start state needs examples from
every direction the object can be seen in."""
SEQUENCE_EPISODES, SEQUENCE_CYCLES = 4, 300
MICROPHONE = boolean("microphone")
POSITION = categorical("position", tuple(am.POSITION_NAMES.values()), parameters=("target",))
HIERARCHIES = ("two states", "four states")


def approach_automaton() -> Automaton:
    """``approach(target)``: forward / left / right / back up over ``position(target)``."""
    return Automaton("approach", {"forward": WalkForward(), "left": TurnLeft(), "right": TurnRight(), "back": BackUp()},
                     [FeatureUse(POSITION, {"target": "$target"})], parameters=("target",))


def sequence_automaton(approach: Automaton, *, four: bool) -> Automaton:
    """``sequence`` over the microphone: approach_A and approach_B, and with ``four`` also
    enter_A and enter_B, the same behaviour for the one cycle after the signal (as forwardL and
    forwardR share one)."""
    states = {f"{kind}_{t}": State(approach, {"target": t}) for kind in ("approach", *(("enter",) if four else ()))
              for t in ("A", "B")}
    return Automaton("sequence", states, [MICROPHONE])


def approach_demonstrator(current: str, features: Mapping[str, Any]) -> str:
    """Go where the eyes see the object: ahead, forward; left or right, turn there; behind, back up."""
    seen = features["position(target=$target)"]
    return {"ahead": "forward", "left": "left", "right": "right"}.get(seen, "back")


def sequence_demonstrator(current: str, features: Mapping[str, Any], *, four: bool) -> str:
    """Start with A; at the signal change object (through enter_X with ``four``)."""
    if current == "start":
        return "approach_A"
    target = current[-1]
    if features["microphone"]:
        return f"{'enter' if four else 'approach'}_{other(target)}"
    return f"approach_{target}"


def teach(seed: int, *, transitions: str, hierarchy: str, scale: float = 1.0) -> tuple[Automaton, dict[str, int]]:
    """Teach the hierarchy by demonstration; returns it fitted and the teaching effort."""
    if hierarchy not in HIERARCHIES:
        raise ValueError(f"teach: hierarchy={hierarchy!r} must be one of {HIERARCHIES}")
    four = hierarchy == "four states"
    world = ForgetfulWorld(transitions=transitions)
    approach = approach_automaton()
    effort = {"demonstrated_cycles": 0, "directives": 0}
    trainer = Trainer(approach, world, bindings={"target": "A"})
    for episode in range(APPROACH_EPISODES):
        world.reset(seed=seed * 1000 + episode)
        trainer.restart(bindings={"target": "AB"[episode % 2]})
        effort["directives"] += demonstrate(trainer, world, approach_demonstrator, scaled(APPROACH_CYCLES, scale))
        effort["demonstrated_cycles"] += scaled(APPROACH_CYCLES, scale)
    approach.fit()
    sequence = sequence_automaton(approach, four=four)
    trainer = Trainer(sequence, world)
    for episode in range(SEQUENCE_EPISODES):
        world.reset(seed=seed * 1000 + 100 + episode)
        trainer.restart()
        effort["directives"] += demonstrate(trainer, world, partial(sequence_demonstrator, four=four),
                                             scaled(SEQUENCE_CYCLES, scale))
        effort["demonstrated_cycles"] += scaled(SEQUENCE_CYCLES, scale)
    sequence.fit()
    effort["examples"] = len(approach.examples) + len(sequence.examples)
    return sequence, effort


def automaton_trial(seed: int, *, transitions: str, hierarchy: str, scale: float, test_cycles: int) -> dict[str, Any]:
    """Teach the hierarchy, then the chapter's test in a world seeded as the LCS trial's is."""
    sequence, effort = teach(seed, transitions=transitions, hierarchy=hierarchy, scale=scale)
    world = ForgetfulWorld(transitions=transitions)
    world.reset(seed=seed * 1000 + 999)
    sequence.start(world)
    heard = [False]

    def act(sensors: Mapping[str, int], last: bool) -> ch6.Step:
        before = sequence.current
        sequence.pulse(world)
        transition, heard[0] = int(bool(sensors["microphone"]) and not heard[0]), bool(sensors["microphone"])
        return ch6.Step(world.body.command, _phase(before), _phase(sequence.current), transition)

    scorer = ch6.RPS["flexible" if transitions == "external" else "rigid"]()
    return {"test": ch6.judged_test(world, scorer, test_cycles, act), **effort}


def _phase(state: str) -> str:
    """The phase a ``sequence`` state acts in (its start state leads to approach_A: α)."""
    return "A" if state == "start" else state[-1]


def head_to_head_sequential(*, runs: int = ch6.N_TRIALS, seed: int = 0, scale: float = 1.0, out_dir: Path,
                            progress: bool = True, n_jobs: int = -1) -> dict[str, Any]:
    """Both kinds of transition: the two taught hierarchies and the best chapter-6 LCS, same test."""
    runs = max(2, runs)
    test_cycles = scaled(ch6.TEST_CYCLES, scale)
    results, rows = {}, []
    for transitions, experiment in BEST_LCS.items():
        for hierarchy in HIERARCHIES:
            trials = run_trials(automaton_trial, runs, seed=seed, n_jobs=n_jobs, progress=progress,
                                description=f"{transitions}: automaton ({hierarchy})", transitions=transitions,
                                hierarchy=hierarchy, scale=scale, test_cycles=test_cycles)
            summary = {task: dict(zip(("mean", "sd"), mean_sd([t["test"][task] for t in trials]))) for task in ch6.TASKS}
            summary.update({k: statistics.fmean(t[k] for t in trials) for k in ("demonstrated_cycles", "directives",
                                                                                 "examples")})
            results[f"{transitions}: automaton ({hierarchy})"] = summary
            rows.append([transitions, f"hfa automaton ({hierarchy})", summary["maintain"]["mean"], summary["maintain"]["sd"],
                         summary["switch"]["mean"], summary["switch"]["sd"],
                         f"{summary['demonstrated_cycles']:.0f} demonstrated cycles, {summary['directives']:.1f} directives, "
                         f"{summary['examples']:.1f} examples"])
        lcs = ch6.run_condition(experiment, runs=runs, seed=seed, scale=scale, progress=progress, n_jobs=n_jobs)
        reinforced = lcs["basic_cycles"] + (lcs["coordinator_cycles"] if not lcs["setup"]["transfer"] else 0)
        extra = (f" + the 1-D stage ({lcs['basic_cycles'] + lcs['coordinator_cycles']} cycles on the rail, 12 runs, one kept)"
                 if lcs["setup"]["transfer"] else "")
        results[f"{transitions}: LCS ({experiment})"] = {**{t: lcs["test"][t] for t in ch6.TASKS},
                                                          "reinforced_cycles": reinforced}
        rows.append([transitions, f"state-word LCS, Exp. {experiment[3:]}", lcs["test"]["maintain"]["mean"],
                     lcs["test"]["maintain"]["sd"], lcs["test"]["switch"]["mean"], lcs["test"]["switch"]["sd"],
                     f"{reinforced} reinforced cycles{extra}"])
    files = write_table(out_dir, "head-to-head-sequential", ["transitions", "learner", "Maintain", "sd", "Switch", "sd",
                                                             "teaching effort"], rows,
                        f"Forgetful world (Fig. 6.1), test session of {test_cycles} cycles scored by RP_flex (external) "
                        f"or RP_rig (result-based) from behaviour, mean over {runs} runs.\n\n" + TEACHER_KNOWS)
    return {"experiment": "head-to-head-sequential", "runs": runs, "seed": seed, "scale": scale, "results": results,
            "teacher_knows": TEACHER_KNOWS, "files": {"table": files}}


TEACHER_KNOWS = (
    "What the teacher needs to know. Demonstrator: how to approach an object from what the eyes see, and the "
    "sequence itself (start with A, change object at each signal); it shows the answer, move by move and at "
    "each change of phase, and the automaton's states are designed by it. Reinforcement program: which object "
    "the agent seems to approach (from geometry, or its colour) and which phase the task is in; it never shows "
    "an answer, but must be designed around the agent's hidden state (the rigid RP fails with external signals, "
    "L662; the flexible RP or a reinforcement sensor is needed), and the controller's state word and coordinator "
    "are designed in advance (Fig. 6.2).")
