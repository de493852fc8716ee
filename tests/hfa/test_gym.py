import gymnasium as gym
import pytest

from hfa.behaviors import ATOMIC, action, make_atomic
from hfa.errors import FeatureError, UnboundParameter
from hfa.features import boolean, continuous
from hfa.gym import GymWorld
from hfa.testing import check_world


def cart_features(obs):
    return {"angle": float(obs[2]), "leaning": {"left": bool(obs[2] < 0), "right": bool(obs[2] > 0)}}


FEATURES = (continuous("angle"), boolean("leaning", parameters=("side",)))


def cartpole(**kwargs):
    defaults = dict(features=FEATURES, feature_fn=cart_features, actions=["push_left", "push_right"], targets=("left", "right"))
    return GymWorld(gym.make("CartPole-v1"), **{**defaults, **kwargs})


def test_a_gymnasium_env_is_a_world_whose_actions_are_atomic_behaviours():
    world = cartpole(success_return=195.0)  # CartPole terminates on a fall: success needs a long balance
    assert world.behaviors == ("idle", "push_left", "push_right")
    assert ATOMIC["push_left"] is action("push_left")
    check_world(cartpole())
    world.reset(seed=3)
    push = make_atomic("push_right")
    push.start(world)
    for _ in range(200):
        push.pulse(world)
        world.tick()
    assert world.truncated or world.terminated
    truth = world.truth()
    assert truth.failure and not truth.success
    assert world.n_steps < 200 and world.time_s == pytest.approx(20.0)


def test_idle_ticks_advance_the_clock_without_stepping_the_env():
    world = cartpole()
    world.tick()
    assert world.n_steps == 0 and world.time_s == pytest.approx(0.1)


def test_bad_feature_functions_are_refused_naming_the_feature():
    with pytest.raises(FeatureError, match=r"returned features \['angle'\]; declared \['angle', 'leaning'\] \(missing \['leaning'\]"):
        cartpole(feature_fn=lambda obs: {"angle": 0.0})
    with pytest.raises(FeatureError, match=r"angle: feature 'angle': expected a number, got 'up'"):
        cartpole(feature_fn=lambda obs: {**cart_features(obs), "angle": "up"})
    with pytest.raises(FeatureError, match=r"feature 'leaning' takes \['side'\]: give a value for each of \['left', 'right'\]"):
        cartpole(feature_fn=lambda obs: {**cart_features(obs), "leaning": {"left": True}})
    with pytest.raises(FeatureError, match=r"leaning\(right\): feature 'leaning': value .yes. is not one of"):
        cartpole(feature_fn=lambda obs: {**cart_features(obs), "leaning": {"left": True, "right": "yes"}})


def test_bad_actions_and_spaces_are_refused():
    with pytest.raises(ValueError, match="names no actions: give actions="):
        cartpole(actions=None)
    with pytest.raises(ValueError, match=r"action 'jump': index 5 is not in the action space"):
        cartpole(actions={"jump": 5})
    with pytest.raises(TypeError, match="needs a Discrete action space"):
        GymWorld(gym.make("Pendulum-v1"), features=FEATURES, feature_fn=cart_features)
    with pytest.raises(ValueError, match="already registered"):
        cartpole(actions=["stop", "push_right"])  # a name of a locomotion behaviour


def test_measure_refuses_an_unknown_target_naming_the_known_ones():
    world = cartpole()
    assert world.measure("leaning", {"side": "left"}) in (True, False)
    with pytest.raises(KeyError, match=r"targets: \['left', 'right'\]"):
        world.measure("leaning", {"side": "up"})


def test_a_trainer_refuses_a_binding_to_a_target_the_world_lacks():
    from hfa.automaton import Automaton, FeatureUse
    from hfa.training import Trainer

    auto = Automaton("balance", {"l": make_atomic("push_left")}, [FeatureUse(FEATURES[1], {"side": "$side"})], parameters=("side",))
    with pytest.raises(UnboundParameter, match=r"side='up' is not a target of the world; targets: \['left', 'right'\]"):
        Trainer(auto, cartpole(), bindings={"side": "up"})
    with pytest.raises(UnboundParameter, match=r"parameters \['side'\] are not bound"):
        Trainer(auto, cartpole())
    trainer = Trainer(auto, cartpole(), bindings={"side": "left"})
    assert trainer.automaton.observe(trainer.world)["leaning(side=$side)"] in (True, False)
