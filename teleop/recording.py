"""The shipped demonstrations, and how ``hfa record-demo`` makes them again.

Both are made by :class:`teleop.demonstrators.ExpertDemonstrator` (the paper's forwardL/forwardR
protocol with a person's reaction delay), training first and then correcting the automaton while
it drives, from the paper's three start poses:

* ``ball-servo``: the 4-state automaton ``ball_servo`` (left, right, forwardL, forwardR over the
  ball's x and visibility).
* ``ball-servo-arcs``: the same taught the same way as ``ball_servo_arcs``, whose forwardL and
  forwardR walk on arcs toward the side the ball is seen on (a world that declares the arcs, the
  humanoid; not shipped, measured in docs/studies.md).
* ``approach-and-stop``: the paper's hierarchy. Phase 1 trains and saves ``approach`` (the same
  4-state servo); phase 2 trains ``approach_and_stop`` with the states ``approach`` (the saved
  automaton) and ``stop``, over the ball's size: approach until the ball is big enough, then stop.
  How big is the world's own stop teacher's to say (its camera), registered with the world id
  (``hfa.registry.demonstrator(id, "stop_when_big")``), so a world without one has no such recipe.
* ``monolithic-approach-and-stop``: the same task as one 5-state automaton over the episodes of
  both hierarchy phases (the paper's comparison; not shipped). By default a novice's mistakes apply to the
  servo phase only and the stop rule is the expert's, patient (it presses into or out of stop only
  on what it saw after its last press: the ball's size jumps around the stop threshold); with
  ``teacher="person"`` a :class:`~teleop.demonstrators.SimulatedNovice` teaches the stop rule
  itself, as patient, with its own reaction times and mistakes.
* ``doorkey`` (world ``hfa/DoorKey-v0``): phase 1 teaches the parameterised ``go_to(target)``
  once, over episodes bound in turn to the key, the door and the goal; phase 2 teaches ``doorkey``
  with go_to(key), pickup, go_to(door), toggle, go_to(goal) and forward (see
  :mod:`hfa.doorkey_demo`; its scripted teachers decide from the features alone).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Callable, Mapping

from hfa import registry
from teleop import demonstration, worlds
from teleop.demonstrators import ExpertDemonstrator, NoviceDemonstrator, SimulatedNovice, VectorDemonstrator
from teleop.journal import Journal
from teleop.script import Episode, run
from teleop.session import Session

BALL_SERVO_STATES = {"left": "turn_left", "right": "turn_right", "forwardL": "walk_forward", "forwardR": "walk_forward"}
BALL_SERVO_ARC_STATES = {**BALL_SERVO_STATES, "forwardL": "walk_forward_left", "forwardR": "walk_forward_right"}
BALL_SERVO_FEATURES = ("ball_x", "ball_visible")
"""The ball's size is left out of the servo: it would let trees split on distance (docs/decisions.md)."""

SERVO_PLAN = [
    Episode(seed=11, start=1), Episode(seed=12, start=2), Episode(seed=13, start=3),
    Episode(seed=14, start=2, test=True), Episode(seed=15, start=3, test=True), Episode(seed=16, start=1, test=True),
]
APPROACH_PLAN = SERVO_PLAN[:2] + [Episode(seed=13, start=3, test=True), Episode(seed=14, start=2, test=True)]
STOP_PLAN = [
    Episode(seed=21, start=1, end_state="stop", time_limit_s=45.0),
    Episode(seed=22, start=3, test=True, end_state="stop", time_limit_s=45.0),
    Episode(seed=23, start=2, test=True, end_state="stop", time_limit_s=45.0),
    Episode(seed=24, start=1, test=True, end_state="stop", time_limit_s=45.0),
]
MAX_DEMO_S = 300.0
"""A shipped demonstration lasts at most five minutes of simulated time, as the paper's novices trained."""


def _session(world, spec, library, journal_dir, first: Episode, **kwargs: Any) -> Session:
    observers = [Journal(Path(journal_dir) / f"{kwargs['name']}.jsonl")] if journal_dir else []
    return Session(world, library=library, seed=first.seed, start=first.start, world_spec=spec, observers=observers, **kwargs)


def _play(session: Session, demonstrator, plan, on_tick) -> Session:
    try:
        return run(session, demonstrator, plan, on_tick=on_tick)
    finally:
        session.close()


def ball_servo(world, spec, library, *, demonstrator, journal_dir=None, on_tick=None, reaction_s: float = 0.0,
               name: str = "ball_servo", states: Mapping[str, str] = BALL_SERVO_STATES) -> list[Session]:
    """Record the 4-state ball-servo automaton (``reaction_s``: the person's measured reaction time, compensated in the examples)."""
    s = _session(world, spec, library, journal_dir, SERVO_PLAN[0], name=name, states=dict(states), features=BALL_SERVO_FEATURES,
                 reaction_s=reaction_s)
    return [_play(s, demonstrator, SERVO_PLAN, on_tick)]


def ball_servo_arcs(world, spec, library, **kwargs: Any) -> list[Session]:
    """Record ``ball_servo_arcs``: the ball servo whose forward states walk on arcs toward the ball's side."""
    return ball_servo(world, spec, library, name="ball_servo_arcs", states=BALL_SERVO_ARC_STATES, **kwargs)


TEACHERS = ("faultless", "person")
"""Who teaches by the stop rule: a faultless expert at the person's median reaction time, or the person, mistakes and all."""


def _stop_teacher(demonstrator, rule, *, patient, teacher: str):
    """The teacher of ``rule`` (the stop rule) for a recipe whose servo ``demonstrator`` teaches."""
    if teacher == "faultless":
        return ExpertDemonstrator(protocol=rule, reaction_s=demonstrator.reaction_s, patient=patient)
    if teacher != "person":
        raise ValueError(f"teacher must be one of {list(TEACHERS)}, got {teacher!r}")
    if not isinstance(demonstrator, SimulatedNovice):
        raise TypeError(f"teacher 'person' needs a SimulatedNovice demonstrator, got {type(demonstrator).__name__}")
    return demonstrator.deciding_by(rule, patient=patient)


def approach_and_stop(world, spec, library, *, demonstrator, journal_dir=None, on_tick=None, reaction_s: float = 0.0,
                      teacher: str = "faultless") -> list[Session]:
    """Record "approach" (taught by ``demonstrator``), then "approach until the ball is big enough, then stop" on top of it
    (``reaction_s``: the person's measured reaction time, compensated in both phases' examples; ``teacher``: who teaches
    the top level, one of :data:`TEACHERS`)."""
    stopper = _stop_teacher(demonstrator, registry.demonstrator(spec["id"], "stop_when_big"), patient=True, teacher=teacher)
    first = _session(world, spec, library, journal_dir, APPROACH_PLAN[0], name="approach", states=BALL_SERVO_STATES, features=BALL_SERVO_FEATURES,
                     reaction_s=reaction_s)
    _play(first, demonstrator, APPROACH_PLAN, on_tick)
    second = _session(world, spec, library, journal_dir, STOP_PLAN[0], name="approach_and_stop",
                      states={"approach": {"automaton": "approach"}, "stop": "stop"}, features=("ball_size", "ball_visible"), reaction_s=reaction_s)
    _play(second, stopper, STOP_PLAN, on_tick)
    return [first, second]


def describe(demonstrator) -> str:
    """How a demonstration's note names its demonstrator."""
    if isinstance(demonstrator, NoviceDemonstrator):
        return (f"the scripted novice (reaction {demonstrator.reaction_s} s, error rate {demonstrator.error_rate}, "
                f"wrong share {demonstrator.wrong_share}, seed {demonstrator.seed})")
    return f"the scripted expert (reaction {demonstrator.reaction_s} s)"


def monolithic_approach_and_stop(world, spec, library, *, demonstrator, journal_dir=None, on_tick=None,
                                 reaction_s: float = 0.0, teacher: str = "faultless") -> list[Session]:
    """The same task as one automaton (left, right, forwardL, forwardR, stop over x, visibility and size),
    taught over the hierarchy's episodes: the paper's comparison (variant a); ``reaction_s`` as for the hierarchy.
    ``teacher`` "person": the person decides by the stop rule over their own servo choice (overshooting turns included)."""
    rule = registry.demonstrator(spec["id"], "stop_when_big", servo=demonstrator if teacher == "person" else demonstrator.protocol)
    stopper = _stop_teacher(demonstrator, rule, patient={"stop"}, teacher=teacher)
    s = _session(world, spec, library, journal_dir, SERVO_PLAN[0], name="approach_and_stop_flat",
                 states={**BALL_SERVO_STATES, "stop": "stop"}, features=(*BALL_SERVO_FEATURES, "ball_size"), reaction_s=reaction_s)
    plan = [Episode(seed=e.seed, start=e.start, test=e.test, end_state="stop", time_limit_s=45.0) for e in APPROACH_PLAN + STOP_PLAN]
    return [_play(s, stopper, plan, on_tick)]


def doorkey(world, spec, library, *, demonstrator=None, journal_dir=None, on_tick=None) -> list[Session]:
    """Record ``go_to(target)`` taught once, then ``doorkey`` using it three times (MiniGrid DoorKey)."""
    from hfa import doorkey_demo as dk

    go_to = dk.go_to_automaton()
    plan = [Episode(seed=e.seed, start=e.start, test=e.test, bindings={"target": e.target}, until_flag=True, time_limit_s=20.0)
            for e in dk.go_to_plan(dk.GO_TO_EPISODES)]
    first = _session(world, spec, library, journal_dir, plan[0], name="go_to", states={s: s for s in dk.GO_TO_STATES},
                     features=[{**u.feature.to_dict(), **({"bindings": dict(u.bindings)} if u.bindings else {})} for u in go_to.feature_uses[:-2]],
                     parameters=go_to.parameters, bindings=plan[0].bindings)
    _play(first, VectorDemonstrator(dk.GoToDemonstrator()), plan, on_tick)
    top = dk.doorkey_automaton(go_to)
    states = {name: ({"automaton": "go_to", "bindings": dict(st.bindings)} if st.behavior is go_to else st.behavior.name)
              for name, st in top.states.items() if name != "start"}
    top_plan = [Episode(seed=e.seed, start=e.start, test=e.test, time_limit_s=40.0) for e in dk.TOP_PLAN]
    second = _session(world, spec, library, journal_dir, top_plan[0], name="doorkey", states=states,
                      features=[{**u.feature.to_dict(), **({"bindings": dict(u.bindings)} if u.bindings else {})} for u in top.feature_uses[:-2]])
    _play(second, VectorDemonstrator(dk.DoorKeyDemonstrator()), top_plan, on_tick)
    return [first, second]


RECIPES: dict[str, Callable[..., list[Session]]] = {"ball-servo": ball_servo, "ball-servo-arcs": ball_servo_arcs, "approach-and-stop": approach_and_stop,
                                                    "monolithic-approach-and-stop": monolithic_approach_and_stop, "doorkey": doorkey}


def record(recipe: str, *, world: Mapping[str, Any], library: str | os.PathLike, demonstrator=None, journal_dir=None,
           on_tick=None) -> dict[str, Any]:
    """Run a recipe in a world of the given spec and return its demonstration (checked).

    ``demonstrator`` teaches the servo (default: :class:`ExpertDemonstrator`); it needs a ``reaction_s``.
    """
    if recipe not in RECIPES:
        raise ValueError(f"unknown demonstration {recipe!r}; known: {sorted(RECIPES)}")
    spec = worlds.check_spec(world)
    demonstrator = demonstrator if demonstrator is not None else ExpertDemonstrator()
    w = worlds.make_world(spec)
    try:
        sessions = RECIPES[recipe](w, spec, library, demonstrator=demonstrator, journal_dir=journal_dir, on_tick=on_tick)
    finally:
        worlds.close(w)
    teacher = "the scripted teachers of hfa.doorkey_demo (deciding from the features)" if recipe == "doorkey" else describe(demonstrator)
    note = f"recorded by `hfa record-demo {recipe} --world {spec['id']}` with {teacher}"
    return demonstration.build(spec, sessions, note=note)
