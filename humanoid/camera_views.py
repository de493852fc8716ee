"""``hfa camera-views``: a PNG of what the robot's two cameras see from a start pose.

Each view is rendered at 320x240 and run through the same blob detector as the head, whose
bounding box is drawn; the title gives what the head reports to the learner. The simulator is
imported only when the command runs, so ``hfa`` itself starts without it.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from hfa.files import save_figure

VIEW_WIDTH_PX = 320


def write_views(world, out_path: str | os.PathLike, *, caption: str = "") -> Path:
    """Write the PNG of ``world``'s two camera views (atomically) and return its path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    from humanoid.blobs import largest_orange_blob
    from humanoid.camera import Window, render
    from humanoid.vision import MASTER, SLAVE

    poses = world.robot.camera_poses()
    window = Window.full(VIEW_WIDTH_PX)
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    for ax, name in zip(axes, (MASTER, SLAVE)):
        rgb = render(world.client_id, poses[name], window)
        ax.imshow(rgb, extent=(0, 640, 480, 0))
        blob = largest_orange_blob(rgb)
        label = "no ball"
        if blob is not None:
            k = 1.0 / window.scale
            u0, v0, u1, v1 = blob.col0 * k, blob.row0 * k, blob.col1 * k, blob.row1 * k
            ax.add_patch(Rectangle((u0, v0), u1 - u0, v1 - v0, fill=False, edgecolor="magenta", linewidth=1.5))
            label = f"ball x={(u0 + u1) / 2:.0f} px, box {(u1 - u0) * (v1 - v0):.0f} px"
        role = "master" if name == MASTER else "slave"
        ax.set_title(f"{name} ({role}): {label}", fontsize=10)
        ax.set_xlim(0, 640)
        ax.set_ylim(480, 0)
    features = world.observe()
    fig.suptitle(caption + "features: " + ", ".join(f"{k}={v:.0f}" if isinstance(v, float) else f"{k}={v}" for k, v in features.items()), fontsize=10)
    fig.tight_layout()
    return save_figure(fig, out_path)


def _run(args: argparse.Namespace) -> int:
    from humanoid.field import start_pose
    from humanoid.world import HumanoidWorld

    try:
        start = start_pose(args.pose)
    except ValueError as exc:
        print(f"hfa camera-views: --pose: {exc}", file=sys.stderr)
        return 2
    world = HumanoidWorld(seed=0)
    try:
        world.reset(seed=0, options={"start": start})
        out = write_views(world, args.out, caption=f"start {args.pose}: ")
    finally:
        world.close()
    print(out)
    return 0


def add_parser(subparsers) -> None:
    """Add ``camera-views`` to the ``hfa`` command."""
    parser = subparsers.add_parser("camera-views", help="write a PNG of both camera views with the detected ball")
    parser.add_argument("--pose", default="1", help='start pose 1, 2 or 3, or "x,y,yaw" (metres, radians); default 1')
    parser.add_argument("--out", default="camera-views.png", help="PNG to write (default camera-views.png)")
    parser.set_defaults(func=_run)
