"""Speed and range of the stereo vision: ``hfa bench vision``, and :func:`rtf_vision` for ``benchmarks.sim``.

``rtf_vision`` is the real-time factor of the whole simulation (physics, gait, vision at 10 Hz)
while a feature-driven servo finds and approaches the ball for 10 s from each start pose, so the
runs mix searching (pose 2: both cameras' full views, rendered only once the ball can be in
them) and tracking (poses 1 and 3: the master, small windows). The baseline replays the same motions with the vision switched off (one frame
per ten simulated seconds), so it walks the same walk.

Times are this process's CPU seconds (``time.process_time``): the cost on one core, which other
jobs on a shared machine do not inflate the way they inflate wall time.
"""

from __future__ import annotations

import math
import statistics
import time

from humanoid._pybullet import pybullet as p
from tqdm import tqdm

from hfa.world import Motion
from humanoid.camera import Window, render, stereo_head_poses
from humanoid.field import build_field
from humanoid.vision import StereoVision

EYE_M = 0.36
EPISODE_S = 10.0
STARTS = (1, 2, 3)


def _servo(features) -> Motion:
    """A fixed visual servo on the features only: turn toward the ball, walk when it is centred."""
    if not features["ball_visible"]:
        return Motion.LEFT
    if features["ball_x"] < 240:
        return Motion.LEFT
    if features["ball_x"] > 400:
        return Motion.RIGHT
    return Motion.FORWARD


class _TimedVision(StereoVision):
    """The default vision, adding up the CPU time and frames of its looks."""

    seconds = 0.0
    n_frames = 0

    def sense(self, client_id, camera_poses, **options):
        t0 = time.process_time()
        sighting = super().sense(client_id, camera_poses, **options)
        self.seconds += time.process_time() - t0
        self.n_frames += sighting.n_frames
        return sighting


def _episode(vision_hz: float, start: int, seed: int, motions: list[Motion] | None = None) -> dict:
    """One servo episode of :data:`EPISODE_S` (whatever happens in it): its real-time factor, the
    closest it came to the ball, the vision's share, and the motions commanded. With ``motions``
    it replays them instead of servoing, so a run without vision repeats the same walk."""
    from humanoid.world import HumanoidWorld

    vision = _TimedVision()
    world = HumanoidWorld(vision_hz=vision_hz, vision=vision, seed=seed)
    try:
        world.reset(seed=seed, options={"start": start})
        closest_m = world.ball_distance_m()
        vision.seconds, vision.n_frames = 0.0, 0
        commanded: list[Motion] = []
        t0 = time.process_time()
        while world.time_s < EPISODE_S - 1e-9:
            if motions is not None:
                motion = motions[len(commanded)]
            else:
                motion = Motion.STOP if world.reached() else _servo(world.observe())
            commanded.append(motion)
            world.body.locomote(motion)
            world.tick()
            closest_m = min(closest_m, world.ball_distance_m())
        cpu_s = time.process_time() - t0
        return {
            "rtf": world.time_s / cpu_s,
            "closest_m": closest_m,
            "vision_ms_per_sim_s": vision.seconds * 1000 / world.time_s,
            "frames_per_sim_s": vision.n_frames / world.time_s,
            "motions": commanded,
        }
    finally:
        world.close()


def rtf_vision(*, repeats: int, progress: bool) -> dict:
    """Real-time factor with vision at 10 Hz, and of the same walk replayed with the vision off
    (baseline: a frame per 10 s); medians of ``repeats`` episodes from each start pose, with the
    vision's own cost."""
    runs, baseline = [], []
    for k in tqdm(range(repeats * len(STARTS)), desc="rtf_vision", disable=not progress):
        start = STARTS[k % len(STARTS)]
        runs.append(_episode(10.0, start, seed=k))
        baseline.append(_episode(0.1, start, seed=k, motions=runs[-1]["motions"])["rtf"])

    def median(key):
        return statistics.median(r[key] for r in runs)

    return {
        "rtf_vision": round(median("rtf"), 1),
        "rtf_vision_baseline_no_vision": round(statistics.median(baseline), 1),
        "rtf_vision_ratio": round(median("rtf") / statistics.median(baseline), 3),
        "rtf_vision_vision_ms_per_sim_s": round(median("vision_ms_per_sim_s"), 2),
        "rtf_vision_frames_per_sim_s": round(median("frames_per_sim_s"), 1),
        "rtf_vision_closest_m": round(median("closest_m"), 3),
    }


def _ms_per_frame(client_id: int, pose, window: Window, n: int) -> float:
    t0 = time.process_time()
    for _ in range(n):
        render(client_id, pose, window)
    return (time.process_time() - t0) / n * 1000


def _detection_range_m(client_id: int, vision: StereoVision) -> float:
    """The farthest distance (0.25 m steps) at which the full view finds the ball at every bearing
    in view and every head height within 2 cm of the ball's (as the gait sways the head)."""
    reached = 0.0
    for d in [0.5 + 0.25 * i for i in range(19)]:
        for offset in (-0.7, -0.47, -0.23, 0.0, 0.23, 0.47, 0.7):
            for height_m in (EYE_M - 0.02, EYE_M, EYE_M + 0.02):
                poses = stereo_head_poses(-d * math.cos(0.4), -d * math.sin(0.4), 0.4 + offset, height_m=height_m)
                if vision.sense(client_id, poses).blob is None:
                    return reached
        reached = d
    return reached


def run(*, repeats: int, progress: bool) -> dict:
    """Figures for docs/humanoid-vision.md: ms per frame by resolution, windowed frames, range
    (``hfa bench sim`` reports :func:`rtf_vision`)."""
    client = p.connect(p.DIRECT)
    try:
        build_field(client, ball_height_m=EYE_M)
        pose = stereo_head_poses(-1.4, 0.0, 0.0, height_m=EYE_M)["left"]
        out = {}
        default = StereoVision()
        render(client, pose, Window.full(640))  # the first frame sets the renderer up
        for width in tqdm((default.render_width_px, 160, 320, 640), desc="resolutions", disable=not progress):
            n = max(3, 2000 // width)
            out[f"ms_per_frame_{width}"] = round(statistics.median(_ms_per_frame(client, pose, Window.full(width), n) for _ in range(repeats)), 3)
        side = default.window_px
        window = Window(320 - 56, 240 - 56, 320 + 56, 240 + 56, side, side)
        out["ms_per_window_frame"] = round(statistics.median(_ms_per_frame(client, pose, window, 50) for _ in range(repeats)), 3)
        out["window_to_full_ratio"] = round(out["ms_per_window_frame"] / out[f"ms_per_frame_{default.render_width_px}"], 3)
        for noise_sd in (0.0, 10.0, 20.0):
            vision = StereoVision(windowed=False, noise_sd=noise_sd, seed=0)
            out[f"detection_range_m_noise_{noise_sd:g}"] = _detection_range_m(client, vision)
    finally:
        p.disconnect(client)
    return out
