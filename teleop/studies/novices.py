"""``hfa study novices``: N simulated people each teach ball servoing on the humanoid in a few minutes.

The paper's claim: novices train ball servoing in 5 minutes (4 of 5 succeeded; Fig. 5 shows their
times). Here each demonstrator is a :class:`teleop.demonstrators.SimulatedNovice` with one of
:data:`PROFILES` (reaction-time distribution, late and wrong presses, overshooting turns,
protocol variants). It teaches through a teleop session, as a person at the panel would: it
directs every move from the paper's three start poses, then lets the automaton drive and corrects
it, from those poses and two more, until its budget of simulated time is spent or it has watched
:data:`SATISFIED_AFTER` clean test runs in a row. Each automaton is then evaluated with camera
noise from the paper's poses and others it never trained from, beside behaviour cloning on the very
same examples (:mod:`teleop.studies.cloning`) and the PRIVILEGED ground-truth controller
(:mod:`humanoid.oracle`), to which every median time is given as a ratio.

A demonstrator succeeds, as the paper counts it, when its automaton reaches the ball in at least
:data:`SUCCESS_RATE` of its trials.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from hfa.learners import TransitionLearner
from hfa.library import Library
from hfa.runner import on_cluster, run_trials
from teleop import worlds
from teleop.demonstrators import SimulatedNovice, SkillProfile
from teleop.evaluation import add_oracle_ratios, oracle_times, run_trials_from, summarize
from teleop.recording import BALL_SERVO_ARC_STATES, BALL_SERVO_FEATURES, BALL_SERVO_STATES
from teleop.script import Episode, run
from teleop.session import Session
from teleop.studies.cloning import CLONES

PROFILES: tuple[SkillProfile, ...] = (
    SkillProfile("steady", reaction_median_s=0.35, reaction_sigma=0.2, late_rate=0.05, wrong_rate=0.02),
    SkillProfile("slow", reaction_median_s=0.8, reaction_sigma=0.3, late_rate=0.10, wrong_rate=0.05),
    SkillProfile("clumsy", reaction_median_s=0.5, reaction_sigma=0.3, late_rate=0.10, wrong_rate=0.15),
    SkillProfile("overshooter", reaction_median_s=0.5, reaction_sigma=0.25, late_rate=0.05, wrong_rate=0.05, overshoot_px=90.0),
    SkillProfile("early turner", reaction_median_s=0.45, reaction_sigma=0.25, late_rate=0.08, wrong_rate=0.05,
                 turn_beyond_px=200.0, stop_turning_within_px=40.0),
    SkillProfile("hasty", reaction_median_s=0.3, reaction_sigma=0.5, late_rate=0.15, wrong_rate=0.10, stop_turning_within_px=110.0),
)
"""The demonstrators' skill profiles; demonstrator ``i`` has ``PROFILES[i % len(PROFILES)]``."""

OTHER_STARTS: tuple[list[float], ...] = ([-2.0, 0.5, 0.0], [0.5, 1.8, 0.5], [1.6, -0.6, 2.0], [-1.0, -1.0, 2.5], [0.0, 2.2, -2.0])
"""Evaluation poses beyond the paper's three (x, y, yaw): 1.4-2.2 m from the ball, in view, to the side and behind."""
STUDY_STARTS: tuple[Any, ...] = (1, 2, 3, *OTHER_STARTS)
TEST_STARTS: tuple[Any, ...] = (2, 3, 1, [-1.2, 1.2, -1.6], [1.5, 0.4, 1.0])
"""Where a demonstrator tests and corrects, in turn: the paper's poses and two that no evaluation uses."""
TRAINING_STARTS = (1, 2, 3)
EPISODE_S = 60.0
MIN_EPISODE_S = 10.0
"""A demonstrator does not start an episode with less than this left of its budget."""
SATISFIED_AFTER = 3
"""A demonstrator stops early after this many test runs in a row that reached the ball without a correction."""
SUCCESS_RATE = 0.95
REACTION_TEST_PRESSES = 10
"""How many presses the reaction test before training takes (its median is what the session compensates)."""


def study_world(params: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The humanoid with the evaluation's noise (so trials differ) under ``params``."""
    return worlds.evaluation_spec({"id": worlds.KIND_IDS["humanoid"], "params": dict(params or {})})


def study_setup(n_demonstrators: int, starts: Sequence[Any], trials: int, time_limit_s: float, seed: int,
                world_params: Mapping[str, Any] | None) -> tuple[list[SimulatedNovice], dict[str, Any], list[Any]]:
    """What both studies check and build first: the people, the evaluation world and the starts."""
    if isinstance(trials, bool) or not isinstance(trials, int) or trials < 1:
        raise ValueError(f"--trials must be a positive integer, got {trials!r}")
    if not time_limit_s > 0:
        raise ValueError(f"--time-limit must be positive, got {time_limit_s!r}")
    return demonstrators(n_demonstrators, seed=seed), study_world(world_params), [worlds.check_start(s, "starts") for s in starts]


def demonstrators(n: int, *, seed: int = 0) -> list[SimulatedNovice]:
    """The study's ``n`` demonstrators: the profiles in turn, each person with their own seed."""
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ValueError(f"--demonstrators must be a positive integer, got {n!r}")
    return [SimulatedNovice(PROFILES[i % len(PROFILES)], seed=seed * 1000 + i) for i in range(n)]


def measured_reaction_s(person: SimulatedNovice) -> float:
    """The person's reaction time as a reaction test at the panel measures it before training: the
    median of :data:`REACTION_TEST_PRESSES` presses, each a draw of their own reaction time."""
    rng = np.random.default_rng([person.seed, 7])
    return round(statistics.median(person.reaction_time(rng) for _ in range(REACTION_TEST_PRESSES)), 2)


def _n_directives(session: Session) -> int:
    return sum(r["op"] == "direct" for r in session.records)


def teach(demonstrator: SimulatedNovice, *, world: Mapping[str, Any], budget_s: float, seed: int = 0,
          learner: Mapping[str, Any] | None = None, reaction_s: float = 0.0, arcs: bool = False, library: str | Path) -> dict[str, Any]:
    """One person teaches ``ball_servo`` within ``budget_s`` of simulated time; returns the saved automaton and the counts.

    ``reaction_s``: the reaction time the session compensates in the examples (0: none). ``arcs``: forwardL and
    forwardR walk on arcs toward the ball's side (``walk_forward_left/right``) instead of straight.
    """
    plan: list[Episode] = []
    starts = [*TRAINING_STARTS, *(TEST_STARTS * 100)]
    w = worlds.make_world(world)
    session = None
    try:
        used_s, clean = 0.0, 0
        for k, start in enumerate(starts):
            left = budget_s - used_s
            if left < MIN_EPISODE_S or clean >= SATISFIED_AFTER:
                break
            plan.append(Episode(seed=seed * 10_000 + 500 + k, start=start, test=k >= len(TRAINING_STARTS),
                                time_limit_s=min(EPISODE_S, left)))
            if session is None:
                session = Session(w, library=library, seed=plan[0].seed, start=plan[0].start, world_spec=world, name="ball_servo",
                                  states=BALL_SERVO_ARC_STATES if arcs else BALL_SERVO_STATES, features=BALL_SERVO_FEATURES, learner=learner, reaction_s=reaction_s)
            before = _n_directives(session)
            run(session, demonstrator, plan, save=False)
            used_s += session.world.time_s
            corrected = _n_directives(session) > before
            clean = clean + 1 if plan[-1].test and not corrected and session.world.reached() else 0
        n_directives = _n_directives(session)
        session.save()
        automaton = Library(library).load("ball_servo")
    finally:
        if session is not None:
            session.close()
        worlds.close(w)
    return {"automaton": automaton, "n_examples": len(automaton.examples), "n_directives": n_directives,
            "n_episodes": len(plan), "minutes": round(used_s / 60.0, 2)}


def _teach_trial(index: int, *, study_seed: int, world: Mapping[str, Any], budget_s: float, learner: Mapping[str, Any] | None,
                 n: int, compensate: bool, arcs: bool) -> dict[str, Any]:
    person = demonstrators(n, seed=study_seed)[index]
    reaction_s = measured_reaction_s(person) if compensate else 0.0
    with tempfile.TemporaryDirectory() as tmp:
        return {**teach(person, world=world, budget_s=budget_s, seed=person.seed, learner=learner, reaction_s=reaction_s, arcs=arcs,
                        library=Path(tmp) / "library.json"), "compensated_reaction_s": reaction_s}


def _figures(rows: Sequence[Mapping[str, Any]], starts: Sequence[Any], oracle: Mapping[str, Any]) -> dict[str, Any]:
    times = [r["time_s"] for r in rows if r["success"]]
    figures = {"success_rate": len(times) / len(rows), "per_start": summarize(rows, starts), "trials": list(rows)}
    add_oracle_ratios(figures, oracle)
    figures.pop("oracle")
    return figures


def novices(*, n_demonstrators: int = 5, minutes: float = 5.0, starts: Sequence[Any] = STUDY_STARTS, trials: int = 10,
            time_limit_s: float = 90.0, seed: int = 0, world_params: Mapping[str, Any] | None = None,
            learner: Mapping[str, Any] | None = None, compensate: bool = False, cloning: bool = True, arcs: bool = False,
            oracle_controller: str | None = None, n_jobs: int = -1, scheduler: str | None = None, progress: bool = True) -> dict[str, Any]:
    """Run the study; returns its figures (every trial included under ``trials`` of each method).

    Args:
        n_demonstrators: How many simulated people teach.
        minutes: Each one's budget of simulated training time.
        starts: Evaluation start poses.
        trials: Evaluation trials per start (trial ``i``: seed ``seed + i``).
        time_limit_s: Simulated seconds per evaluation trial.
        world_params: Humanoid parameters on top of the camera noise.
        learner: Transition-learner parameters for the sessions (``min_samples_leaf``, ``ccp_alpha``, ...).
        compensate: Each session compensates the person's measured reaction time in the examples.
        cloning: Also evaluate behaviour cloning (stateless tree, MLP) on each demonstrator's examples.
        arcs: The forward states walk on arcs (see :func:`teach`).
        oracle_controller: Another privileged controller (``"module:Class"``) to time as the oracle, e.g.
            ``humanoid.oracle:ArcServoOracle``, the yardstick for automata that arc.
    """
    if not 0 < minutes <= 60:
        raise ValueError(f"--minutes must be in (0, 60], got {minutes!r}")
    try:  # before any world is built: a typo should not cost the first person's teaching
        TransitionLearner(**dict(learner or {})).validate()
    except (TypeError, ValueError) as exc:
        raise ValueError(f"--learner: {exc}") from None
    people, world, starts = study_setup(n_demonstrators, starts, trials, time_limit_s, seed, world_params)
    t0 = time.perf_counter()
    with on_cluster(scheduler):
        # The oracle first: a bad --oracle-controller is refused before anyone teaches.
        oracle = oracle_times(world, starts, trials=trials, seed=seed, time_limit_s=time_limit_s, controller=oracle_controller,
                              n_jobs=n_jobs, progress=progress)
        taught = run_trials(_teach_trial, n_demonstrators, seed=0, n_jobs=n_jobs, progress=progress, description="teaching",
                            study_seed=seed, world=world, budget_s=minutes * 60.0, learner=dict(learner) if learner else None,
                            n=n_demonstrators, compensate=compensate, arcs=arcs)
        per_person = []
        for i, (person, t) in enumerate(zip(people, taught)):
            methods = {"hfa": t["automaton"]}
            if cloning:
                methods.update({name: make(t["automaton"]) for name, make in CLONES.items()})
            evaluated = {}
            for method, behavior in methods.items():
                rows = run_trials_from(behavior, world=world, starts=starts, trials=trials, seed=seed, time_limit_s=time_limit_s,
                                       n_jobs=n_jobs, progress=progress, description=f"{i}: {person.profile.name} ({method})")
                evaluated[method] = _figures(rows, starts, oracle)
            hfa = evaluated["hfa"]
            per_person.append({"demonstrator": i, "profile": person.profile.to_dict(), "seed": person.seed,
                               "n_examples": t["n_examples"], "n_directives": t["n_directives"], "n_episodes": t["n_episodes"],
                               "minutes": t["minutes"], "compensated_reaction_s": t["compensated_reaction_s"], "success": hfa["success_rate"] >= SUCCESS_RATE,
                               "success_rate": hfa["success_rate"], "median_time_ratio_to_oracle": hfa["median_time_ratio_to_oracle"],
                               "methods": evaluated})
    k = sum(p["success"] for p in per_person)
    ratios = [p["median_time_ratio_to_oracle"] for p in per_person if p["median_time_ratio_to_oracle"] is not None]
    return {"study": "novices", "n_demonstrators": n_demonstrators, "k_succeeded": k, "success_threshold": SUCCESS_RATE,
            "goal_met": k == n_demonstrators and n_demonstrators >= 5 and all(r <= 1.2 for r in ratios) and len(ratios) == k,
            "minutes_budget": minutes, "world": world, "starts": [worlds.start_label(s) for s in starts], "trials_per_start": trials,
            "time_limit_s": time_limit_s, "seed": seed, "learner": dict(learner or {}), "compensate": compensate, "arcs": arcs, "oracle": oracle,
            "demonstrators": per_person, "wall_time_s": round(time.perf_counter() - t0, 1)}
