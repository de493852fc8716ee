"""The simulator's benchmark code runs (its figures are checked for sense, never for speed):
nothing else exercises it, and a change of the world's interface once broke ``hfa bench sim``."""

import pytest

from benchmarks import sim_vision


def test_the_vision_benchmark_runs_short_episodes_and_reports_its_figures(monkeypatch):
    monkeypatch.setattr(sim_vision, "EPISODE_S", 1.0)
    monkeypatch.setattr(sim_vision, "STARTS", (1,))
    figures = sim_vision.rtf_vision(repeats=1, progress=False)
    assert figures["rtf_vision"] > 0 and figures["rtf_vision_baseline_no_vision"] > 0
    assert figures["rtf_vision_ratio"] == pytest.approx(figures["rtf_vision"] / figures["rtf_vision_baseline_no_vision"], rel=0.05)
    assert 0 < figures["rtf_vision_frames_per_sim_s"] <= 10.0  # at most one frame per 10 Hz tick
    assert 0 < figures["rtf_vision_closest_m"] < 3.0
