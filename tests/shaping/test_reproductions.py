"""Smoke runs of every reproduction with tiny run counts: files written, figures shaped, deterministic."""

import json

import pytest

from shaping import cli
from shaping.reproductions import EXPERIMENTS

SCALES = {"table-4.2": 0.05, "ics": 0.02, "table-4.5": 0.02, "cfe": 0.01, "table-5.1": 0.02, "head-to-head": 0.1}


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
