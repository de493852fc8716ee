import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import humanoid  # noqa: F401  (registers humanoid/BallServo-v1 and v0)
from humanoid.env import ACTIONS, BallServoEnv


@pytest.fixture(scope="module")
def env():
    e = gym.make("humanoid/BallServo-v1", time_limit_s=1.0)
    yield e
    e.close()


def test_the_registered_env_passes_the_gymnasium_checker(env):
    check_env(env.unwrapped, skip_render_check=True)


def test_v1_adds_the_arcs_as_actions_4_and_5_and_v0_keeps_its_four():
    assert ACTIONS[4:] == ("walk_forward_left", "walk_forward_right")
    for version, n in (("v0", 4), ("v1", 6)):
        e = gym.make(f"humanoid/BallServo-{version}")
        try:
            assert e.action_space.n == n and e.unwrapped.actions == ACTIONS[:n]
        finally:
            e.close()


def test_an_episode_is_truncated_at_the_time_limit_and_is_reproducible(env):
    def rollout(seed):
        obs, info = env.reset(seed=seed, options={"start": 1})
        trace = []
        for t in range(20):
            obs, reward, terminated, truncated, info = env.step(ACTIONS.index("turn_left"))
            trace.append((float(obs["ball_x"][0]), int(obs["camera"]), reward))
            if terminated or truncated:
                break
        return trace, truncated, info

    trace, truncated, info = rollout(3)
    assert truncated and len(trace) == 10 and info["time_s"] == pytest.approx(1.0)
    assert all(r == 0.0 for *_, r in trace)
    assert rollout(3)[0] == trace


def test_reaching_the_ball_ends_the_episode_with_reward_one(env):
    env.reset(seed=0, options={"start": (-0.13, 0.0, 0.0)})
    obs, reward, terminated, truncated, info = env.step(ACTIONS.index("stop"))
    assert terminated and not truncated and reward == 1.0 and info["ball_distance_m"] < 0.15


def test_step_before_reset_and_bad_actions_are_refused():
    e = BallServoEnv(render_mode="rgb_array")
    try:
        with pytest.raises(gym.error.ResetNeeded):
            e.step(0)
        e.reset(seed=0)
        with pytest.raises(ValueError, match="action"):
            e.step(7)
        frame = e.render()
        assert frame.shape == (240, 320, 3) and frame.dtype == np.uint8
    finally:
        e.close()
        e.close()
