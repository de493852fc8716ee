"""The simulator's benchmark code runs (its figures are checked for sense, never for speed):
nothing else exercises it, and a change of the world's interface once broke ``hfa bench sim``."""

import pytest

from benchmarks import sim, sim_vision


def test_the_vision_benchmark_runs_short_episodes_and_reports_its_figures(monkeypatch):
    monkeypatch.setattr(sim_vision, "EPISODE_S", 1.0)
    monkeypatch.setattr(sim_vision, "STARTS", (1,))
    figures = sim_vision.rtf_vision(repeats=1, progress=False)
    assert figures["rtf_vision"] > 0 and figures["rtf_vision_baseline_no_vision"] > 0
    assert figures["rtf_vision_ratio"] == pytest.approx(figures["rtf_vision"] / figures["rtf_vision_baseline_no_vision"], rel=0.05)
    assert 0 < figures["rtf_vision_frames_per_sim_s"] <= 10.0  # at most one frame per 10 Hz tick
    assert 0 < figures["rtf_vision_closest_m"] < 3.0


def test_the_sim_benchmark_reports_every_motion_and_the_mixed_soak(monkeypatch):
    for name, value in (("SOAK_S", 10.0), ("WALK_LIMIT_S", 1.0), ("TURN_S", 2.0), ("SETTLE_S", 1.0)):
        monkeypatch.setattr(sim, name, value)
    monkeypatch.setattr(sim_vision, "EPISODE_S", 1.0)
    monkeypatch.setattr(sim_vision, "STARTS", (1,))
    figures = sim.run(repeats=1, progress=False)
    assert figures["soak_falls"] == 0 and figures["soak_s"] == 10.0
    assert figures["motion_forward_speed_m_s"] > 0.05 and abs(figures["motion_forward_turn_deg_s"]) < 5
    assert figures["motion_left_turn_deg_s"] > 15 and figures["motion_right_turn_deg_s"] < -15
    assert figures["motion_left_speed_m_s"] < figures["motion_forward_speed_m_s"] / 2  # on the spot, but for the sway
    for arc, sign in (("forward_left", 1), ("forward_right", -1)):
        assert figures[f"motion_{arc}_speed_m_s"] > 0.05 and sign * figures[f"motion_{arc}_turn_deg_s"] > 5
    assert figures["arc_turn_rate_deg_s"] == min(figures["motion_forward_left_turn_deg_s"], -figures["motion_forward_right_turn_deg_s"])
    assert figures["turn_left_deg_s"] == figures["motion_left_turn_deg_s"]
