"""``hfa bench sim``: speed of the simulated KHR-3HV and what its gait achieves.

Figures (medians over ``repeats``, each repeat with its own seed; the default robot, noise off):

- ``rtf_physics``: simulated / wall seconds of the physics alone (servo motors latched, robot
  standing), the baseline for ``rtf_gait``: physics plus the robot's side (gait, link, servos, IMU)
  while walking and turning. The ``_cpu`` variants divide by this process's CPU seconds instead,
  which stay meaningful when other jobs share the cores.
- ``forward_speed_m_s``, ``lateral_drift_m_per_2m``: walking straight until 2 m are covered.
- ``turn_rate_deg_s``: the slower of turning left and turning right, steady state.
- ``motion_M_speed_m_s``, ``motion_M_turn_deg_s`` for each moving motion M (forward, left,
  right, forward_left, forward_right): speed along the path (sampled once a gait cycle, so the
  sway cancels) and turn rate (positive left), steady state; ``arc_turn_rate_deg_s`` and
  ``arc_speed_m_s``: the slower arc's.
- ``soak_falls``: falls (detected by the IMU, robot reset where it fell) in ``soak_s`` simulated
  seconds of random commands (any :class:`~hfa.world.Motion`, arcs included) held 0.5-5 s, summed
  over the repeats (one 10-minute soak each); ``soak_falls_servo_noise``: the same with servo and
  IMU noise on.
- ``rtf_vision`` and its companions come from :func:`benchmarks.sim_vision.rtf_vision`.

:func:`real_time_factors` times any number of simulated seconds with a per-step callback, for
other stacks (e.g. vision) to measure the same way.
"""

from __future__ import annotations

import math
import statistics
import time
from typing import Callable

import numpy as np
from humanoid._pybullet import pybullet as p
from tqdm import tqdm

from hfa.world import Motion
from humanoid.robot import Robot

SOAK_S = 600.0
WALK_LIMIT_S = 40.0
TURN_S = 8.0
SETTLE_S = 2.0


def robot_on_plane(seed: int | None, *, servo_noise: bool = False) -> tuple[int, Robot]:
    """A fresh headless client with a ground plane and a standing robot."""
    client = p.connect(p.DIRECT)
    p.createMultiBody(0, p.createCollisionShape(p.GEOM_PLANE, physicsClientId=client), physicsClientId=client)
    return client, Robot(client, seed=seed, servo_noise=servo_noise)


def real_time_factors(client: int, robot: Robot, sim_s: float, per_step: Callable[[int], None] | None = None,
                      *, robot_side: bool = True) -> tuple[float, float]:
    """Run ``sim_s`` simulated seconds; return simulated seconds per wall second and per CPU second.

    Each step calls ``per_step(step_index)`` (if given), then ``robot.step()`` (unless
    ``robot_side`` is False), then ``p.stepSimulation``.
    """
    n_steps = round(sim_s / robot.physics_dt)
    wall0, cpu0 = time.perf_counter(), time.process_time()
    for i in range(n_steps):
        if per_step is not None:
            per_step(i)
        if robot_side:
            robot.step()
        p.stepSimulation(physicsClientId=client)
    simulated = n_steps * robot.physics_dt
    return simulated / (time.perf_counter() - wall0), simulated / max(time.process_time() - cpu0, 1e-9)


def _advance(client: int, robot: Robot, sim_s: float, per_step=None) -> None:
    real_time_factors(client, robot, sim_s, per_step)


def _switcher(robot: Robot, seed: int) -> Callable[[int], None]:
    """A per-step callback commanding a random motion every 0.5-5 s; counts falls and resets."""
    rng = np.random.default_rng(seed)
    state = {"next_s": 0.0, "falls": 0}

    def per_step(i: int) -> None:
        t = i * robot.physics_dt
        if t >= state["next_s"]:
            robot.locomote(list(Motion)[rng.integers(len(Motion))])
            state["next_s"] = t + rng.uniform(0.5, 5.0)
        if robot.fallen():
            state["falls"] += 1
            robot.reset_pose(*robot.base_pose())

    per_step.state = state
    return per_step


def _walk(seed: int) -> tuple[float, float]:
    """Forward speed and lateral drift (scaled to 2 m) of a straight walk from a standstill."""
    client, robot = robot_on_plane(seed)
    try:
        robot.locomote(Motion.FORWARD)
        _advance(client, robot, SETTLE_S)
        x0, y0, _ = robot.base_pose()
        t = 0.0
        while t < WALK_LIMIT_S:
            _advance(client, robot, 0.5)
            t += 0.5
            x, y, _ = robot.base_pose()
            if math.hypot(x, y) >= 2.0 or robot.fallen():
                break
        # Heading at the start is +x; drift is the sideways offset from the start line.
        distance = x - x0
        return distance / t, abs(y) * 2.0 / max(math.hypot(x, y), 1e-9)
    finally:
        p.disconnect(client)


def _rates(seed: int, motion: Motion) -> tuple[float, float]:
    """Speed along the path (m/s) and turn rate (deg/s, positive left) of ``motion``, steady state."""
    client, robot = robot_on_plane(seed)
    try:
        robot.locomote(motion)
        _advance(client, robot, SETTLE_S)
        cycle_s = 2 * robot.gait.params.step_period_s
        poses = [robot.base_pose()]
        for _ in range(round(TURN_S / cycle_s)):
            _advance(client, robot, cycle_s)
            poses.append(robot.base_pose())
        path_m = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(poses, poses[1:]))
        yaws = [pose[2] for pose in poses]
        return path_m / TURN_S, math.degrees(np.unwrap(yaws)[-1] - yaws[0]) / TURN_S
    finally:
        p.disconnect(client)


def _rtfs(seed: int) -> dict:
    client, robot = robot_on_plane(seed)
    try:
        _advance(client, robot, 0.5)
        physics = real_time_factors(client, robot, 5.0, robot_side=False)
        robot.reset_pose(0, 0, 0)
        gait = real_time_factors(client, robot, 10.0, _switcher(robot, seed))
        return {"rtf_physics": physics[0], "rtf_physics_cpu": physics[1], "rtf_gait": gait[0], "rtf_gait_cpu": gait[1]}
    finally:
        p.disconnect(client)


def _soak(seed: int, servo_noise: bool) -> int:
    client, robot = robot_on_plane(seed, servo_noise=servo_noise)
    try:
        switcher = _switcher(robot, seed)
        _advance(client, robot, SOAK_S, switcher)
        return switcher.state["falls"]
    finally:
        p.disconnect(client)


def run(*, repeats: int = 5, progress: bool = True) -> dict:
    """The body figures for docs/humanoid.md, then the vision-stack real-time factor."""
    rows = []
    for k in tqdm(range(repeats), desc="sim", disable=not progress):
        speed, drift = _walk(k)
        rates = {m.value: _rates(k, m) for m in Motion if m != Motion.STOP}
        left, right = abs(rates["left"][1]), abs(rates["right"][1])
        rows.append({**_rtfs(k), **{f"motion_{m}_{key}": v for m, r in rates.items() for key, v in zip(("speed_m_s", "turn_deg_s"), r)},
                     "arc_turn_rate_deg_s": min(abs(rates["forward_left"][1]), abs(rates["forward_right"][1])),
                     "arc_speed_m_s": min(rates["forward_left"][0], rates["forward_right"][0]),
                     "forward_speed_m_s": speed, "lateral_drift_m_per_2m": drift,
                     "turn_rate_deg_s": min(left, right), "turn_left_deg_s": left, "turn_right_deg_s": right,
                     "falls": _soak(k, False), "falls_noisy": _soak(k, True)})

    def median(key: str) -> float:
        return statistics.median(r[key] for r in rows)

    out = {
        "rtf_physics": round(median("rtf_physics"), 1),
        "rtf_gait": round(median("rtf_gait"), 1),
        "rtf_gait_to_physics_ratio": round(median("rtf_gait") / median("rtf_physics"), 3),
        "rtf_physics_cpu": round(median("rtf_physics_cpu"), 1),
        "rtf_gait_cpu": round(median("rtf_gait_cpu"), 1),
        "forward_speed_m_s": round(median("forward_speed_m_s"), 4),
        "lateral_drift_m_per_2m": round(median("lateral_drift_m_per_2m"), 3),
        "turn_rate_deg_s": round(median("turn_rate_deg_s"), 1),
        "turn_left_deg_s": round(median("turn_left_deg_s"), 1),
        "turn_right_deg_s": round(median("turn_right_deg_s"), 1),
        "arc_speed_m_s": round(median("arc_speed_m_s"), 4),
        "arc_turn_rate_deg_s": round(median("arc_turn_rate_deg_s"), 1),
        **{key: round(median(key), 4 if key.endswith("m_s") else 1) for key in rows[0] if key.startswith("motion_")},
        "soak_falls": int(sum(r["falls"] for r in rows)),
        "soak_falls_servo_noise": int(sum(r["falls_noisy"] for r in rows)),
        "soak_s": SOAK_S * repeats,
        "physics_dt_s": Robot.physics_dt,
    }
    from benchmarks.sim_vision import rtf_vision

    out.update(rtf_vision(repeats=repeats, progress=progress))
    return out
