"""Short versions of ``hfa study novices`` and ``hfa study hierarchy`` on the humanoid (slow: ``-m humanoid``)."""

import json

import pytest

pytestmark = pytest.mark.humanoid


def test_a_short_novices_study(tmp_path, capsys):
    from hfa.cli import main

    out = tmp_path / "novices"
    assert main(["study", "novices", "--demonstrators", "2", "--minutes", "0.75", "--starts", "3", "--trials", "1",
                 "--time-limit", "40", "--compensate", "--jobs", "1", "--out", str(out), "--json"]) == 0
    figures = json.loads(capsys.readouterr().out)
    people = figures["demonstrators"]
    assert figures["n_demonstrators"] == 2 and [p["profile"]["name"] for p in people] == ["steady", "slow"]
    assert figures["k_succeeded"] == sum(p["success"] for p in people)
    assert figures["oracle"]["privileged"] is True and figures["world"]["params"]["pixel_noise_sd"] == 12.0
    for p in people:
        assert p["n_examples"] >= 2 and p["n_directives"] >= 1 and 0 < p["minutes"] <= 0.75
        assert 0.5 * p["profile"]["reaction_median_s"] < p["compensated_reaction_s"] < 2 * p["profile"]["reaction_median_s"]
        assert set(p["methods"]) == {"hfa", "stateless_tree", "mlp"}
        assert p["success"] == (p["methods"]["hfa"]["success_rate"] >= 0.95)
        for m in p["methods"].values():
            assert m["per_start"]["3"]["n_trials"] == 1 and "trials" not in m
            ratio = m["median_time_ratio_to_oracle"]
            assert (ratio is None) == (m["per_start"]["3"]["n_success"] == 0)
    saved = json.loads((out / "novices.json").read_text())
    assert len(saved["demonstrators"][0]["methods"]["hfa"]["trials"]) == 1
    for name in ("fig5.png", "methods.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_novices_teaching_arcs_are_timed_against_the_arc_oracle(tmp_path, capsys):
    from hfa.cli import main

    assert main(["study", "novices", "--demonstrators", "1", "--minutes", "0.5", "--starts", "1", "--trials", "1",
                 "--time-limit", "40", "--arcs", "--oracle-controller", "humanoid.oracle:ArcServoOracle", "--no-cloning",
                 "--jobs", "1", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out)
    assert figures["arcs"] is True and figures["oracle"]["controller"] == "humanoid.oracle.ArcServoOracle"
    assert set(figures["demonstrators"][0]["methods"]) == {"hfa"}
    from teleop.studies import novices

    person = novices.demonstrators(1)[0]
    taught = novices.teach(person, world=figures["world"], budget_s=12.0, seed=person.seed, arcs=True, library=tmp_path / "lib.json")
    states = taught["automaton"].states
    assert (states["forwardL"].behavior.name, states["forwardR"].behavior.name) == ("walk_forward_left", "walk_forward_right")


def test_a_short_hierarchy_study(tmp_path, capsys):
    from hfa.cli import main

    out = tmp_path / "hierarchy"
    assert main(["study", "hierarchy", "--demonstrators", "1", "--starts", "1", "--trials", "1", "--time-limit", "40",
                 "--jobs", "1", "--out", str(out)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("0 steady: hierarchy ") and "monolithic" in lines[0] and lines[1].startswith("total: hierarchy ")
    assert lines[2].startswith("stop rule taught by: faultless; ")
    figures = json.loads((out / "hierarchy.json").read_text())
    person = figures["demonstrators"][0]
    assert [p["name"] for p in person["hierarchy"]["phases"]] == ["approach", "approach_and_stop"]
    assert person["hierarchy"]["n_examples"] == sum(p["n_examples"] for p in person["hierarchy"]["phases"])
    for recipe in ("hierarchy", "monolithic"):  # the plans end in tests, and the first episode is directed
        assert all(0 <= p["n_corrections"] < p["n_directives"] for p in person[recipe]["phases"])
    assert figures["totals"]["top_level_examples"] == person["hierarchy"]["phases"][1]["n_examples"]
    assert figures["teacher"] == "faultless" and figures["compensate"] is False and person["hierarchy"]["compensated_reaction_s"] == person["monolithic"]["compensated_reaction_s"] == 0
    assert figures["totals"]["example_ratio"] == round(person["hierarchy"]["n_examples"] / person["monolithic"]["n_examples"], 3)
    assert len(person["monolithic"]["trials"]) == 1 and (out / "examples.png").read_bytes()[:4] == b"\x89PNG"


def test_a_short_hierarchy_study_taught_by_the_person_alone(capsys):
    from hfa.cli import main

    assert main(["study", "hierarchy", "--demonstrators", "1", "--starts", "1", "--trials", "1", "--time-limit", "40",
                 "--teacher", "person", "--jobs", "1", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out)
    person = figures["demonstrators"][0]
    assert figures["teacher"] == "person" and figures["totals"]["example_ratio"] == round(
        person["hierarchy"]["n_examples"] / person["monolithic"]["n_examples"], 3)
    for recipe in ("hierarchy", "monolithic"):
        assert all(0 <= p["n_corrections"] < p["n_directives"] for p in person[recipe]["phases"])


def test_bad_study_input_is_one_line(capsys):
    from hfa.cli import main

    assert main(["study", "novices", "--demonstrators", "0"]) == 1
    assert "--demonstrators must be a positive integer, got 0" in capsys.readouterr().err
    assert main(["study", "novices", "--minutes", "-1"]) == 1
    assert "--minutes must be in (0, 60], got -1.0" in capsys.readouterr().err
    assert main(["study", "novices", "--learner", "ccp_alpha=2"]) == 1
    assert "--learner: tree parameter ccp_alpha=2 is out of range" in capsys.readouterr().err
    assert main(["study", "novices", "--learner", "ccp_alpha=auto"]) == 1
    assert "--learner ccp_alpha: 'auto' is not a JSON value" in capsys.readouterr().err
    assert main(["study", "novices", "--oracle-controller", "nosuch.mod:Thing"]) == 1
    assert "cannot load 'nosuch.mod:Thing': No module named 'nosuch'" in capsys.readouterr().err
    assert main(["study", "hierarchy", "--starts", "7"]) == 1
    assert "pose number must be one of [1, 2, 3], got 7" in capsys.readouterr().err
