"""``humanoid/BallServo-v1``: the paper's visual-servoing task as a Gymnasium environment.

``import humanoid`` registers it: ``gymnasium.make("humanoid/BallServo-v1")`` (and v0, without the arcs).

The same :class:`~humanoid.world.HumanoidWorld` the automata run in: an action starts one of the
atomic behaviours (walk_forward, turn_left, turn_right, stop and the two arcs) exactly as an automaton's transition
would, and the observation is the vision features. The functions below say what a world's state is
in the environment's terms; the world uses them too, to be this environment (``env_spec``), so
that a demonstration in ``humanoid/BallField-v1`` can be written as a dataset of it.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from hfa.behaviors.atomic import make_atomic
from hfa.world import Motion
from humanoid.camera import NATIVE_HEIGHT_PX, NATIVE_WIDTH_PX, Window, render
from humanoid.field import START_POSES
from humanoid.vision import MASTER, NOT_MEASURED_M, NOT_VISIBLE_X_PX, StereoVision
from humanoid.world import HumanoidWorld

ACTIONS = ("walk_forward", "turn_left", "turn_right", "stop", "walk_forward_left", "walk_forward_right")
"""Action ``i`` runs the atomic behaviour ``ACTIONS[i]`` (v0 has the first four)."""
ID = "humanoid/BallServo-v1"
TIME_LIMIT_S = 60.0

_BOUNDS = {
    "ball_x": (NOT_VISIBLE_X_PX, NATIVE_WIDTH_PX),
    "ball_size": (0.0, NATIVE_WIDTH_PX * NATIVE_HEIGHT_PX),
    "ball_distance_m": (NOT_MEASURED_M, np.inf),
}


def observation_space(world: HumanoidWorld) -> spaces.Dict:
    """Continuous features as float32 Boxes of shape (1,), categorical ones as Discrete indices into their values."""
    return spaces.Dict({f.name: spaces.Discrete(len(f.values)) if f.kind == "categorical" else spaces.Box(*_BOUNDS[f.name], shape=(1,), dtype=np.float32)
                        for f in world.features})


def observation(world: HumanoidWorld) -> dict[str, Any]:
    """The world's vision features as an observation of :func:`observation_space`."""
    values = world.observe()
    return {f.name: f.values.index(values[f.name]) if f.kind == "categorical" else np.array([values[f.name]], dtype=np.float32)
            for f in world.features}


def outcome(world: HumanoidWorld, time_limit_s: float) -> tuple[float, bool, bool]:
    """Reward, terminated, truncated after a tick: 1 on reaching the ball; ends on reaching or falling; cut at the limit."""
    reached = world.reached()
    terminated = reached or world.fallen()
    return float(reached), terminated, not terminated and world.time_s >= time_limit_s - 1e-9


def env_spec(world: HumanoidWorld) -> gym.envs.registration.EnvSpec:
    """The spec of this environment that runs as ``world`` does; ValueError names a world setting it cannot have."""
    vision = StereoVision(noise_sd=world.vision.noise_sd)
    fixed = {"tick_s": (world.tick_s, 0.1), "vision_hz": (world.vision_hz, 10.0), "ball_height_m": (world.ball_height_m, None),
             "lesions": (world.lesions, None),
             **{f"vision.{k}": (getattr(world.vision, k), getattr(vision, k)) for k in ("render_width_px", "window_px", "windowed", "stereo")}}
    for name, (value, default) in fixed.items():
        if value != default:
            raise ValueError(f"{ID} runs with {name}={default!r}; this world has {name}={value!r}")
    return dataclasses.replace(gym.spec(ID), kwargs={"noise_sd": world.vision.noise_sd, "servo_noise": world.servo_noise,
                                                    "time_limit_s": TIME_LIMIT_S})


_ACTION_OF = {Motion.FORWARD: "walk_forward", Motion.LEFT: "turn_left", Motion.RIGHT: "turn_right", Motion.STOP: "stop",
              Motion.FORWARD_LEFT: "walk_forward_left", Motion.FORWARD_RIGHT: "walk_forward_right"}


def action_of(motion: Motion) -> int:
    """The action whose behaviour commands ``motion``."""
    return ACTIONS.index(_ACTION_OF[motion])


class BallServoEnv(gym.Env):
    """Find the ball on its pillar and walk to within 15 cm of it.

    Observations are a Dict of the vision features: continuous ones as float32 Boxes of shape
    (1,), categorical ones as Discrete indices into their values (``camera``: 0 master, 1 slave,
    2 none). The reward is 1 on the tick the robot reaches the ball, else 0; the episode
    terminates on reaching the ball or falling, and is truncated after ``time_limit_s``. ``info``
    carries ground truth for evaluation (``ball_distance_m``, ``fallen``, ``time_s``), never the
    observation.

    Args:
        start: Start pose (1, 2, 3 or ``(x, y, yaw)``); None draws one of the three per episode.
            ``reset(options={"start": ...})`` overrides it for one episode.
        time_limit_s: Simulated seconds before truncation.
        noise_sd: Image noise of the cameras (0..255 intensity units).
        servo_noise: Passed to the robot.
        render_mode: None or ``"rgb_array"`` (the master camera's view, 320x240).
        arcs: Whether actions 4 and 5 (walking on arcs) exist (v1) or not (v0).

    Version History:
        v1: actions 4 and 5 walk forward on an arc to the left and right; 0-3 as in v0.
        v0: initial version (four actions).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, *, start=None, time_limit_s: float = TIME_LIMIT_S, noise_sd: float = 0.0, servo_noise: bool = False, render_mode: str | None = None,
                 arcs: bool = True):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or one of {self.metadata['render_modes']}, got {render_mode!r}")
        if not isinstance(time_limit_s, (int, float)) or not time_limit_s > 0:
            raise ValueError(f"time_limit_s must be a positive number, got {time_limit_s!r}")
        self.start = start
        self.time_limit_s = float(time_limit_s)
        self.render_mode = render_mode
        self.world = HumanoidWorld(vision=StereoVision(noise_sd=noise_sd), servo_noise=servo_noise)
        self.actions = ACTIONS if arcs else ACTIONS[:4]
        self.action_space = spaces.Discrete(len(self.actions))
        self.observation_space = observation_space(self.world)
        self._behavior = None
        self._needs_reset = True

    def _info(self) -> dict[str, Any]:
        return {"time_s": self.world.time_s, "ball_distance_m": self.world.ball_distance_m(), "fallen": self.world.fallen()}

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start an episode; the same seed gives the same episode."""
        super().reset(seed=seed)
        options = dict(options or {})
        start = options.pop("start", self.start)
        if options:
            raise ValueError(f"reset options: unknown keys {sorted(options)}; known: ['start']")
        if start is None:
            start = int(self.np_random.choice(sorted(START_POSES)))
        self.world.reset(seed=int(self.np_random.integers(2**32)), options={"start": start})
        self._behavior = None
        self._needs_reset = False
        return observation(self.world), self._info()

    def step(self, action):
        """Run ``self.actions[action]`` for one tick (0.1 s)."""
        if self._needs_reset:
            raise gym.error.ResetNeeded("call reset() before step()")
        if not self.action_space.contains(action):
            raise ValueError(f"action must be an int in [0, {len(self.actions)}), got {action!r}")
        name = self.actions[int(action)]
        if self._behavior is None or self._behavior.name != name:
            if self._behavior is not None:
                self._behavior.stop(self.world)
            self._behavior = make_atomic(name)
            self._behavior.start(self.world)
        else:
            self._behavior.pulse(self.world)
        self.world.tick()
        reward, terminated, truncated = outcome(self.world, self.time_limit_s)
        return observation(self.world), reward, terminated, truncated, self._info()

    def render(self):
        """The master camera's view as an RGB array (``render_mode="rgb_array"``)."""
        if self.render_mode != "rgb_array":
            return None
        return render(self.world.client_id, self.world.robot.camera_poses()[MASTER], Window.full(320))

    def close(self):
        """Release the physics client; safe to call twice."""
        self.world.close()
