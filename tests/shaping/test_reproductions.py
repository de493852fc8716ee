"""Smoke runs of every reproduction with tiny run counts: files written, figures shaped, deterministic."""

import json

import numpy as np
import pytest

from shaping import cli
from shaping.architectures import three_level_switch
from shaping.reproductions import (CFE_BASIC, CHASE_FIELDS, EXPERIMENTS, HOLISTIC_VARIANTS, THREE_LEVEL_CONDITIONS,
                                   UPWARD_CONDITIONS, PredatorFreeWorld, cfe_architecture, cfe_modular, cfe_session,
                                   chase_escape_trial, upward_message_trial)

SCALES = {"table-4.2": 0.05, "ics": 0.02, "table-4.5": 0.02, "cfe": 0.01, "three-level": 0.02, "holistic": 0.02, "table-5.1": 0.02, "head-to-head": 0.1,
          "upward-message": 0.02,
          **{f"ch6-exp{i}": 0.02 for i in range(1, 7)}, "head-to-head-sequential": 0.02}


@pytest.mark.parametrize("name", sorted(EXPERIMENTS))
def test_experiment_writes_its_table_and_plot(name, tmp_path):
    figures = EXPERIMENTS[name](runs=2, seed=3, scale=SCALES[name], out_dir=tmp_path, progress=False, n_jobs=1)
    assert figures["experiment"] == name
    files = [f for v in figures["files"].values() for f in (v.values() if isinstance(v, dict) else [v])]
    assert files and all((tmp_path / f).exists() for f in files)
    table = next(f for f in files if f.endswith(".md"))
    assert "|" in (tmp_path / table).read_text()
    json.dumps(figures)  # JSON-ready


def test_runs_are_deterministic(tmp_path):
    first = EXPERIMENTS["table-5.1"](runs=2, seed=1, scale=0.02, out_dir=tmp_path / "a", progress=False, n_jobs=1)
    second = EXPERIMENTS["table-5.1"](runs=2, seed=1, scale=0.02, out_dir=tmp_path / "b", progress=False, n_jobs=1)
    assert first["results"] == second["results"]
    assert set(first["results"]) == {"2", "4", "8", "16", "32", "64", "128", "256", "random"}


def test_cli_run_prints_one_json_object(tmp_path, capsys):
    assert cli.main(["run", "table-5.1", "--runs", "2", "--scale", "0.02", "--jobs", "1", "--json", "--out", str(tmp_path)]) == 0
    figures = json.loads(capsys.readouterr().out)
    assert figures["experiment"] == "table-5.1" and (tmp_path / "table-5.1" / "table-5.1.json").exists()


def test_cli_refuses_bad_arguments(tmp_path, capsys):
    assert cli.main(["run", "table-5.1", "--runs", "0", "--out", str(tmp_path)]) == 2
    assert "--runs must be >= 1" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        cli.main(["run", "no-such-experiment"])


def test_three_level_reports_every_condition_and_the_books_orderings(tmp_path):
    figures = EXPERIMENTS["three-level"](runs=1, seed=0, scale=0.02, out_dir=tmp_path, progress=False, n_jobs=1)
    assert set(figures["results"]) == set(THREE_LEVEL_CONDITIONS)
    for condition, r in figures["results"].items():
        assert {"chase", "feed", "escape", "global", "learning_cycles", "learning_tail", "phases"} <= set(r)
        assert 0 <= r["global"]["mean"] <= 1 and r["learning_cycles"] == sum(r["phases"].values())
    assert list(figures["results"]["natural-three-phase"]["phases"])[-2:] == ["switch-SW1", "switch-SW2"]
    assert list(figures["results"]["unnatural-two-phase"]["phases"])[-1] == "switches"
    assert set(figures["ordering_as_book"]) == {"natural_two_phase_ge_three_phase", "unnatural_two_phase_ge_three_phase",
                                                "natural_two_phase_gt_unnatural_two_phase"}
    assert all(isinstance(v, bool) for v in figures["ordering_as_book"].values())
    assert (tmp_path / "three-level.png").exists() and "unnatural-two-phase" in (tmp_path / "three-level.md").read_text()


def test_three_phase_policy_trains_sw1_before_sw2():
    arch = cfe_architecture(three_level_switch(CFE_BASIC, ("chase", "feed")), n_classifiers=30, seed=1)
    policy = cfe_modular(arch, 1200, final=False, three_phase=True)
    assert [p.learning for p in policy] == [("chase", "feed", "escape"), ("SW1",), ("SW2",)]
    strengths = [{n: m.strength_.copy() for n, m in arch.modules.items()}]
    for phase in policy:  # one phase at a time, to look at the strengths in between
        cfe_session(arch, (phase,), seed=1, test_cycles=1)
        strengths.append({n: m.strength_.copy() for n, m in arch.modules.items()})
    changed = [{n for n in arch.modules if not np.array_equal(after[n], before[n])}
               for before, after in zip(strengths, strengths[1:])]
    assert changed == [{"chase", "feed", "escape"}, {"SW1"}, {"SW2"}]


def test_a_blind_module_earns_rewards_while_learning_but_not_frozen():
    """The diagnosis of the holistic switch (docs/shaping-reproduction.md): with no sensor that
    matters a module still scores well above chance (about 0.40) while learning, by repeating
    what was just rewarded, and loses it when frozen; a module that sees the light keeps it."""
    def mean_p(fields, key):
        trials = [chase_escape_trial(s, condition="basic-module", cycles=2000, test_cycles=500,
                                     world=PredatorFreeWorld, fields=fields) for s in range(4)]
        return np.mean([t["learning_tail"] if key == "learning" else t["test"]["global"] for t in trials])
    blind = ("predator_heard",)
    assert mean_p(blind, "learning") > 0.6
    assert mean_p(blind, "test") < mean_p(blind, "learning") - 0.2
    assert mean_p(tuple(CHASE_FIELDS), "test") > 0.9


def test_every_holistic_setting_changes_the_run_and_the_predator_stays_away():
    world = PredatorFreeWorld()
    world.reset(seed=5)
    assert not any(world.predator.advance() or world.predator.here for _ in range(2000))

    def run(**setting):
        r = chase_escape_trial(0, condition="holistic-switch", cycles=400, test_cycles=100, **setting)
        return r["learning_tail"], r["test"]
    base = run()
    assert run() == base
    for setting, _ in HOLISTIC_VARIANTS.values():
        setting = {k: v for k, v in setting.items() if k != "cycles_factor"}
        if setting:
            assert run(**setting) != base, setting


def test_an_unknown_condition_is_refused():
    with pytest.raises(ValueError, match="condition='holistic'"):
        chase_escape_trial(0, condition="holistic", cycles=10, test_cycles=10)


def test_upward_message_reports_holes_bits_and_the_repeat_test():
    bits_in_action = chase_escape_trial(2, condition="holistic-switch", cycles=600, test_cycles=200)
    traced = upward_message_trial(2, condition="holistic-switch", cycles=600, test_cycles=200)
    assert traced["test"] == bits_in_action["test"]  # the trace and the second test change nothing
    assert 0 <= traced["holes"] <= 1 and set(traced["bit_1"]) == {"chase", "escape"}
    assert all(0 <= p <= 1 for b in traced["bit_1"].values() for p in b.values() if p is not None)
    separate = upward_message_trial(2, condition="holistic-switch", cycles=600, test_cycles=200, upward="separate")
    assert separate["test"] != traced["test"]
    assert {c for c, _ in UPWARD_CONDITIONS.values()} == {"monolithic", "holistic-switch", "modular-switch-long",
                                                          "modular-switch-short"}
