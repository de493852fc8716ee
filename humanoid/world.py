"""The simulated experiment as an :class:`hfa.world.World`: the robot on the field, seeing by vision.

The world owns a headless pybullet client, the field and the robot. A tick runs several physics
steps (the robot's side, then ``p.stepSimulation``); the stereo head looks at 10 Hz of simulated
time, and :meth:`HumanoidWorld.observe` returns its latest report. Nothing from ground truth
reaches the features: the pose and the success test are for evaluation only. The world is also
the Gymnasium environment ``humanoid/BallServo-v0`` (:mod:`humanoid.env`) when its settings are that
environment's, so a demonstration in it can be written as a dataset of that environment.
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np
from humanoid._pybullet import pybullet as p

from hfa.features import Feature
from hfa.world import ARCS, LOCOMOTION, EnvStep, Focus, GroundTruth, GymEnvironment, Motion, Shape, Truth, Views, World
from humanoid.field import BALL_RADIUS_M, START_POSES, Field, build_field, start_pose
from humanoid.robot import Robot
from humanoid.vision import Sighting, StereoVision
from humanoid.views import camera_captions, camera_frames, scene_shapes, visual_parts


class HumanoidWorld(World, GroundTruth, GymEnvironment, Views):
    """The KHR-3HV on the paper's field.

    Args:
        tick_s: Simulated seconds per tick (a whole number of physics steps).
        vision_hz: Vision frames per simulated second (the period is rounded to whole physics steps).
        vision: The stereo detector (default: :class:`StereoVision` with its defaults).
        servo_noise: Passed to the robot.
        lesions: Passed to the robot.
        ball_height_m: Height of the ball's centre; None puts it at the robot's camera height.
        seed: Seed used when :meth:`reset` gets none.

    Attributes:
        robot: The :class:`~humanoid.robot.Robot` (also ``body``), rebuilt by every reset.
        field: The :class:`~humanoid.field.Field`, rebuilt by every reset.
        sighting: The head's latest :class:`~humanoid.vision.Sighting`.
        client_id: The pybullet client (None once closed).
    """

    def __init__(self, *, tick_s: float = 0.1, vision_hz: float = 10.0, vision: StereoVision | None = None, servo_noise: bool = False, lesions=None, ball_height_m: float | None = None, seed=None):
        if not isinstance(tick_s, (int, float)) or not 0 < tick_s <= 1.0:
            raise ValueError(f"tick_s must be a number in (0, 1] seconds, got {tick_s!r}")
        if not isinstance(vision_hz, (int, float)) or not 0 < vision_hz <= 100:
            raise ValueError(f"vision_hz must be a number in (0, 100], got {vision_hz!r}")
        self.tick_s = float(tick_s)
        self.vision_hz = float(vision_hz)
        self.vision = StereoVision() if vision is None else vision
        self.servo_noise = servo_noise
        self.lesions = lesions
        self.ball_height_m = ball_height_m
        self.seed = seed
        self.client_id: int | None = p.connect(p.DIRECT)
        try:
            self.reset()
        except BaseException:
            self.close()
            raise

    @property
    def features(self) -> tuple[Feature, ...]:
        """The vision features (see :mod:`humanoid.vision`)."""
        return self.vision.features

    @property
    def behaviors(self) -> tuple[str, ...]:
        """The stock locomotion and the arcs (the gait walks while turning)."""
        return LOCOMOTION + ARCS

    @property
    def time_s(self) -> float:
        """Simulated time since the last reset."""
        return self._n_steps * self.robot.physics_dt

    @property
    def starts(self) -> dict[str, Any]:
        return {str(k): list(v) for k, v in START_POSES.items()}

    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None) -> None:
        """Rebuild the simulation with the robot at ``options["start"]`` (1, 2, 3 or ``(x, y, yaw)``; default 1).

        The physics is rebuilt from scratch, so the same seed and start give the same run.
        """
        client = self._client()
        options = dict(options or {})
        unknown = set(options) - {"start"}
        if unknown:
            raise ValueError(f"reset options: unknown keys {sorted(unknown)}; known: ['start']")
        x, y, yaw = start_pose(options.get("start", 1))
        robot_seed, vision_seed = np.random.SeedSequence(self.seed if seed is None else seed).generate_state(2)
        p.resetSimulation(physicsClientId=client)
        self.robot = Robot(client, seed=int(robot_seed), servo_noise=self.servo_noise, lesions=self.lesions)
        self.robot.reset_pose(x, y, yaw)
        height = self.robot.camera_poses()["left"][0][2] if self.ball_height_m is None else self.ball_height_m
        self.field: Field = build_field(client, ball_height_m=height)
        self.body = self.robot
        self._steps_per_tick = max(1, round(self.tick_s / self.robot.physics_dt))
        if abs(self._steps_per_tick * self.robot.physics_dt - self.tick_s) > 1e-9:
            raise ValueError(f"tick_s must be a whole number of physics steps of {self.robot.physics_dt} s, got {self.tick_s}")
        self._steps_per_frame = max(1, round(1.0 / (self.vision_hz * self.robot.physics_dt)))
        self._n_steps = 0
        self._ticked_motion: Motion | None = None
        self._parts = None  # the bodies' visual shapes, read once per build of the simulation
        self.vision.reset(seed=int(vision_seed))
        self._look()

    def observe(self) -> dict[str, Any]:
        """The vision features of the latest frame."""
        return self.sighting.features(stereo=self.vision.stereo)

    def tick(self) -> None:
        """Advance one tick: physics steps with the robot's control, and vision at its rate."""
        client = self._client()
        self._ticked_motion = self.robot.gait.motion
        for _ in range(self._steps_per_tick):
            self.robot.step()
            p.stepSimulation(physicsClientId=client)
            self._n_steps += 1
            if self._n_steps % self._steps_per_frame == 0:
                self._look()

    def _look(self) -> None:
        with self.field.ground_unrendered():
            self.sighting: Sighting = self.vision.sense(self.client_id, self.robot.camera_poses(),
                                                        orange_sphere=(self.field.ball_position_m, BALL_RADIUS_M))

    def ball_distance_m(self) -> float:
        """Ground truth: horizontal distance from the robot's torso to the ball (evaluation only)."""
        x, y, _ = self.robot.base_pose()
        return self.field.ball_distance_m(x, y)

    def reached(self) -> bool:
        """Ground truth: the success test, within 15 cm of the ball (evaluation only)."""
        x, y, _ = self.robot.base_pose()
        return self.field.reached(x, y)

    def fallen(self) -> bool:
        """True iff the robot has fallen over."""
        return self.robot.fallen()

    def truth(self) -> Truth:
        """Reached, fallen, the distance to the ball and the torso's pose (judging only)."""
        return Truth(success=self.reached(), failure=self.fallen(), progress=self.ball_distance_m(), pose=self.robot.base_pose())

    def env_spec(self) -> Any:
        """``humanoid/BallServo-v0`` with this world's noise; ValueError if a setting is not that environment's."""
        from humanoid import env

        return env.env_spec(self)

    @property
    def observation_space(self) -> Any:
        from humanoid import env

        return env.observation_space(self)

    def env_observation(self) -> dict[str, Any]:
        from humanoid import env

        return env.observation(self)

    def last_step(self) -> EnvStep:
        """The action of the gait's command during the last tick (the start state's idle stands: ``stop``), and its outcome."""
        from humanoid import env

        if self._ticked_motion is None:
            return EnvStep(None, 0.0, False, False)
        return EnvStep(env.action_of(self._ticked_motion), *env.outcome(self, env.TIME_LIMIT_S))

    def frames(self) -> dict[str, np.ndarray]:
        """The left and right camera images (160x120), the ball boxed on the camera that reported it."""
        return camera_frames(self._client(), self.robot.camera_poses(), self.sighting)

    def captions(self) -> dict[str, str]:
        """Under each camera image: the ball boxed (and where) or no ball, from the same report as the box."""
        return camera_captions(self.sighting)

    def scene(self) -> tuple[Shape, ...]:
        """Every box, sphere and cylinder of the field and the robot, posed as simulated."""
        if self._parts is None:
            f = self.field
            self._parts = visual_parts(self._client(), {f.ground_id: "ground", f.pillar_id: "pillar", f.ball_id: "ball"})
        return scene_shapes(self._client(), self._parts)

    def focus(self) -> Focus:
        """The robot's torso, looked at from 1.2 m behind."""
        x, y, yaw = self.robot.base_pose()
        return Focus(float(x), float(y), float(yaw), distance=1.2)

    def close(self) -> None:
        """Disconnect the physics client; safe to call twice."""
        if self.client_id is not None:
            p.disconnect(physicsClientId=self.client_id)
            self.client_id = None

    def _client(self) -> int:
        if self.client_id is None:
            raise RuntimeError("HumanoidWorld is closed")
        return self.client_id


def ball_field(*, pixel_noise_sd: float = 0.0, **params: Any) -> HumanoidWorld:
    """The world of id ``humanoid/BallField-v1``: :class:`HumanoidWorld` with the camera's pixel noise as a plain number."""
    return HumanoidWorld(**params, vision=StereoVision(noise_sd=pixel_noise_sd))
