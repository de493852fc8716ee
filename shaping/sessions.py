"""Learning and test sessions: an architecture in a world, shaped by a policy under a trainer.

Per cycle (L219): the world's sensor bits go to the modules, the architecture's command is
executed, the trainer judges the move from the geometry, and the reinforcement goes to the modules
the phase lets learn. Performance is the book's P = correct responses / responses (L217-L219),
globally and per behaviour (counted over the cycles whose goal was that behaviour).

Credit under global reinforcement goes to the modules on the executed chain (the switches that
chose and the basic module whose command ran); modules off the chain perform without learning
that cycle (notes C.2 #16). Under modular reinforcement a basic module is rewarded when its
upward bit says whether its behaviour's releaser is present ("whether the sending ICS wants to
do something", L204) and, while the releaser is present, its move is correct for its behaviour
(a trainer such as RP-Escape judges moves only while its releaser is present, L363); a switch is
rewarded when it selects the module under which the highest-priority active behaviour of its subtree lies.

With upward bits posted by classifiers of their own (``Architecture(upward="separate")``) the bits
and the commands are credited apart. Global reinforcement goes to the commands on the executed
chain and to the bits every switch on the chain read (``credit="all"``: to every module's command
and bits); modular reinforcement judges a bit on whether it says the releaser is present, and a
command (or selection) on the move alone.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from hfa.world import Motion
from shaping.architectures import Architecture, Decision
from shaping.policies import Phase
from shaping.trainers import ReinforcementProgram
from shaping.worlds import AutonoMouseWorld, Move


@dataclass
class Tally:
    """Correct and total moves, globally and per goal behaviour."""

    correct: int = 0
    total: int = 0
    by_goal: dict[str, list[int]] = field(default_factory=dict)

    def add(self, goal: str, correct: bool) -> None:
        self.correct += correct
        self.total += 1
        counts = self.by_goal.setdefault(goal, [0, 0])
        counts[0] += correct
        counts[1] += 1

    def performance(self) -> dict[str, float | None]:
        """P globally (``"global"``) and per goal behaviour."""
        out: dict[str, float | None] = {"global": self.correct / self.total if self.total else None}
        out.update({g: c / t for g, (c, t) in sorted(self.by_goal.items())})
        return out


WANDER_STRAIGHT = 0.75
"""While a module trained alone has nothing to do, the mouse runs straight ahead with this
probability each cycle, else takes a random command: it crosses the arena, so lessons start from
varied places."""


def _wander(world: AutonoMouseWorld, rng: np.random.Generator) -> int:
    if rng.random() < WANDER_STRAIGHT:
        return world.MOTIONS[Motion.FORWARD]
    return int(rng.integers(1 << world.motor_bits))


def _wanted_bits(active: bool, upward: int) -> int:
    return (1 << upward) - 1 if active else 0


class Session:
    """One run: an architecture, a trainer and a world (plus fresh copies for modules trained alone).

    Args:
        make_world: Builds a world (called once, and once more per module trained alone).
        program: The trainer.
        architecture: The modules.
        seed: Seeds every world reset of the run.
    """

    def __init__(self, make_world: Callable[[], AutonoMouseWorld], program: ReinforcementProgram,
                 architecture: Architecture, *, seed: int) -> None:
        self.make_world = make_world
        self.program = program
        self.architecture = architecture
        self.seeds = np.random.SeedSequence(seed)
        self.world = self._fresh_world()
        self.curve: list[bool] = []
        """Correctness of every learning cycle, in order (the trainer's verdict used in that phase)."""
        self.phases: list[dict[str, Any]] = []

    def _fresh_world(self) -> AutonoMouseWorld:
        world = self.make_world()
        world.reset(seed=int(self.seeds.spawn(1)[0].generate_state(1)[0]))
        self.program.reset()
        return world

    # ------------------------------------------------------------------ reinforcement rules

    def own_reinforcement(self, name: str, decision: Decision, move: Move, *, part: str = "both") -> float | None:
        """A module's modular reinforcement for this cycle (None: nothing to judge).

        ``part`` is what is judged: ``"both"`` the upward bits and the command (or selection)
        together, ``"command"`` the command alone, ``"upward"`` the bits alone.
        """
        arch, program = self.architecture, self.program
        upward = arch.output_bits(name)[1]
        if arch.is_switch(name):
            under = set(arch.behaviours_under(name))
            target = next((b for b in program.behaviours if b in under and program.active(b, move.before)), None)
            bits_ok = decision.upward[name] == _wanted_bits(target is not None, upward)
            if part == "upward":
                return program.reinforcement(bits_ok)
            if target is None:
                return None
            ok = target in arch.behaviours_under(decision.selected[name])
            return program.reinforcement(ok and (bits_ok or part == "command"))
        behaviour = arch.behaviour(name)
        active = program.active(behaviour, move.before)
        bits_ok = decision.upward[name] == _wanted_bits(active, upward)
        if part == "upward":
            return program.reinforcement(bits_ok)
        if not active and (not upward or part == "command"):
            return None
        fits = not active or program.correct(behaviour, move)  # moves are judged only while the releaser is present
        return program.reinforcement(fits and (bits_ok or part == "command"))

    def _upward_reinforcement(self, names: Any, decision: Decision, move: Move) -> dict[str, float | None] | None:
        """Modular reinforcement of the upward classifiers of ``names`` (None: the bits are in the actions)."""
        if self.architecture.upward != "separate":
            return None
        return {n: self.own_reinforcement(n, decision, move, part="upward") for n in names
                if n in self.architecture.upward_modules}

    # ------------------------------------------------------------------ phases

    def train(self, phases: tuple[Phase, ...]) -> "Session":
        """Run a shaping policy; each phase's length and end reason go to ``self.phases``."""
        for phase in phases:
            if phase.drive == "alone":
                for name in phase.learning:
                    self._run_alone(phase, name)
            else:
                self._run_architecture(phase)
        return self

    def _finish(self, phase: Phase, label: str, cycles: int, steady: bool) -> None:
        self.phases.append({"phase": label, "cycles": cycles, "steady": steady})
        if phase.until_steady is not None:
            phase.until_steady.reset()

    def _run_alone(self, phase: Phase, name: str) -> None:
        """Train one basic module on its own. While its behaviour's releaser is absent the module
        is judged on its upward bit (0) only, and the mouse wanders (see ``WANDER_STRAIGHT``), else an
        Escape module would learn to sit in its lair for good."""
        arch, behaviour = self.architecture, self.architecture.behaviour(name)
        world = self._fresh_world()
        wander = np.random.default_rng(self.seeds.spawn(1)[0])
        arch.frozen.discard(name)
        steady, cycle = False, 0
        separate = arch.upward == "separate"
        for cycle in range(1, phase.cycles + 1):
            decision = arch.act_alone(name, world.sensors())
            command = decision.command
            if not self.program.active(behaviour, world.geometry()):
                command = _wander(world, wander)
            move = world.execute(command)
            reinforcement = self.own_reinforcement(name, decision, move)
            if separate:
                arch.learn({name: self.own_reinforcement(name, decision, move, part="command")},
                           self._upward_reinforcement((name,), decision, move))
            else:
                arch.learn({name: reinforcement})
            correct = reinforcement is not None and reinforcement > 0
            self.curve.append(correct)
            if phase.until_steady is not None and phase.until_steady.update(correct):
                steady = True
                break
        self._finish(phase, f"{phase.name}:{name}", cycle, steady)

    def _run_architecture(self, phase: Phase) -> None:
        arch, program = self.architecture, self.program
        arch.frozen = set(arch.order) - set(phase.learning)
        steady, cycle = False, 0
        for cycle in range(1, phase.cycles + 1):
            decision = arch.act(self.world.sensors())
            move = self.world.execute(decision.command)
            verdict = program.judge_move(move)
            correct = verdict is not None and verdict.correct
            if phase.reinforcement == "global":
                r = None if verdict is None else program.reinforcement(verdict.correct)
                reinforcement = {n: r for n in (decision.chain if phase.credit == "chain" else phase.learning)}
                upward = None
                if arch.upward == "separate":
                    read = (phase.learning if phase.credit == "all" else
                            [c for s in decision.chain if arch.is_switch(s) for c in arch.specs[s]["selects"]])
                    upward = {n: r for n in read if n in arch.upward_modules}
            else:
                on_chain = set(decision.chain)
                part = "command" if arch.upward == "separate" else "both"
                reinforcement = {n: self.own_reinforcement(n, decision, move, part=part) for n in phase.learning
                                 if arch.is_switch(n) or n in on_chain}
                upward = self._upward_reinforcement(phase.learning, decision, move)
            arch.learn(reinforcement, upward)
            self.curve.append(correct)
            if phase.until_steady is not None and phase.until_steady.update(correct):
                steady = True
                break
        self._finish(phase, phase.name, cycle, steady)

    def test(self, cycles: int, *, on_hole: str = "stand",
             observe: Callable[[Decision, Move], None] | None = None) -> Tally:
        """A test session (L219): every module frozen, actions still chosen by strength.

        Args:
            cycles: Length of the test.
            on_hole: What the mouse does when the acting module has no rule for the situation (a
                *hole*: no effector message): ``"stand"`` still, as the book's LCS would, or
                ``"repeat"`` its last command (a measure of what holes cost).
            observe: Called with every cycle's decision and move (for traces).
        """
        if on_hole not in ("stand", "repeat"):
            raise ValueError(f"Session.test: on_hole={on_hole!r} must be 'stand' or 'repeat'")
        arch, program = self.architecture, self.program
        frozen = set(arch.frozen)
        arch.frozen = set(arch.order)
        tally, last = Tally(), None
        for _ in range(cycles):
            decision = arch.act(self.world.sensors())
            command = last if decision.command is None and on_hole == "repeat" else decision.command
            move = self.world.execute(command)
            last = command
            verdict = program.judge_move(move)
            arch.learn({})
            if observe is not None:
                observe(decision, move)
            if verdict is not None:
                tally.add(verdict.goal, verdict.correct)
        arch.frozen = frozen
        return tally
