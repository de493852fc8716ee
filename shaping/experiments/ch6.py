"""Ch. 6's experiments 1-6 (§6.5): learning {αβ}* with a state word, ``hfa shaping run ch6-expN``.

Every trial follows §6.3.5 (L617-L624): a basic session of 4,000 cycles (α and β learn, the
state word forced), a coordinator session of 12,000 cycles (only the coordinator learns) and a
test session of 4,000 cycles with learning off, 12 trials per experiment. The test reports the
basic behaviours (α over the cycles LCS_α acted, β likewise, inspected as L626 allows), and the
coordinator's **Maintain** (cycles after no signal) and **Switch** (cycles after a signal)
performance, judged from behaviour by the experiment's RP, which never reads the state word (L624).
The Mann-Whitney tests are the book's (L700, L706, L721), two-sided, tie-corrected.

=====  ==============  ==========  ======  =============  ========  ================
Exp.   transitions     RP          sensor  communication  transfer  control compared
=====  ==============  ==========  ======  =============  ========  ================
1      external        flexible    no      no             no        (rigid RP, L662)
2      external        flexible    no      colour         no        Exp. 1
3      external        flexible    no      no             1-D       Exp. 1
4      result-based    rigid       yes     no             no        Exp. 1 (L708)
5      result-based    rigid       yes     colour         no        Exp. 4
6      result-based    rigid       yes     no             1-D       Exp. 4
=====  ==============  ==========  ======  =============  ========  ================

Decisions where the book is silent (docs/shaping-reproduction.md, chapter 6): see the constants.
"""

from __future__ import annotations

import copy
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np
from scipy.stats import mannwhitneyu

from hfa.runner import run_trials
from shaping.experiments.report import cycles as scaled, mean_sd, write_table
from shaping.experiments.settings import LCS_PARAMS
from shaping.forgetful import ForgetfulWorld, RailWorld, other
from shaping.phase_trainers import COLOURS, PHASES, BasicTrainer, FlexibleRP, RigidRP, approaches, book_tables
from shaping.state_word import StateWordController

BASIC_CYCLES, COORDINATOR_CYCLES, TEST_CYCLES = 4000, 12000, 4000
"""Session lengths (L619)."""
N_TRIALS = 12
"""Trials per experiment (L617)."""
BASIC_LESSON_CYCLES = 200
"""Basic session: the forced state word flips when the agent reaches its object's signal area,
or after this many cycles (notes §2.12 #7)."""
CURVE_POINTS = 48
"""Points of a cumulative learning curve (one every 250 cycles of the coordinator session)."""
NEARLY_PERFECT = 0.95
"""What "almost perfect" (L699) is taken to mean: test Maintain and Switch at least this."""
TASKS = ("maintain", "switch")


@dataclass(frozen=True)
class Setup:
    """One experiment's conditions (§6.5)."""

    transitions: str
    rp: str
    reinforcement_sensor: bool = False
    colour: bool = False
    transfer: bool = False


SETUPS = {
    "exp1": Setup("external", "flexible"),
    "exp2": Setup("external", "flexible", colour=True),
    "exp3": Setup("external", "flexible", transfer=True),
    "exp4": Setup("result", "rigid", reinforcement_sensor=True),
    "exp5": Setup("result", "rigid", reinforcement_sensor=True, colour=True),
    "exp6": Setup("result", "rigid", reinforcement_sensor=True, transfer=True),
    "rigid": Setup("external", "rigid"),
}
"""The six experiments and the rigid-RP control of L662 (external signals, no sensor)."""
COMPARISONS = {"exp1": ("rigid",), "exp2": ("exp1",), "exp3": ("exp1",), "exp4": ("exp1",), "exp5": ("exp4",),
               "exp6": ("exp4",)}
"""What each experiment is compared with."""
BOOK_P = {("exp2", "exp1"): (0.4529, 0.0996), ("exp3", "exp1"): (0.1059, 0.0018), ("exp5", "exp4"): (0.0012, 0.0032),
          ("exp6", "exp4"): (0.0001, 0.0002)}
"""The book's Mann-Whitney p (maintain, switch), L700, L721."""
BOOK_BASIC = (0.9337, 0.0471)
"""The one test figure the OCR kept: a basic behaviour in Exp. 1, mean and s.d. (L687)."""
RPS = {"flexible": FlexibleRP, "rigid": RigidRP}
RP_TABLES = {"exp1": False, "exp4": True, "exp5": True, "exp6": True}
"""The experiments that print the rigid RP's tables, by whether the reinforcement sensor is on: Exp. 1
with its control, the rigid RP on external signals (Tables 6.1-6.3, L631-L662), and Exp. 4-6, the
rigid RP with the sensor (Tables 6.4, 6.5, L668)."""


def _world(setup: Setup, rail: bool, seed: int) -> ForgetfulWorld:
    world = (RailWorld if rail else ForgetfulWorld)(transitions=setup.transitions)
    world.reset(seed=seed)
    return world


def controller_for(setup: Setup, seed: int) -> StateWordController:
    """A fresh Fig. 6.2 controller with the experiment's interface."""
    return StateWordController(colour=setup.colour, reinforcement_sensor=setup.reinforcement_sensor,
                               lcs_params=LCS_PARAMS, random_state=seed).reset()


# ---------------------------------------------------------------------- the three sessions

def basic_session(controller: StateWordController, world: ForgetfulWorld, cycles: int, *, colour: bool) -> list[bool]:
    """α and β learn with the state word forced (L619); the executed module is judged on
    approaching its object (and, with communication, showing its colour, L692)."""
    trainer, target, since = BasicTrainer(), "A", 0
    curve = []
    for _ in range(cycles):
        decision = controller.act(world.sensors(), learning={"alpha", "beta"}, force_state=PHASES.index(target))
        move = world.execute(decision.command)
        correct = trainer.correct_for(target, move, decision.colour, communication=colour)
        controller.learn({decision.executed: trainer.reinforcement(correct)})
        curve.append(correct)
        since += 1
        if world.near(target) or since >= BASIC_LESSON_CYCLES:
            target, since = other(target), 0
    return curve


def coordinator_session(controller: StateWordController, world: ForgetfulWorld, trainer: RigidRP,
                        cycles: int) -> tuple[list[int], list[bool]]:
    """Only the coordinator learns (L619). Returns the transition bit and the trainer's verdict
    of every cycle; the reinforcement sensor reads the sign of the last reinforcement (L668)."""
    controller.restart()
    trainer.reset("A")
    world.set_goal("A")
    transitions, verdicts, last = [], [], True
    for _ in range(cycles):
        decision = controller.act(world.sensors(), learning={"coordinator"}, reinforcement_bit=int(last))
        move = world.execute(decision.command)
        last = trainer.judge_cycle(bool(decision.transition), move, decision.colour)
        controller.learn({"coordinator": trainer.reinforcement(last)})
        transitions.append(decision.transition)
        verdicts.append(last)
    return transitions, verdicts


@dataclass(frozen=True)
class Step:
    """What a tested agent did in one cycle: the command, the phase it acted in and the one before
    (its state word, or an automaton's state), the transition bit it read, its colour."""

    command: int | None
    previous: str
    phase: str
    transition: int
    colour: int | None = None


def judged_test(world: ForgetfulWorld, scorer: RigidRP, cycles: int, act: Callable[[Mapping[str, int], bool], Step],
                *, colour: bool = False) -> dict[str, Any]:
    """The test session's scoring, the same for every agent: ``act(sensors, last_verdict)`` drives
    one cycle, ``scorer`` judges it from behaviour. Returns P for α (cycles acted in phase α), β,
    Maintain (after no signal) and Switch (after a signal), the colour shown, and how often the
    agent's own phase was kept / flipped as it should be (inspected, not the book's measure)."""
    scorer.reset("A")
    world.set_goal("A")
    counts = {k: [0, 0] for k in ("alpha", "beta", "maintain", "switch", "colour", "coordinator_maintain",
                                  "coordinator_switch")}
    last = True
    for _ in range(cycles):
        step = act(world.sensors(), last)
        move = world.execute(step.command)
        last = scorer.judge_cycle(bool(step.transition), move)
        task = TASKS[step.transition]
        for key, ok in ((("alpha", "beta")[PHASES.index(step.phase)], approaches(move, step.phase)), (task, last),
                        (f"coordinator_{task}", (step.phase != step.previous) == bool(step.transition)),
                        ("colour", step.colour == COLOURS[step.phase])):
            counts[key][0] += ok
            counts[key][1] += 1
    out = {k: (c / n if n else None) for k, (c, n) in counts.items()}
    if not colour:
        out["colour"] = None
    out["n_switch"] = counts["switch"][1]
    return out


def test_session(controller: StateWordController, world: ForgetfulWorld, scorer: RigidRP, cycles: int, *,
                 advisor: bool = False) -> dict[str, Any]:
    """Learning off (L619), judged by :func:`judged_test`. The reinforcement sensor is clamped to
    1 (L673) or, with ``advisor``, reads the scorer's verdicts (the trainer as advisor, L673-L676)."""
    controller.restart()

    def act(sensors: Mapping[str, int], last: bool) -> Step:
        decision = controller.act(sensors, reinforcement_bit=int(last) if advisor else 1)
        controller.learn({})
        return Step(decision.command, PHASES[decision.previous], PHASES[decision.state_word], decision.transition,
                    decision.colour)

    return judged_test(world, scorer, cycles, act, colour=controller.colour)


def cumulative(flags: Sequence[bool], mask: Sequence[bool], points: int = CURVE_POINTS) -> list[float | None]:
    """P_learn(t) = correct / judged from the session's start (L619-L624), at ``points`` even steps,
    over the cycles where ``mask`` is true."""
    flags, mask = np.asarray(flags, dtype=bool), np.asarray(mask, dtype=bool)
    correct, judged = np.cumsum(flags & mask), np.cumsum(mask)
    at = np.linspace(len(flags) / points, len(flags), points).astype(int) - 1 if len(flags) else []
    return [float(correct[i] / judged[i]) if judged[i] else None for i in at]


# ---------------------------------------------------------------------- one trial

def trial(seed: int, *, experiment: str, basic_cycles: int, coordinator_cycles: int, test_cycles: int,
          rail: bool = False, coordinator: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """One trial of ``experiment`` (a key of :data:`SETUPS`): the three sessions in the 2-D world,
    or on the rail. With ``coordinator`` (a transfer), the coordinator session is replaced by
    copying those rules in (L695)."""
    if experiment not in SETUPS:
        raise ValueError(f"ch6 trial: experiment={experiment!r} must be one of {list(SETUPS)}")
    setup = SETUPS[experiment]
    seeds = np.random.SeedSequence(seed).generate_state(2)
    controller = controller_for(setup, seed)
    world = _world(setup, rail, int(seeds[0]))
    basic = basic_session(controller, world, basic_cycles, colour=setup.colour)
    rp = RPS[setup.rp]
    out: dict[str, Any] = {"seed": seed, "basic_learning": float(np.mean(basic)) if basic else None}
    if coordinator is not None:
        controller.load_coordinator(coordinator)
        out["curves"] = None
    else:
        transitions, verdicts = coordinator_session(controller, world, rp(communication=setup.colour), coordinator_cycles)
        signal = np.asarray(transitions, dtype=bool)
        out["curves"] = {"maintain": cumulative(verdicts, ~signal), "switch": cumulative(verdicts, signal)}
    out["policy"] = {"".join(map(str, k)): v for k, v in controller.policy().items()}
    if setup.reinforcement_sensor:  # the advisor's test runs on a copy of the agent and the world
        advised = copy.deepcopy((controller, world))
        out["advisor"] = test_session(*advised, rp(), test_cycles, advisor=True)
    out["test"] = test_session(controller, world, rp(), test_cycles)
    out["coordinator"] = controller.coordinator_to_dict() if rail else None
    return out


def _best(trials: Sequence[Mapping[str, Any]]) -> Mapping[str, Any]:
    """The trial with the best test coordination (Maintain + Switch), earliest on ties (L695)."""
    return max(trials, key=lambda t: ((t["test"]["maintain"] or 0.0) + (t["test"]["switch"] or 0.0), -t["seed"]))


def run_condition(experiment: str, *, runs: int, seed: int, scale: float, progress: bool, n_jobs: int) -> dict[str, Any]:
    """All trials of one experiment (with the 1-D stage of a transfer)."""
    lengths = {"basic_cycles": scaled(BASIC_CYCLES, scale), "coordinator_cycles": scaled(COORDINATOR_CYCLES, scale),
               "test_cycles": scaled(TEST_CYCLES, scale)}
    setup = SETUPS[experiment]
    out: dict[str, Any] = {"setup": asdict(setup), **lengths}
    coordinator = None
    if setup.transfer:
        rail = run_trials(trial, runs, seed=seed, n_jobs=n_jobs, progress=progress, description=f"ch6 {experiment}: 1-D",
                          experiment=experiment, rail=True, **lengths)
        best = _best(rail)
        coordinator = best["coordinator"]
        out["rail"] = summarise(rail)
        out["rail"]["best_seed"] = best["seed"]
        out["rail"]["best_policy"] = best["policy"]
    trials = run_trials(trial, runs, seed=seed, n_jobs=n_jobs, progress=progress, description=f"ch6 {experiment}",
                        experiment=experiment, coordinator=coordinator, **lengths)
    out.update(summarise(trials))
    return out


def summarise(trials: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """Mean and s.d. of every test figure, the per-trial values and the mean learning curves."""
    keys = ("alpha", "beta", "maintain", "switch", "colour", "coordinator_maintain", "coordinator_switch")
    out: dict[str, Any] = {"test": {}, "values": {}}
    for key in keys:
        values = [t["test"][key] for t in trials]
        m, s = mean_sd(values)
        out["test"][key] = {"mean": m, "sd": s}
        out["values"][key] = values
    if "advisor" in trials[0]:
        out["advisor"] = {k: dict(zip(("mean", "sd"), mean_sd([t["advisor"][k] for t in trials]))) for k in TASKS}
    out["perfect_policy_trials"] = sum(_implements_task(t["policy"]) for t in trials)
    out["basic_learning"] = mean_sd([t["basic_learning"] for t in trials])[0]
    if trials[0]["curves"] is not None:
        out["curves"] = {task: _mean_curve([t["curves"][task] for t in trials]) for task in TASKS}
    return out


def _implements_task(policy: Mapping[str, int | None]) -> bool:
    """Whether the coordinator's strongest rules keep the word without a signal and flip it on one
    (for inputs whose reinforcement bit, if any, is 1: the normal rules, L673)."""
    return all(v == (int(k[0]) ^ int(k[1])) for k, v in policy.items() if len(k) == 2 or k[2] == "1")


def _mean_curve(curves: Sequence[Sequence[float | None]]) -> list[float | None]:
    rows = list(zip(*curves))
    return [float(np.mean([v for v in row if v is not None])) if any(v is not None for v in row) else None for row in rows]


def mann_whitney(a: Sequence[float | None], b: Sequence[float | None]) -> float | None:
    """Two-sided Mann-Whitney p, adjusted for ties (L626, L700); None if a sample is empty or constant."""
    x, y = [v for v in a if v is not None], [v for v in b if v is not None]
    if not x or not y or len(set(x) | set(y)) < 2:
        return None
    return float(mannwhitneyu(x, y, alternative="two-sided", method="asymptotic").pvalue)


# ---------------------------------------------------------------------- the commands

def _figures(summary: Mapping[str, Any]) -> list[Any]:
    test = summary["test"]
    return [*(test[k][m] for k in ("alpha", "beta", "maintain", "switch") for m in ("mean", "sd")),
            test["coordinator_maintain"]["mean"], test["coordinator_switch"]["mean"], summary["perfect_policy_trials"]]


def _direction(a: float | None, b: float | None) -> str:
    if a is None or b is None:
        return "–"
    return ">" if a > b else "<" if a < b else "="


def _num(value: float | None, digits: int = 3) -> str:
    return "–" if value is None else f"{value:.{digits}f}"


def _claims(name: str, results: Mapping[str, Any], p: Mapping[tuple[str, str, str], float | None]) -> list[dict[str, Any]]:
    """The book's qualitative claims this experiment tests, each held or failed with its figures."""
    def m(condition: str, task: str) -> float | None:
        return results[condition]["test"][task]["mean"]

    def claim(text: str, line: str, held: bool, figures: str) -> dict[str, Any]:
        return {"claim": text, "line": line, "held": bool(held), "figures": figures}

    def better(a: str, b: str, task: str, significant: bool) -> bool:
        pv = p.get((a, b, task))
        return (m(a, task) or 0.0) > (m(b, task) or 0.0) and (not significant or (pv is not None and pv < 0.05))

    def text(a: str, b: str, task: str) -> str:
        pv = p.get((a, b, task))
        return f"{task} {a} {_num(m(a, task))} vs {b} {_num(m(b, task))}, p = {_num(pv, 4)}"

    out = []
    if name == "exp1":
        out.append(claim("Maintain is learned better than Switch", "L679", (m("exp1", "maintain") or 0) > (m("exp1", "switch") or 0),
                         f"maintain {_num(m('exp1', 'maintain'))}, switch {_num(m('exp1', 'switch'))}"))
        out.append(claim("the rigid RP (external signals, no reinforcement sensor) cannot be learned: no trial's "
                         "coordinator implements the task, and its Maintain is significantly lower", "L662",
                         results["rigid"]["perfect_policy_trials"] == 0 and better("exp1", "rigid", "maintain", True),
                         f"{text('exp1', 'rigid', 'maintain')}; {text('exp1', 'rigid', 'switch')}; coordinators implementing "
                         f"the task: rigid {results['rigid']['perfect_policy_trials']}, flexible "
                         f"{results['exp1']['perfect_policy_trials']} of {len(results['exp1']['values']['switch'])}"))
    elif name in ("exp2", "exp5"):
        control = COMPARISONS[name][0]
        significant = name == "exp5"
        held = better(name, control, "switch", significant) and (not significant or better(name, control, "maintain", True))
        out.append(claim("agent-to-trainer communication raises the coordinator's performance",
                         "L695" if name == "exp2" else "L709", held,
                         f"{text(name, control, 'maintain')}; {text(name, control, 'switch')}"))
    elif name in ("exp3", "exp6"):
        rail = results[name]["rail"]["test"]
        control = COMPARISONS[name][0]
        out.append(claim("in the 1-D environment the coordination is almost perfect", "L699",
                         min(rail["maintain"]["mean"] or 0, rail["switch"]["mean"] or 0) >= NEARLY_PERFECT,
                         f"1-D test maintain {_num(rail['maintain']['mean'])}, switch {_num(rail['switch']['mean'])} "
                         f"(threshold {NEARLY_PERFECT})"))
        out.append(claim("transfer of the coordinator raises the switch performance", "L706" if name == "exp3" else "L721",
                         better(name, control, "switch", True), text(name, control, "switch")))
    elif name == "exp4":
        out.append(claim("Exp. 4's switch is poorer than Exp. 1's", "L708", (m("exp4", "switch") or 0) < (m("exp1", "switch") or 0),
                         text("exp4", "exp1", "switch")))
    return out


def run(name: str, *, runs: int = N_TRIALS, seed: int = 0, scale: float = 1.0, out_dir: Path, progress: bool = True,
        n_jobs: int = -1) -> dict[str, Any]:
    """``hfa shaping run ch6-expN``: the experiment, its controls, the tests, the claims, the plots."""
    if name not in COMPARISONS:
        raise ValueError(f"ch6: experiment {name!r} must be one of {list(COMPARISONS)}")
    runs = max(2, runs)
    results = {c: run_condition(c, runs=runs, seed=seed, scale=scale, progress=progress, n_jobs=n_jobs)
               for c in (name, *COMPARISONS[name])}
    rows = [[c, *_figures(results[c])] for c in results]
    if "rail" in results[name]:
        rows.insert(1, [f"{name}, 1-D rail (before transfer; best seed {results[name]['rail']['best_seed']})",
                        *_figures(results[name]["rail"])])
    headers = ["condition", "alpha", "sd", "beta", "sd", "Maintain", "sd", "Switch", "sd", "coordinator keeps (inspected)",
               "coordinator flips (inspected)", "trials whose coordinator implements the task"]
    files = {"table": write_table(out_dir, f"ch6-{name}", headers, rows,
                                  f"Test session of {results[name]['test_cycles']} cycles, learning off, mean over {runs} trials "
                                  f"(book: 12). Basic session {results[name]['basic_cycles']} cycles, coordinator session "
                                  f"{results[name]['coordinator_cycles']}. Book, one basic behaviour in Exp. 1: "
                                  f"{BOOK_BASIC[0]} (s.d. {BOOK_BASIC[1]}), L687.")}
    p, comparison_rows = {}, []
    for control in COMPARISONS[name]:
        for i, task in enumerate(TASKS):
            pv = mann_whitney(results[name]["values"][task], results[control]["values"][task])
            p[(name, control, task)] = pv
            book = BOOK_P.get((name, control))
            comparison_rows.append([f"{name} vs {control}", task, results[name]["test"][task]["mean"],
                                    _direction(results[name]["test"][task]["mean"], results[control]["test"][task]["mean"]),
                                    results[control]["test"][task]["mean"], pv, None if book is None else book[i]])
    files["mann_whitney"] = write_table(out_dir, f"ch6-{name}-mann-whitney", ["comparison", "task", name, "", "control",
                                                                              "p (two-sided, ties)", "book p"], comparison_rows)
    if "advisor" in results[name]:
        advisor_rows = [[c, results[c]["test"]["maintain"]["mean"], results[c]["test"]["switch"]["mean"],
                         results[c]["advisor"]["maintain"]["mean"], results[c]["advisor"]["switch"]["mean"]]
                        for c in results if "advisor" in results[c]]
        files["advisor"] = write_table(out_dir, f"ch6-{name}-advisor", ["condition", "Maintain, sensor clamped to 1",
                                                                        "Switch, clamped", "Maintain, trainer as advisor",
                                                                        "Switch, advisor"], advisor_rows,
                                       "The same learned agents tested twice: reinforcement sensor clamped to 1 (L673), and "
                                       "fed by the trainer's verdicts with learning off (the advisor, L673-L676).")
    rp_tables = book_tables(reinforcement_sensor=RP_TABLES[name]) if name in RP_TABLES else {}
    for number, table in rp_tables.items():
        files[f"table_{number}"] = write_table(out_dir, f"ch6-{name}-table-{number}", table["headers"], table["rows"],
                                               table["notes"], title=table["title"])
    files.update(plot(out_dir, name, results))
    claims = _claims(name, results, p)
    return {"experiment": f"ch6-{name}", "runs": runs, "seed": seed, "scale": scale, "results": results,
            "mann_whitney": {f"{a} vs {b}: {task}": pv for (a, b, task), pv in p.items()}, "rp_tables": rp_tables,
            "claims": claims, "files": files}


FIGURES = {"exp1": "6.3", "exp2": "6.5", "exp3": "6.8", "exp4": "6.9", "exp5": "6.10", "exp6": "6.12"}
RAIL_FIGURES = {"exp3": "6.7", "exp6": "6.11"}


def plot(out_dir: Path, name: str, results: Mapping[str, Any]) -> dict[str, str]:
    """Figures like 6.3-6.12: the coordinator's learning curves (cumulative P of Maintain and
    Switch, mean over trials) beside the test session's figures of every condition."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from hfa.files import save_figure

    panels = [(f"Fig. {FIGURES[name]}", name, {c: results[c] for c in results})]
    if "rail" in results[name]:
        panels.insert(0, (f"Fig. {RAIL_FIGURES[name]}", f"{name}, 1-D rail", {"1-D": results[name]["rail"]}))
    files = {}
    for figure, label, conditions in panels:
        fig, (curves, bars) = plt.subplots(1, 2, figsize=(10, 4))
        learning = next(iter(conditions.values())).get("curves")
        if learning:
            n = len(learning["maintain"])
            for task in TASKS:
                x = (np.arange(n) + 1) * results[name]["coordinator_cycles"] / n / 1000
                curves.plot(x, [np.nan if v is None else v for v in learning[task]], label=task.capitalize())
            curves.set_xlabel("coordinator session cycles (thousands)")
            curves.legend()
        else:
            curves.text(0.5, 0.5, "coordinator copied from the 1-D rail:\nno coordinator session", ha="center", va="center")
        curves.set_ylim(0, 1.02)
        curves.set_ylabel("P (cumulative, mean over trials)")
        curves.set_title(f"{label}: coordinator learning")
        keys = ("alpha", "beta", "maintain", "switch")
        width = 0.8 / len(conditions)
        for i, (condition, summary) in enumerate(conditions.items()):
            means = [summary["test"][k]["mean"] or 0.0 for k in keys]
            sds = [summary["test"][k]["sd"] or 0.0 for k in keys]
            bars.bar(np.arange(4) + i * width, means, width, yerr=sds, capsize=3, label=condition)
        bars.set_xticks(np.arange(4) + 0.4 - width / 2, ["α", "β", "Maintain", "Switch"])
        bars.set_ylim(0, 1.05)
        bars.set_title("test session (mean ± s.d.)")
        bars.legend(fontsize=8)
        fig.suptitle(f"{figure}-like: Ch. 6 {label}")
        fig.tight_layout()
        key = "plot_rail" if "1-D" in label else "plot"
        files[key] = str(save_figure(fig, out_dir / f"ch6-{name}{'-rail' if key == 'plot_rail' else ''}.png"))
    return files


def command(name: str):
    """The ``hfa shaping run ch6-NAME`` entry point of one experiment."""
    def run_experiment(**kwargs: Any) -> dict[str, Any]:
        return run(name, **kwargs)

    run_experiment.__doc__ = f"Ch. 6 experiment {name[3:]} (shaping.experiments.ch6.run)."
    return run_experiment
