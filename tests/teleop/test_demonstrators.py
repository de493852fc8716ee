"""Scripted demonstrators: the expert's delay, the novice's seeded mistakes, the stop rule."""

from teleop.demonstrators import ExpertDemonstrator, NoviceDemonstrator, StopWhenBigDemonstrator, ball_size_at
from teleop.script import Episode, run


def test_the_expert_reacts_to_what_it_saw_a_reaction_time_ago(session):
    session.direct("forwardL")
    session.world.yaw -= 1.2  # the ball leaves the view to the left at once
    session.step()
    assert not session.observation()["ball_visible"]
    slow = ExpertDemonstrator(reaction_s=0.5)
    assert slow.act(session) is None  # 0.5 s ago it still saw the ball on the left
    session.step(5)
    assert slow.act(session) == "left"  # lost while in forwardL: turn left, the paper's protocol
    assert ExpertDemonstrator(reaction_s=0.0).act(session) == "left"


def _examples(session, demonstrator):
    run(session, demonstrator, [Episode(seed=1, start=1, time_limit_s=30.0)], save=False)
    return session.automaton.examples.to_list()


def test_the_novice_is_seeded_and_errs_as_told(library):
    from conftest import TOY
    from teleop.recording import BALL_SERVO_FEATURES, BALL_SERVO_STATES
    from teleop.session import Session
    from teleop.worlds import make_world

    def fresh():
        return Session(make_world(TOY), name="n", states=BALL_SERVO_STATES, features=BALL_SERVO_FEATURES, library=library, seed=1, start=1)

    expert = _examples(fresh(), ExpertDemonstrator(reaction_s=0.6))
    assert _examples(fresh(), NoviceDemonstrator(reaction_s=0.6, error_rate=0.0)) == expert
    a = _examples(fresh(), NoviceDemonstrator(reaction_s=0.6, error_rate=0.5, seed=3))
    assert a == _examples(fresh(), NoviceDemonstrator(reaction_s=0.6, error_rate=0.5, seed=3))
    assert a != _examples(fresh(), NoviceDemonstrator(reaction_s=0.6, error_rate=0.5, seed=4))
    wrong = _examples(fresh(), NoviceDemonstrator(reaction_s=0.6, error_rate=0.5, wrong_share=1.0, seed=3))
    assert len(wrong) > len(expert)  # wrong buttons are pressed and then put right


def test_stop_when_big_uses_the_ball_size_with_hysteresis():
    d = StopWhenBigDemonstrator(stop_size_px=ball_size_at(0.27))
    near, far = ball_size_at(0.25), ball_size_at(0.5)
    assert d.choose("approach", {"ball_size": near, "ball_visible": True}) == "stop"
    assert d.choose("approach", {"ball_size": far, "ball_visible": True}) == "approach"
    assert d.choose("stop", {"ball_size": ball_size_at(0.29), "ball_visible": True}) == "stop"
    assert d.choose("stop", {"ball_size": 0.0, "ball_visible": False}) == "approach"
    assert ball_size_at(0.5) * 4 == ball_size_at(0.25)
