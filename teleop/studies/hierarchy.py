"""``hfa study hierarchy``: approach-and-stop taught as a hierarchy against one monolithic automaton.

The paper's comparison, on the humanoid with several demonstrators. Each simulated person of
:data:`teleop.studies.novices.PROFILES` records both recipes of :mod:`teleop.recording`:

* ``approach-and-stop``: first the 4-state servo ``approach`` (the person teaches it, mistakes
  and all), then ``approach_and_stop`` over it with two states, approach and stop, over the ball's
  size (taught by the stop rule at the person's reaction time, patiently: no press on a view older than its last one);
* ``monolithic-approach-and-stop``: one 5-state automaton over x, visibility and size, taught
  over the episodes of both hierarchy phases by the stop rule (patient about stopping, as the
  hierarchy's) with the person's protocol at the person's reaction time.

``teacher``: "faultless" (the default) teaches the stop rule without the person's late and wrong
presses and overshooting turns, which favours the monolithic automaton; "person" has the person
teach everything, mistakes and all, as the paper's one demonstrator taught both ways.

Both are evaluated with the goal ``stop`` (standing still 15-40 cm from the ball for 2 s) from
the same poses, with camera noise. Goal: the hierarchy needs at most half the examples for at
least the same success, counting both its phases, as the paper's expert trained the servo first and
then the top level over it; the top level alone (the cost when the servo is already in the library)
is reported beside.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path
from typing import Any, Mapping, Sequence

from hfa.library import Library
from hfa.runner import on_cluster, run_trials
from teleop import demonstration, worlds
from teleop.evaluation import run_trials_from, summarize
from teleop.recording import TEACHERS, approach_and_stop, monolithic_approach_and_stop
from teleop.studies.novices import demonstrators, measured_reaction_s, study_setup

RECIPES = {"hierarchy": (approach_and_stop, "approach_and_stop"), "monolithic": (monolithic_approach_and_stop, "approach_and_stop_flat")}


def _corrections(session) -> dict[str, int]:
    """The directives given while the automaton drove (the rest were given in training episodes), and the examples they added."""
    records = [r for r in session.records if r["op"] == "direct" and any(e["kind"] == "correction" for e in r["examples"])]
    return {"n_corrections": len(records), "n_correction_examples": sum(len(r["examples"]) for r in records)}


def _record_trial(index: int, *, study_seed: int, world: Mapping[str, Any], n: int, recipe: str, compensate: bool,
                  teacher: str) -> dict[str, Any]:
    person = demonstrators(n, seed=study_seed)[index]
    reaction_s = measured_reaction_s(person) if compensate else 0.0
    make, name = RECIPES[recipe]
    w = worlds.make_world(world)
    try:
        with tempfile.TemporaryDirectory() as tmp:
            library = Path(tmp) / "library.json"
            sessions = make(w, world, library, demonstrator=person, reaction_s=reaction_s, teacher=teacher)
            demo = demonstration.build(world, sessions, note=f"hfa study hierarchy, demonstrator {index}")
            automaton = Library(library).load(name)
    finally:
        worlds.close(w)
    phases = [{"name": p["name"], "n_examples": p["n_examples"], "n_directives": sum(e["op"] == "direct" for e in p["events"]),
               **_corrections(s)} for p, s in zip(demo["phases"], sessions)]
    return {"automaton": automaton, "phases": phases, "n_examples": sum(p["n_examples"] for p in phases),
            "n_directives": sum(p["n_directives"] for p in phases), "minutes": round(demonstration.duration_s(demo) / 60.0, 2),
            "compensated_reaction_s": reaction_s}


def hierarchy(*, n_demonstrators: int = 5, starts: Sequence[Any] = (1, 2, 3), trials: int = 5, time_limit_s: float = 90.0,
              seed: int = 0, world_params: Mapping[str, Any] | None = None, compensate: bool = False, teacher: str = "faultless",
              n_jobs: int = -1, scheduler: str | None = None, progress: bool = True) -> dict[str, Any]:
    """Run the comparison; returns its figures (every trial included under ``trials``).

    ``compensate``: every session (hierarchy and monolithic alike) compensates the person's measured reaction time.
    ``teacher``: who teaches the top level and the monolithic automaton by the stop rule (:data:`teleop.recording.TEACHERS`).
    """
    if teacher not in TEACHERS:
        raise ValueError(f"teacher must be one of {', '.join(TEACHERS)}, got {teacher!r}")
    people, world, starts = study_setup(n_demonstrators, starts, trials, time_limit_s, seed, world_params)
    t0 = time.perf_counter()
    per_person: list[dict[str, Any]] = [{"demonstrator": i, "profile": p.profile.to_dict(), "seed": p.seed}
                                        for i, p in enumerate(people)]
    with on_cluster(scheduler):
        for recipe in RECIPES:
            taught = run_trials(_record_trial, n_demonstrators, seed=0, n_jobs=n_jobs, progress=progress,
                                description=f"teaching ({recipe})", study_seed=seed, world=world, n=n_demonstrators, recipe=recipe,
                                compensate=compensate, teacher=teacher)
            for entry, t in zip(per_person, taught):
                rows = run_trials_from(t.pop("automaton"), world=world, starts=starts, trials=trials, seed=seed, time_limit_s=time_limit_s,
                                       goal="stop", n_jobs=n_jobs, progress=progress,
                                       description=f"{entry['demonstrator']}: {entry['profile']['name']} ({recipe})")
                n_ok = sum(r["success"] for r in rows)
                entry[recipe] = {**t, "success_rate": n_ok / len(rows), "per_start": summarize(rows, starts), "trials": rows}
    totals = {f"{recipe}_examples": sum(p[recipe]["n_examples"] for p in per_person) for recipe in RECIPES}
    for recipe in RECIPES:
        totals[f"{recipe}_directives"] = sum(p[recipe]["n_directives"] for p in per_person)
        totals[f"{recipe}_corrections"] = sum(ph["n_corrections"] for p in per_person for ph in p[recipe]["phases"])
        totals[f"{recipe}_minutes"] = round(sum(p[recipe]["minutes"] for p in per_person), 2)
        totals[f"{recipe}_success_rate"] = sum(p[recipe]["success_rate"] for p in per_person) / len(per_person)
    totals["example_ratio"] = round(totals["hierarchy_examples"] / totals["monolithic_examples"], 3)
    # What the new behaviour costs when the servo is already in the library (reported; the goal counts both phases).
    totals["top_level_examples"] = sum(p["hierarchy"]["phases"][-1]["n_examples"] for p in per_person)
    totals["top_level_example_ratio"] = round(totals["top_level_examples"] / totals["monolithic_examples"], 3)
    return {"study": "hierarchy", "n_demonstrators": n_demonstrators, "world": world, "goal": "stop",
            "starts": [worlds.start_label(s) for s in starts], "trials_per_start": trials, "time_limit_s": time_limit_s, "seed": seed,
            "compensate": compensate, "teacher": teacher, "totals": totals, "goal_met": totals["example_ratio"] <= 0.5 and totals["hierarchy_success_rate"] >= totals["monolithic_success_rate"],
            "demonstrators": per_person, "wall_time_s": round(time.perf_counter() - t0, 1)}
