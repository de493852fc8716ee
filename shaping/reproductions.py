"""``hfa shaping run``: the Ch. 4-5 reproductions. Each writes a table (markdown + CSV) beside the
book's figures and a learning-curve plot like Fig. 4.3, and returns its figures as one JSON-ready
dict. Table 4.2 itself is :func:`shaping.experiments.table_4_2`; this module only tabulates it.

Runs are independent seeded trials run in parallel by :func:`hfa.runner.run_trials` (run ``i`` gets
seed ``seed + i``). ``scale`` multiplies every cycle count (1 = the defaults documented in
``docs/shaping-reproduction.md``; the smoke tests use a small fraction).
"""

from __future__ import annotations

import copy
import json
import statistics
import sys
import time
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from hfa.runner import on_cluster, run_trials
from shaping.experiments.settings import ARCH_PARAMS, LCS_PARAMS
from shaping.experiments.report import (cycles as _cycles, fmt, mean_curve, mean_sd as _mean_sd, plot_curves,
                                         save_results, windowed, write_table)
from shaping.architectures import (Architecture, StimulusResponseLCS, distributed_input, monolithic, three_level_switch,
                                  two_level_switch)
from shaping.chase import ChaseTask, RPChase
from shaping.experiments import ch6, head_to_head, sequential
from shaping.policies import SteadyStateMonitor, holistic, modular
from shaping.sessions import Session
from shaping.trainers import ChaseEscapeTrainer, ChaseFeedEscapeTrainer, SearchTrainer
from shaping.worlds import ChaseEscapeWorld, ChaseFeedEscapeWorld, SearchWorld

JUDGE = "intention"
"""Moves are judged against where the objects are when the mouse moves (see shaping.chase.RPChase)."""
CURVE_WINDOW = 250


# ---------------------------------------------------------------------- Chase/Escape (Table 4.5)

CHASE_FIELDS = ["light_position", "light_far"]
ESCAPE_FIELDS = ["lair_position", "lair_far", "predator_heard"]
BOOK_TABLE_4_5 = {  # chasing, escaping, global (L364-L376)
    "monolithic": (0.830, 0.744, 0.784),
    "holistic-switch": (0.941, 0.919, 0.933),
    "modular-switch-long": (0.980, 0.978, 0.984),
    "modular-switch-short": (0.942, 0.920, 0.931),
}
UPWARD_CLASSIFIERS = 20
"""With separate upward bits, the rules of a switch child that post them (of its 100; 8 or 32 situations, one bit)."""
TABLE_4_5_CYCLES = {"monolithic": 15000, "holistic-switch": 15000, "modular-switch-long": 5000, "modular-switch-short": 2000}
"""The book's learning cycles (per phase for the modular conditions, L377)."""


def chase_escape_session(seed: int, *, condition: str, cycles: int, credit: str = "chain", punishment: float = -15.0,
                         judge: str = JUDGE, lcs_params: Mapping[str, Any] | None = None,
                         world: type[ChaseEscapeWorld] = ChaseEscapeWorld, fields: Sequence[str] = (),
                         upward: str = "action") -> Session:
    """One Table 4.5 run's session, trained under ``condition``.

    The keywords after ``cycles`` change one setting for the ``holistic`` and ``upward-message``
    experiments: holistic credit, the trainer's punishment and judge, classifier-system
    parameters, the world, for ``condition="basic-module"`` the fields that one module of 100
    rules reads, and how a switch's modules send their upward bits (``Architecture(upward=)``).
    """
    sensors, motor_bits = world().sensor_widths, world.motor_bits
    params = {**ARCH_PARAMS, "lcs_params": {**LCS_PARAMS, **(lcs_params or {})}}
    if condition == "monolithic":
        arch = Architecture(monolithic(list(sensors)), sensors=sensors, motor_bits=motor_bits, n_classifiers=300,
                            random_state=seed, **params)
        policy = holistic(arch, cycles)
    elif condition not in ("basic-module", *TABLE_4_5_CYCLES):
        raise ValueError(f"chase_escape_trial: condition={condition!r} must be 'basic-module' or one of {list(TABLE_4_5_CYCLES)}")
    elif condition == "basic-module":
        arch = Architecture(monolithic(list(fields)), sensors=sensors, motor_bits=motor_bits,
                            n_classifiers=100, random_state=seed, **params)
        policy = holistic(arch, cycles)
    else:
        arch = Architecture(two_level_switch({"chase": CHASE_FIELDS, "escape": ESCAPE_FIELDS}), sensors=sensors,
                            motor_bits=motor_bits, n_classifiers=100, random_state=seed, upward=upward,
                            n_upward_classifiers=UPWARD_CLASSIFIERS, **params)
        policy = (holistic(arch, cycles, credit=credit) if condition == "holistic-switch"
                  else modular(arch, basic_cycles=cycles, switch_cycles=cycles))
    return Session(world, ChaseEscapeTrainer(judge=judge, punishment=punishment), arch, seed=seed).train(policy)


def chase_escape_trial(seed: int, *, condition: str, cycles: int, test_cycles: int, **setting: Any) -> dict[str, Any]:
    """One Table 4.5 run: :func:`chase_escape_session`, then a frozen test session."""
    session = chase_escape_session(seed, condition=condition, cycles=cycles, **setting)
    return {"test": session.test(test_cycles).performance(), "curve": windowed(session.curve, CURVE_WINDOW),
            "learning_tail": float(np.mean(session.curve[-test_cycles:])), "phases": session.phases}


def table_4_5(*, runs: int = 8, seed: int = 0, scale: float = 1.0, out_dir: Path, progress: bool = True,
              n_jobs: int = -1) -> dict[str, Any]:
    """Chase/Escape: monolithic, holistic switch, modular switch long and short (Table 4.5)."""
    results, curves, rows = {}, {}, []
    test_cycles = _cycles(1000, scale)
    for condition, cycles in TABLE_4_5_CYCLES.items():
        trials = run_trials(chase_escape_trial, runs, seed=seed, n_jobs=n_jobs, progress=progress, description=condition,
                            condition=condition, cycles=_cycles(cycles, scale), test_cycles=test_cycles)
        figures = {}
        for key in ("chase", "escape", "global"):
            figures[key] = _mean_sd([t["test"].get(key) for t in trials])
        results[condition] = {k: {"mean": m, "sd": s} for k, (m, s) in figures.items()}
        results[condition]["learning_cycles"] = sum(p["cycles"] for p in trials[0]["phases"])
        results[condition]["learning_tail"] = _mean_sd([t["learning_tail"] for t in trials])[0]
        curves[condition] = mean_curve([t["curve"] for t in trials])
        book = BOOK_TABLE_4_5[condition]
        rows.append([condition, results[condition]["learning_cycles"], *(x for k in ("chase", "escape", "global")
                     for x in (figures[k][0], figures[k][1], book[("chase", "escape", "global").index(k)])),
                     results[condition]["learning_tail"]])
    headers = ["architecture", "learning cycles", "chasing", "sd", "book", "escaping", "sd", "book", "global", "sd", "book",
               "global, last learning cycles"]
    files = write_table(out_dir, "table-4.5", headers, rows,
                        f"Test session of {test_cycles} cycles (learning off), mean over {runs} runs; the last column is "
                        f"P over the last {test_cycles} learning cycles.")
    files["plot"] = plot_curves(out_dir / "table-4.5.png", curves, window=CURVE_WINDOW,
                                title="Chase/Escape learning (modular: phases in sequence)")
    g = {c: results[c]["global"]["mean"] for c in results}
    ordering = g["modular-switch-long"] > g["holistic-switch"] > g["monolithic"] and g["modular-switch-short"] > g["monolithic"]
    return {"experiment": "table-4.5", "runs": runs, "seed": seed, "scale": scale, "results": results,
            "ordering_as_book": bool(ordering), "files": files}


class PredatorFreeWorld(ChaseEscapeWorld):
    """Chase/Escape with the predator kept away: the Chase goal alone, with every Chase/Escape sensor."""

    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None) -> None:
        """A seeded start as in Chase/Escape, with the predator absent whatever ``options`` say."""
        super().reset(seed=seed, options={**(options or {}), "predator": False})


HOLISTIC_VARIANTS: dict[str, tuple[dict[str, Any], tuple[str, ...]]] = {
    "as Table 4.5 (bid coefficient 0.1, credit to the chain)": ({}, tuple(TABLE_4_5_CYCLES)),
    "3 x the learning cycles": ({"cycles_factor": 3}, ("holistic-switch",)),
    "credit to every module": ({"credit": "all"}, ("holistic-switch",)),
    "credit to every module, 3 x the cycles": ({"credit": "all", "cycles_factor": 3}, ("holistic-switch",)),
    "punishment -30": ({"punishment": -30.0}, ("holistic-switch",)),
    "judging the result": ({"judge": "result"}, ("holistic-switch",)),
    "bid coefficient 0.05": ({"lcs_params": {"bid_coefficient": 0.05}}, tuple(TABLE_4_5_CYCLES)),
    "bid coefficient 0.02": ({"lcs_params": {"bid_coefficient": 0.02}}, tuple(TABLE_4_5_CYCLES)),
    "bid coefficient 0.01": ({"lcs_params": {"bid_coefficient": 0.01}}, ("holistic-switch",)),
    "no mutespec": ({"lcs_params": {"mutespec_threshold": None}}, tuple(TABLE_4_5_CYCLES)),
    "no inhibition": ({"lcs_params": {"inhibition_threshold": None}}, tuple(TABLE_4_5_CYCLES)),
    "neither mutespec nor inhibition": ({"lcs_params": {"mutespec_threshold": None, "inhibition_threshold": None}},
                                        tuple(TABLE_4_5_CYCLES)),
}
"""Settings of the ``holistic`` experiment, each with the Table 4.5 conditions it is run on."""
TRACKING_CYCLES = 5000
TRACKING_MODULES = {"blind (reads only the predator bit, always 0)": ("predator_heard",),
                    "sighted (reads the light)": tuple(CHASE_FIELDS)}


def holistic_credit(*, runs: int = 8, seed: int = 0, scale: float = 1.0, out_dir: Path, progress: bool = True,
                    n_jobs: int = -1) -> dict[str, Any]:
    """Why the frozen holistic switch of Table 4.5 fails, measured (docs/shaping-reproduction.md).

    First, how well a module does on the Chase goal without the sensor that matters: while
    learning it can repeat whatever was just rewarded, frozen it cannot. Then the holistic switch
    (and, where a setting changes every condition, the other Table 4.5 conditions) under each of
    ``HOLISTIC_VARIANTS``: test P and P over the last learning cycles.
    """
    test_cycles = _cycles(1000, scale)
    tracking, rows = {}, []
    for label, fields in TRACKING_MODULES.items():
        trials = run_trials(chase_escape_trial, runs, seed=seed, n_jobs=n_jobs, progress=progress, description=label,
                            condition="basic-module", cycles=_cycles(TRACKING_CYCLES, scale), test_cycles=test_cycles,
                            world=PredatorFreeWorld, fields=fields)
        tracking[label] = {"test": _mean_sd([t["test"]["global"] for t in trials])[0],
                           "learning_tail": _mean_sd([t["learning_tail"] for t in trials])[0]}
        rows.append([f"one module on Chase, {label}", "-", _cycles(TRACKING_CYCLES, scale), tracking[label]["test"], None,
                     tracking[label]["learning_tail"]])
    variants = {}
    for label, (setting, conditions) in HOLISTIC_VARIANTS.items():
        setting = dict(setting)
        factor = setting.pop("cycles_factor", 1)
        variants[label] = {}
        for condition in conditions:
            cycles = _cycles(factor * TABLE_4_5_CYCLES[condition], scale)
            trials = run_trials(chase_escape_trial, runs, seed=seed, n_jobs=n_jobs, progress=progress,
                                description=f"{label}: {condition}", condition=condition, cycles=cycles,
                                test_cycles=test_cycles, **setting)
            mean, sd = _mean_sd([t["test"]["global"] for t in trials])
            tail = _mean_sd([t["learning_tail"] for t in trials])[0]
            variants[label][condition] = {"global": {"mean": mean, "sd": sd}, "learning_tail": tail}
            rows.append([label, condition, sum(p["cycles"] for p in trials[0]["phases"]), mean, sd, tail])
    headers = ["setting", "architecture", "learning cycles", "global (test)", "sd", "global, last learning cycles"]
    files = write_table(out_dir, "holistic", headers, rows,
                        f"Chase/Escape, test session of {test_cycles} cycles (learning off), mean over {runs} runs; the "
                        f"last column is P over the last {test_cycles} learning cycles. Book: holistic switch 0.933, "
                        "monolithic 0.784, modular long 0.984, short 0.931.")
    g = {label: v["holistic-switch"]["global"]["mean"] for label, v in variants.items()}
    return {"experiment": "holistic", "runs": runs, "seed": seed, "scale": scale, "tracking": tracking,
            "variants": variants, "best_holistic_setting": max(g, key=g.get), "files": files}


# ---------------------------------------------------------------------- the upward bit as a message of its own

UPWARD_CONDITIONS: dict[str, tuple[str, dict[str, Any]]] = {
    "monolithic": ("monolithic", {}),
    "holistic switch, bits in the action (Table 4.5)": ("holistic-switch", {}),
    "holistic switch, bits in the action, credit to every module": ("holistic-switch", {"credit": "all"}),
    "holistic switch, separate bits, credit to the chain and the bits it read": ("holistic-switch", {"upward": "separate"}),
    "holistic switch, separate bits, credit to every module": ("holistic-switch", {"upward": "separate", "credit": "all"}),
    "modular switch long, separate bits": ("modular-switch-long", {"upward": "separate"}),
    "modular switch short, separate bits": ("modular-switch-short", {"upward": "separate"}),
}
"""Conditions of the ``upward-message`` experiment: (Table 4.5 condition, setting of chase_escape_session).
The modular switches with the bits in the action are Table 4.5's (the same seeds give the same runs)."""


class TestTrace:
    """What a frozen test did: holes (no command: the acting module has no rule) and each
    switch child's upward bit, counted with and without the predator."""

    def __init__(self, architecture: Architecture, program: ChaseEscapeTrainer) -> None:
        self.program = program
        self.children = [n for n in architecture.basic if architecture.output_bits(n)[1]]
        self.cycles = self.holes = 0
        self.bits = {n: {"predator": [0, 0], "no predator": [0, 0]} for n in self.children}

    def __call__(self, decision: Any, move: Any) -> None:
        self.cycles += 1
        self.holes += decision.command is None
        when = "predator" if self.program.active("escape", move.before) else "no predator"
        for name in self.children:
            counts = self.bits[name][when]
            counts[0] += decision.upward[name] != 0
            counts[1] += 1

    def summary(self) -> dict[str, Any]:
        """Fraction of hole cycles, and P(bit = 1) per child with and without the predator."""
        return {"holes": self.holes / self.cycles if self.cycles else None,
                "bit_1": {n: {w: (c[0] / c[1] if c[1] else None) for w, c in b.items()} for n, b in self.bits.items()}}


def upward_message_trial(seed: int, *, condition: str, cycles: int, test_cycles: int, **setting: Any) -> dict[str, Any]:
    """A Chase/Escape run, then two frozen tests from the same state: the mouse stands still on a
    hole, as in Table 4.5, or repeats its last command (what the holes cost)."""
    session = chase_escape_session(seed, condition=condition, cycles=cycles, **setting)
    repeat = copy.deepcopy(session)
    trace = TestTrace(session.architecture, session.program)
    test = session.test(test_cycles, observe=trace).performance()
    return {"test": test, "repeat_on_hole": repeat.test(test_cycles, on_hole="repeat").performance()["global"],
            "learning_tail": float(np.mean(session.curve[-test_cycles:])), "phases": session.phases, **trace.summary()}


def upward_message(*, runs: int = 8, seed: int = 0, scale: float = 1.0, out_dir: Path, progress: bool = True,
                   n_jobs: int = -1) -> dict[str, Any]:
    """Chase/Escape with each module's upward bit posted by classifiers of its own (L351, L361).

    Under ``upward="action"`` one classifier proposes a module's command and its bit, so the two
    are credited together; with separate upward classifiers the switch's reading of a bit can be
    credited apart from a command it did not execute. Does the holistic switch then beat the
    monolithic LCS, as in the book (0.933 vs 0.784)? Same seeds, cycles and test as Table 4.5.
    """
    from scipy.stats import mannwhitneyu

    test_cycles = _cycles(1000, scale)
    results, rows, globals_ = {}, [], {}
    for label, (condition, setting) in UPWARD_CONDITIONS.items():
        trials = run_trials(upward_message_trial, runs, seed=seed, n_jobs=n_jobs, progress=progress, description=label,
                            condition=condition, cycles=_cycles(TABLE_4_5_CYCLES[condition], scale),
                            test_cycles=test_cycles, **setting)
        globals_[label] = [t["test"]["global"] for t in trials]
        r = {key: _mean_sd([t["test"].get(key) for t in trials]) for key in ("chase", "escape", "global")}
        bits = {}
        for name in trials[0]["bit_1"]:
            bits[name] = {w: _mean_sd([t["bit_1"][name][w] for t in trials])[0] for w in ("predator", "no predator")}
        results[label] = {"condition": condition, **setting,
                          **{k: {"mean": m, "sd": sd} for k, (m, sd) in r.items()},
                          "learning_cycles": sum(p["cycles"] for p in trials[0]["phases"]),
                          "learning_tail": _mean_sd([t["learning_tail"] for t in trials])[0],
                          "holes": _mean_sd([t["holes"] for t in trials])[0],
                          "repeat_on_hole": _mean_sd([t["repeat_on_hole"] for t in trials])[0], "bit_1": bits}
        escape = bits.get("escape", {})
        rows.append([label, results[label]["learning_cycles"], r["chase"][0], r["escape"][0], r["global"][0], r["global"][1],
                     results[label]["learning_tail"], results[label]["holes"], results[label]["repeat_on_hole"],
                     escape.get("predator"), escape.get("no predator")])
    separate = [label for label, (c, s) in UPWARD_CONDITIONS.items() if c == "holistic-switch" and s.get("upward") == "separate"]
    best = max(separate, key=lambda label: results[label]["global"]["mean"])
    p_value = float(mannwhitneyu(globals_[best], globals_["monolithic"]).pvalue) if runs > 1 else None
    headers = ["condition", "learning cycles", "chasing", "escaping", "global (test)", "sd", "global, last learning cycles",
               "holes (no command)", "global, repeating the last command on a hole", "Escape bit 1, predator",
               "Escape bit 1, no predator"]
    files = write_table(out_dir, "upward-message", headers, rows,
                        f"Chase/Escape, test session of {test_cycles} cycles (learning off), mean over {runs} runs; "
                        f"the upward bit of each module posted by its own {UPWARD_CLASSIFIERS} classifiers ('separate', taken "
                        "from the module's 100) or as the tail of the module's action. Book: holistic switch 0.933, monolithic "
                        f"0.784. Best separate holistic switch vs monolithic: Mann-Whitney p = {fmt(p_value)}.")
    return {"experiment": "upward-message", "runs": runs, "seed": seed, "scale": scale, "results": results,
            "best_separate_holistic": best,
            "holistic_beats_monolithic": bool(results[best]["global"]["mean"] > results["monolithic"]["global"]["mean"]),
            "mann_whitney_p": p_value, "files": files}


# ---------------------------------------------------------------------- Chase/Feed/Escape (§4.4)

CFE_GROUPS = [["light_eyes"], ["food_eyes"], ["predator_eyes"]]
CFE_BASIC = {"chase": CFE_GROUPS[0], "feed": CFE_GROUPS[1], "escape": CFE_GROUPS[2]}
"""The basic modules of every Chase/Feed/Escape switch architecture and the eyes each reads."""
BOOK_CFE = {"monolithic": 0.72, "distributed-input": 0.86, "two-level-switch-modular": 0.84}
CFE_CYCLES = 30000
"""Learning cycles of the monolithic conditions (the book: 80,000, L390, L398)."""
CFE_BEHAVIOURS = ("chase", "feed", "escape", "global")


def cfe_architecture(description: Mapping[str, Any], *, n_classifiers: int, seed: int) -> Architecture:
    """``description`` built for the Chase/Feed/Escape world with this module's settings."""
    world = ChaseFeedEscapeWorld()
    return Architecture(description, sensors=world.sensor_widths, motor_bits=world.motor_bits, n_classifiers=n_classifiers,
                        random_state=seed, **ARCH_PARAMS)


def cfe_modular(arch: Architecture, cycles: int, *, final: bool, three_phase: bool = False) -> tuple:
    """Modular shaping of a Chase/Feed/Escape switch: each phase capped at ``cycles // 6`` (the
    book's phases 0-33k, 33k-48k, 48k+ of the two-level switch, L408) and ended by the
    steady-state monitor; ``final`` adds the phase where every module learns."""
    third = max(1, cycles // 6)
    return modular(arch, basic_cycles=third, switch_cycles=third, final_cycles=third if final else 0, three_phase=three_phase,
                   until_steady=SteadyStateMonitor(window=max(1, third // 5), tolerance=0.01))


def cfe_session(arch: Architecture, policy: tuple, *, seed: int, test_cycles: int) -> dict[str, Any]:
    """Shape ``arch`` in the Chase/Feed/Escape world, then a frozen test session."""
    session = Session(ChaseFeedEscapeWorld, ChaseFeedEscapeTrainer(judge=JUDGE), arch, seed=seed).train(policy)
    tail = session.curve[-max(1, len(session.curve) // 6):]
    return {"test": session.test(test_cycles).performance(), "learning_tail": float(np.mean(tail)),
            "curve": windowed(session.curve, 4 * CURVE_WINDOW), "phases": session.phases}


def cfe_summary(trials: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """Mean (and s.d.) test P per behaviour, P at the end of learning and learning cycles over runs."""
    out: dict[str, Any] = {}
    for key in CFE_BEHAVIOURS:
        m, s = _mean_sd([t["test"].get(key) for t in trials])
        out[key] = {"mean": m, "sd": s}
    out["learning_tail"] = _mean_sd([t["learning_tail"] for t in trials])[0]
    out["learning_cycles"] = statistics.fmean(sum(p["cycles"] for p in t["phases"]) for t in trials)
    return out


def cfe_trial(seed: int, *, condition: str, cycles: int, test_cycles: int) -> dict[str, Any]:
    if condition == "monolithic":
        arch = cfe_architecture(monolithic([g[0] for g in CFE_GROUPS]), n_classifiers=300, seed=seed)
        policy = holistic(arch, cycles)
    elif condition == "distributed-input":
        arch = cfe_architecture(distributed_input(CFE_GROUPS), n_classifiers=300, seed=seed)
        policy = holistic(arch, cycles)
    else:
        arch = cfe_architecture(two_level_switch(CFE_BASIC), n_classifiers=100, seed=seed)
        policy = cfe_modular(arch, cycles, final=True)
    return cfe_session(arch, policy, seed=seed, test_cycles=test_cycles)


def cfe(*, runs: int = 4, seed: int = 0, scale: float = 1.0, out_dir: Path, progress: bool = True, n_jobs: int = -1) -> dict[str, Any]:
    """Chase/Feed/Escape: monolithic vs monolithic with distributed input (plus the modular two-level switch)."""
    results, curves, rows = {}, {}, []
    test_cycles = _cycles(1000, scale)
    for condition in BOOK_CFE:
        trials = run_trials(cfe_trial, runs, seed=seed, n_jobs=n_jobs, progress=progress, description=condition,
                            condition=condition, cycles=_cycles(CFE_CYCLES, scale), test_cycles=test_cycles)
        r = results[condition] = cfe_summary(trials)
        curves[condition] = mean_curve([t["curve"] for t in trials])
        rows.append([condition, r["learning_cycles"], *(r[k]["mean"] for k in CFE_BEHAVIOURS), r["global"]["sd"],
                     r["learning_tail"], BOOK_CFE[condition]])
    headers = ["architecture", "learning cycles", "chase", "feed", "escape", "global (test)", "sd", "global (end of learning)", "book global"]
    files = write_table(out_dir, "cfe", headers, rows, f"Test session of {test_cycles} cycles, mean over {runs} runs. "
                        "Book: global P after 80,000 cycles (L390, L398, L408).")
    files["plot"] = plot_curves(out_dir / "cfe.png", curves, window=4 * CURVE_WINDOW, title="Chase/Feed/Escape learning")
    g = {c: results[c]["global"]["mean"] for c in results}
    return {"experiment": "cfe", "runs": runs, "seed": seed, "scale": scale, "results": results,
            "ordering_as_book": bool(g["distributed-input"] > g["monolithic"]), "files": files}


# ---------------------------------------------------------------------- three-level switches (§4.4.4)

THREE_LEVEL_LOWER = {"natural": ("chase", "feed"), "unnatural": ("chase", "escape")}
"""What SW1 selects between: natural (Fig. 3.4), unnatural with Feed and Escape swapped (Fig. 4.16)."""
THREE_LEVEL_CONDITIONS = {
    "natural-holistic": ("natural", "holistic"),
    "natural-two-phase": ("natural", "two-phase"),
    "natural-three-phase": ("natural", "three-phase"),
    "unnatural-holistic": ("unnatural", "holistic"),
    "unnatural-two-phase": ("unnatural", "two-phase"),
    "unnatural-three-phase": ("unnatural", "three-phase"),
    "two-level-holistic": ("two-level", "holistic"),
}
"""Condition -> (architecture, shaping policy); the two-level holistic switch is the reference of
the book's "holistic about the same as two-level holistic" (L411)."""
BOOK_THREE_LEVEL = {
    "natural-holistic": "about the same as two-level holistic (L411, Fig. 4.14)",
    "natural-two-phase": "very high (Fig. 4.15); slightly better than three-phase (L412-L415)",
    "natural-three-phase": "slightly below two-phase: the switches cannot adapt to each other (L412, L415)",
    "unnatural-holistic": "not reported",
    "unnatural-two-phase": "low global P: SW2 cannot tell Chase from Escape (L415, L426, Fig. 4.17)",
    "unnatural-three-phase": "low; two-phase again better (L426, Fig. 4.18)",
    "two-level-holistic": "comparable to monolithic, 0.72 (L403, Fig. 4.12)",
}
"""The book's findings as text: Table 4.7's values are lost (L413-L414)."""


def three_level_trial(seed: int, *, architecture: str, shaping: str, cycles: int, test_cycles: int) -> dict[str, Any]:
    """One §4.4.4 run. Modular phases as the two-level modular switch's (``cfe_modular``) but no
    all-learning phase, so the policies have the two and three phases they are named after;
    holistic shaping gets the three-phase policy's cap, ``5 * (cycles // 6)``."""
    if architecture not in ("two-level", *THREE_LEVEL_LOWER) or shaping not in ("holistic", "two-phase", "three-phase"):
        raise ValueError(f"three_level_trial: architecture={architecture!r} must be 'two-level' or one of "
                         f"{list(THREE_LEVEL_LOWER)}, shaping={shaping!r} one of 'holistic', 'two-phase', 'three-phase'")
    if architecture == "two-level":
        description = two_level_switch(CFE_BASIC)
    else:
        description = three_level_switch(CFE_BASIC, THREE_LEVEL_LOWER[architecture], name=f"{architecture}-three-level-switch")
    arch = cfe_architecture(description, n_classifiers=100, seed=seed)
    if shaping == "holistic":
        policy = holistic(arch, 5 * max(1, cycles // 6))
    else:
        policy = cfe_modular(arch, cycles, final=False, three_phase=shaping == "three-phase")
    return cfe_session(arch, policy, seed=seed, test_cycles=test_cycles)


def three_level(*, runs: int = 4, seed: int = 0, scale: float = 1.0, out_dir: Path, progress: bool = True,
                n_jobs: int = -1) -> dict[str, Any]:
    """Chase/Feed/Escape with three-level switches, natural and unnatural, holistic and two- or
    three-phase modular shaping (§4.4.4, Table 4.7, Figs. 4.14-4.18)."""
    results, curves, rows = {}, {}, []
    test_cycles = _cycles(1000, scale)
    for condition, (architecture, shaping) in THREE_LEVEL_CONDITIONS.items():
        trials = run_trials(three_level_trial, runs, seed=seed, n_jobs=n_jobs, progress=progress, description=condition,
                            architecture=architecture, shaping=shaping, cycles=_cycles(CFE_CYCLES, scale), test_cycles=test_cycles)
        r = results[condition] = cfe_summary(trials)
        r["phases"] = {p["phase"]: statistics.fmean(t["phases"][i]["cycles"] for t in trials)
                       for i, p in enumerate(trials[0]["phases"])}
        curves[condition] = mean_curve([t["curve"] for t in trials])
        rows.append([condition, r["learning_cycles"], *(r[k]["mean"] for k in CFE_BEHAVIOURS), r["global"]["sd"],
                     r["learning_tail"], BOOK_THREE_LEVEL[condition]])
    headers = ["condition", "learning cycles", "chase", "feed", "escape", "global (test)", "sd", "global (end of learning)", "book"]
    files = write_table(out_dir, "three-level", headers, rows,
                        f"Test session of {test_cycles} cycles, mean over {runs} runs; learning cycles: mean used, phases "
                        "ended by the steady-state monitor. The book's Table 4.7 values are lost (L413-L414); it says "
                        "two-phase modular shaping is slightly better than three-phase (L412-L415), holistic shaping "
                        "about the same as the two-level holistic switch (L411), and the unnatural architecture "
                        "performs worse (L415, L426).")
    files["plot"] = plot_curves(out_dir / "three-level.png", curves, window=4 * CURVE_WINDOW,
                                title="Chase/Feed/Escape, three-level switches (modular: phases in sequence)")
    g = {c: results[c]["global"]["mean"] for c in results}
    ordering = {"natural_two_phase_ge_three_phase": bool(g["natural-two-phase"] >= g["natural-three-phase"]),
                "unnatural_two_phase_ge_three_phase": bool(g["unnatural-two-phase"] >= g["unnatural-three-phase"]),
                "natural_two_phase_gt_unnatural_two_phase": bool(g["natural-two-phase"] > g["unnatural-two-phase"])}
    return {"experiment": "three-level", "runs": runs, "seed": seed, "scale": scale, "results": results,
            "ordering_as_book": ordering, "files": files}


# ---------------------------------------------------------------------- sonar granularity (Table 5.1)

GRANULARITIES = (2, 4, 8, 16, 32, 64, 128, 256)
BOOK_TABLE_5_1 = {2: 0.456, 4: 0.926, 64: 0.770}  # simulated robot, P after 5,000 cycles (L567-L579)
SEARCH_CYCLES = 5000


def search_trial(seed: int, *, granularity: int | None, cycles: int) -> dict[str, Any]:
    """One learning session of the Search task; ``granularity=None`` is the random controller."""
    world = SearchWorld(granularity=granularity or 4)
    program = SearchTrainer(judge=JUDGE)
    world.reset(seed=seed)
    if granularity is None:
        rng = np.random.default_rng(seed)
        correct = [program.judge_move(world.execute(int(rng.integers(16)))).correct for _ in range(cycles)]
    else:
        arch = Architecture(monolithic(["sonar_level"]), sensors=world.sensor_widths, motor_bits=world.motor_bits,
                            n_classifiers=300, random_state=seed, **ARCH_PARAMS)
        session = Session(lambda: SearchWorld(granularity=granularity), program, arch, seed=seed).train(holistic(arch, cycles))
        correct = session.curve
    return {"P": float(np.mean(correct)), "curve": windowed(correct, CURVE_WINDOW)}


def table_5_1(*, runs: int = 5, seed: int = 0, scale: float = 1.0, out_dir: Path, progress: bool = True, n_jobs: int = -1) -> dict[str, Any]:
    """The sonar-granularity sweep (Table 5.1, simulated column; Fig. 4.21)."""
    results, curves, rows = {}, {}, []
    cycles = _cycles(SEARCH_CYCLES, scale)
    for g in (*GRANULARITIES, None):
        label = "random" if g is None else str(g)
        trials = run_trials(search_trial, runs, seed=seed, n_jobs=n_jobs, progress=progress, description=f"granularity {label}",
                            granularity=g, cycles=cycles)
        m, s = _mean_sd([t["P"] for t in trials])
        results[label] = {"mean": m, "sd": s}
        curves[label] = mean_curve([t["curve"] for t in trials])
        rows.append([label, m, s, BOOK_TABLE_5_1.get(g)])
    files = write_table(out_dir, "table-5.1", ["granularity", "P", "sd", "book (simulated)"], rows,
                        f"P = correct moves / moves over a learning session of {cycles} cycles, mean over {runs} runs.")
    files["plot"] = plot_curves(out_dir / "table-5.1.png", curves, window=CURVE_WINDOW, title="Search with sonar granularity")
    learned = {g: results[str(g)]["mean"] for g in GRANULARITIES}
    best = max(learned, key=learned.get)
    return {"experiment": "table-5.1", "runs": runs, "seed": seed, "scale": scale, "cycles": cycles, "results": results,
            "best_granularity": best, "ordering_as_book": best == 4 and learned[2] > results["random"]["mean"], "files": files}


# ---------------------------------------------------------------------- ICS operators (Tables 4.3, 4.4, mutespec)

ICS_CYCLES = 10000
ICS_VARIANTS = {
    "LCS0": {"ga_trigger": "period"},
    "LCS0+energy": {"ga_trigger": "energy"},
    "LCS0+energy+mutespec": {"ga_trigger": "energy", "mutespec_threshold": 1.25},
    "LCS0+inhibition": {"ga_trigger": "period", "inhibition_threshold": 0.3},
}
BOOK_TABLE_4_4 = {"max_P": (0.85, 0.95), "cycles_to_0.67": (3112, 1797), "s_per_cycle": (0.75, 0.39)}
ICS_LCS_PARAMS = {**LCS_PARAMS, "life_tax": 0.005}
"""The ICS runs keep the notes' life tax (the ClassifierSystem default, as Table 4.2): they report
learning-session figures, with no frozen test whose coverage a low tax protects, and with 0.0005
the strength of the 300 initial classifiers is still draining away at 10,000 cycles, so the energy
seldom settles (NGA 1,637 instead of about 300; docs/shaping-reproduction.md)."""


def chase_lcs_trial(seed: int, *, variant: str, cycles: int) -> dict[str, Any]:
    """The Chase task (shaping.chase) learned by one LCS0/ICS variant, with timing and GA calls."""
    world, trainer = ChaseTask(random_state=seed), RPChase()
    lcs = StimulusResponseLCS.lcs0(**ICS_LCS_PARAMS, **ICS_VARIANTS[variant], random_state=seed).reset()
    message = world.reset(seed=seed)
    correct = np.zeros(cycles, dtype=bool)
    start = time.perf_counter()
    for t in range(cycles):
        action = lcs.act(message)
        reinforcement = trainer.cycle(world, action)
        lcs.learn(reinforcement)
        correct[t] = reinforcement > 0
        message = world.sense()
    elapsed = time.perf_counter() - start
    cumulative = np.cumsum(correct) / np.arange(1, cycles + 1)
    reach = np.flatnonzero(cumulative[100:] >= 0.67)
    ga = lcs.ga_cycles_
    at_100 = ga[99] if len(ga) >= 100 else None
    return {"P": float(correct.mean()), "max_P": float(cumulative[100:].max()) if cycles > 100 else float(cumulative.max()),
            "cycles_to_0.67": int(reach[0] + 101) if reach.size else None, "cycles_per_s": cycles / elapsed,
            "ga_calls": len(ga), "NGA": float(np.mean(np.diff([0, *ga]))) if ga else None,
            "P_at_100_GA": float(cumulative[at_100 - 1]) if at_100 else None,
            "curve": windowed(correct, CURVE_WINDOW)}


def ics(*, runs: int = 10, seed: int = 0, scale: float = 1.0, out_dir: Path, progress: bool = True, n_jobs: int = -1) -> dict[str, Any]:
    """The ICS operators on Chase: the energy trigger (Table 4.3), mutespec, and Table 4.4 in cycles."""
    cycles = _cycles(ICS_CYCLES, scale)
    results, curves = {}, {}
    for variant in ICS_VARIANTS:
        trials = run_trials(chase_lcs_trial, runs, seed=seed, n_jobs=n_jobs, progress=progress, description=variant,
                            variant=variant, cycles=cycles)
        results[variant] = {k: _mean_sd([t[k] for t in trials])[0] for k in
                            ("P", "max_P", "cycles_to_0.67", "cycles_per_s", "ga_calls", "NGA", "P_at_100_GA")}
        results[variant]["never_reached_0.67"] = sum(t["cycles_to_0.67"] is None for t in trials)
        curves[variant] = mean_curve([t["curve"] for t in trials])
    base, dyn = results["LCS0"], results["LCS0+inhibition"]
    rows_44 = [["max P achieved", base["max_P"], dyn["max_P"], *BOOK_TABLE_4_4["max_P"]],
               ["cycles to reach P = 0.67", base["cycles_to_0.67"], dyn["cycles_to_0.67"], *BOOK_TABLE_4_4["cycles_to_0.67"]],
               ["cycles per second", base["cycles_per_s"], dyn["cycles_per_s"], 1 / 0.75, 1 / 0.39],
               ["cycle-time ratio dynamic/LCS0", 1.0, base["cycles_per_s"] / dyn["cycles_per_s"], 1.0, 0.39 / 0.75]]
    files = {"table-4.4": write_table(out_dir, "table-4.4", ["measure", "LCS0", "LCS0 + dynamic", "book LCS0", "book dynamic"], rows_44,
                                      f"{cycles} cycles per run, mean over {runs} runs; book: 10,000 cycles, 10 runs.")}
    rows_43 = [[v, results[v]["P"], results[v]["NGA"], results[v]["ga_calls"], results[v]["P_at_100_GA"]] for v in
               ("LCS0", "LCS0+energy", "LCS0+energy+mutespec")]
    files["table-4.3"] = write_table(out_dir, "table-4.3", ["variant", "P (learning)", "NGA (cycles between GA calls)", "GA calls",
                                                            "P at the 100th GA call"], rows_43,
                                     "Book: energy raises P and shortens NGA (values lost); mutespec 0.94 vs 0.85 after 100 GA calls.")
    files["plot"] = plot_curves(out_dir / "ics.png", curves, window=CURVE_WINDOW, title="Chase: LCS0 and the ICS operators")
    return {"experiment": "ics", "runs": runs, "seed": seed, "scale": scale, "cycles": cycles, "results": results, "files": files}


# ---------------------------------------------------------------------- Table 4.2 (shaping.experiments)

def table_4_2(*, runs: int = 20, seed: int = 0, scale: float = 1.0, out_dir: Path, progress: bool = True,
              n_jobs: int = -1) -> dict[str, Any]:
    """Table 4.2 as :func:`shaping.experiments.table_4_2` computes it, written as a table."""
    from shaping import experiments

    figures = experiments.table_4_2(n_runs=max(2, runs), seed=seed, n_learning_cycles=_cycles(1000, scale),
                                    n_test_cycles=_cycles(1000, scale))
    rows = [[r["message_list_length"], r["rewards_and_punishments_mean"], r["rewards_and_punishments_sd"],
             r["book"]["rewards_and_punishments"][0], r["only_rewards_mean"], r["only_rewards_sd"],
             r["book"]["only_rewards"][0], r["mann_whitney_p"]] for r in figures["rows"]]
    figures["files"] = write_table(out_dir, "table-4.2", ["ML", "rewards & punishments", "sd", "book", "only rewards", "sd",
                                                         "book", "Mann-Whitney p"], rows)
    means = [r["rewards_and_punishments_mean"] for r in figures["rows"]]
    figures["ordering_as_book"] = bool(all(r["rewards_and_punishments_mean"] > r["only_rewards_mean"] for r in figures["rows"])
                                       and means[0] == max(means))
    return figures


EXPERIMENTS: dict[str, Callable[..., dict[str, Any]]] = {
    "table-4.2": table_4_2,
    "ics": ics,
    "table-4.5": table_4_5,
    "holistic": holistic_credit,
    "upward-message": upward_message,
    "cfe": cfe,
    "three-level": three_level,
    "table-5.1": table_5_1,
    "head-to-head": head_to_head.head_to_head,
    **{f"ch6-{name}": ch6.command(name) for name in ch6.COMPARISONS},
    "head-to-head-sequential": sequential.head_to_head_sequential,
}
"""Experiments run by ``hfa shaping run NAME``."""


def _run(args: Any) -> int:
    for bad, message in ((args.runs is not None and args.runs < 1, f"--runs must be >= 1, got {args.runs}"),
                         (not args.scale > 0, f"--scale must be > 0, got {args.scale}")):
        if bad:
            print(f"hfa shaping run: {message}", file=sys.stderr)
            return 2
    out_dir = Path(args.out) / args.name
    with on_cluster(args.scheduler):
        figures = EXPERIMENTS[args.name](**({} if args.runs is None else {"runs": args.runs}), seed=args.seed, scale=args.scale,
                                         out_dir=out_dir, progress=not args.json, n_jobs=args.jobs)
    figures["files"]["json"] = save_results(out_dir, figures)
    if args.json:
        print(json.dumps(figures, default=float))
    else:
        for name in ("markdown",):
            for f in (figures["files"], *(v for v in figures["files"].values() if isinstance(v, dict))):
                if name in f:
                    print(Path(f[name]).read_text())
        for claim in figures.get("claims", ()):
            print(f"{'HELD' if claim['held'] else 'FAILED'} ({claim['line']}): {claim['claim']} — {claim['figures']}")
        print(f"written to {out_dir}")
    return 0


def add_run_parser(subparsers: Any) -> None:
    """Add ``run EXPERIMENT`` to ``hfa shaping``."""
    p = subparsers.add_parser("run", help="run a reproduction: " + ", ".join(EXPERIMENTS))
    p.add_argument("name", metavar="EXPERIMENT", choices=list(EXPERIMENTS), help="one of " + ", ".join(EXPERIMENTS))
    p.add_argument("--runs", type=int, default=None, help="independent runs per condition (default: per experiment)")
    p.add_argument("--seed", type=int, default=0, help="seed of the first run; run i uses seed + i")
    p.add_argument("--scale", type=float, default=1.0, help="multiply every cycle count (1: the documented defaults)")
    p.add_argument("--jobs", type=int, default=-1, help="worker processes (-1: one per core)")
    p.add_argument("--scheduler", metavar="ADDR", help="run the trials on this Dask scheduler (tcp://host:8786) instead")
    p.add_argument("--out", default="shaping-results", help="directory the tables, plots and JSON go to")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=_run)
