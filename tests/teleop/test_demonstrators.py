"""Scripted demonstrators: the expert's delay, the novice's seeded mistakes (the stop rule is the
world's own: tests/humanoid/test_teachers.py)."""

from teleop.demonstrators import ExpertDemonstrator, NoviceDemonstrator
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


def test_a_patient_expert_waits_to_see_its_last_press_take_effect(session):
    session.direct("forwardL")
    session.world.yaw -= 1.2  # the ball leaves the view to the left
    session.step(10)
    session.direct("forwardR")  # a press the ball's loss does not explain (a wrong button)
    session.step(2)
    hasty, patient = ExpertDemonstrator(reaction_s=0.5), ExpertDemonstrator(reaction_s=0.5, patient=True)
    assert hasty.act(session) == "right"  # answers a view from before that press
    assert patient.act(session) is None
    assert ExpertDemonstrator(reaction_s=0.5, patient={"stop"}).act(session) == "right"  # patient about stopping only
    session.step(4)  # 0.5 s (5 ticks) after the press it sees the world since then
    assert patient.act(session) == "right"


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


def test_a_simulated_novice_follows_its_profile(library):
    import pytest

    from conftest import TOY
    from teleop.demonstrators import SimulatedNovice, SkillProfile
    from teleop.recording import BALL_SERVO_FEATURES, BALL_SERVO_STATES
    from teleop.session import Session
    from teleop.worlds import make_world

    def fresh():
        return Session(make_world(TOY), name="n", states=BALL_SERVO_STATES, features=BALL_SERVO_FEATURES, library=library, seed=1, start=1)

    expert = _examples(fresh(), ExpertDemonstrator(reaction_s=0.6))
    assert _examples(fresh(), SimulatedNovice(SkillProfile("exact", reaction_median_s=0.6))) == expert
    shaky = SkillProfile("shaky", reaction_median_s=0.6, reaction_sigma=0.5, late_rate=0.2, wrong_rate=0.2)
    a = _examples(fresh(), SimulatedNovice(shaky, seed=3))
    assert a == _examples(fresh(), SimulatedNovice(shaky, seed=3)) and a != _examples(fresh(), SimulatedNovice(shaky, seed=4))
    # An overshooting turn goes on until the ball is past the centre by overshoot_px, then walks.
    over = SimulatedNovice(SkillProfile("over", overshoot_px=80.0))
    assert over.choose("left", {"ball_visible": True, "ball_x": 320.0 + 50}) == "left"
    assert over.choose("left", {"ball_visible": True, "ball_x": 320.0 + 90}) == "forwardR"
    assert over.choose("right", {"ball_visible": True, "ball_x": 320.0 - 90}) == "forwardL"
    assert SimulatedNovice(SkillProfile("plain")).choose("left", {"ball_visible": True, "ball_x": 320.0 + 50}) == "forwardR"
    for bad, match in ((dict(late_rate=1.5), "late_rate must be a probability"), (dict(late_rate=0.6, wrong_rate=0.6), "at most 1"),
                       (dict(overshoot_px=-1.0), "overshoot_px"), (dict(reaction_median_s=9.0), "reaction_s")):
        with pytest.raises(ValueError, match=match):
            SkillProfile("bad", **bad)
    with pytest.raises(TypeError, match="SkillProfile"):
        SimulatedNovice({"name": "dict"})


def _stop_presses(library, person, ticks=20):
    """What ``person`` presses, deciding by the toy's stop rule over their own servo, on each tick near the ball (no press is made)."""
    from conftest import TOY
    from hfa import registry
    from teleop.recording import BALL_SERVO_FEATURES, BALL_SERVO_STATES
    from teleop.session import Session
    from teleop.worlds import make_world

    teacher = person.deciding_by(registry.demonstrator("hfa/Toy-v0", "stop_when_big", servo=person), patient={"stop"})
    s = Session(make_world(TOY), name="flat", states={**BALL_SERVO_STATES, "stop": "stop"}, features=(*BALL_SERVO_FEATURES, "ball_size"),
                library=library, seed=1, start=(-0.2, 0.0, 0.0), world_spec=TOY)  # 20 cm from the ball, facing it
    try:
        presses = []
        for _ in range(ticks):
            s.step()
            presses.append(teacher.act(s))
        s.direct("forwardL")
        s.step()
        presses.append(teacher.act(s))  # patient: the view 0.3 s old is from before that press
        return presses
    finally:
        s.close()


def test_a_person_teaching_the_stop_rule_keeps_their_late_presses(library):
    from teleop.demonstrators import SimulatedNovice, SkillProfile

    late = SkillProfile("late", reaction_median_s=0.3, late_rate=0.5)
    presses = _stop_presses(library, SimulatedNovice(late, seed=3))
    assert presses == _stop_presses(library, SimulatedNovice(late, seed=3)) != _stop_presses(library, SimulatedNovice(late, seed=4))
    # The first two ticks' views are from before the session began (patient: no press); then a stop is due every tick.
    exact = _stop_presses(library, SimulatedNovice(SkillProfile("exact", reaction_median_s=0.3)))
    assert exact[:2] == [None, None] and set(exact[2:-1]) == {"stop"} and exact[-1] is None
    assert set(presses[2:-1]) == {"stop", None} and presses[-1] is None  # some of them late


def test_only_a_simulated_person_can_teach_the_stop_rule_as_the_person(library):
    import pytest

    from conftest import TOY
    from teleop import recording
    from teleop.worlds import check_spec, make_world

    spec = check_spec(TOY)
    for make in (recording.approach_and_stop, recording.monolithic_approach_and_stop):
        with pytest.raises(TypeError, match="teacher 'person' needs a SimulatedNovice demonstrator, got ExpertDemonstrator"):
            make(make_world(spec), spec, library, demonstrator=ExpertDemonstrator(), teacher="person")
        with pytest.raises(ValueError, match=r"teacher must be one of \['faultless', 'person'\], got 'me'"):
            make(make_world(spec), spec, library, demonstrator=ExpertDemonstrator(), teacher="me")
