"""The humanoid's views for people: camera images with the detector's box, captions that agree, the scene as shapes."""

from __future__ import annotations

import numpy as np

from hfa.world import Shape, Views
from humanoid.views import draw_box
from humanoid.world import HumanoidWorld


def test_draw_box_scales_native_pixels_and_stays_inside_the_image():
    image = np.zeros((120, 160, 3), np.uint8)
    out = draw_box(image, (40, 40, 120, 100), scale=0.25)  # native 640x480 -> 160x120
    assert (out[10, 10:30] == (255, 0, 255)).all() and (out[24, 10:30] == (255, 0, 255)).all()
    assert (out[15, 15] == 0).all() and (image == 0).all()
    clipped = draw_box(image, (600, 400, 700, 500), scale=0.25)
    assert clipped.shape == image.shape and clipped.any()



def test_each_caption_says_ball_boxed_exactly_when_its_image_has_the_box_and_the_scene_moves_with_the_robot():
    world = HumanoidWorld(seed=0)
    try:
        assert isinstance(world, Views)
        frames, captions = world.frames(), world.captions()
        assert set(frames) == set(captions) == {"left", "right"}
        for name, image in frames.items():
            magenta = int(((image[..., 0] > 180) & (image[..., 1] < 80) & (image[..., 2] > 180)).sum())
            assert (magenta > 4) == ("ball boxed" in captions[name]), (name, captions[name], magenta)
        assert "ball boxed" in captions["left"]  # start 1: the ball is 20 degrees left, seen by the master camera
        before = {s.name: s for s in world.scene()}
        assert all(isinstance(s, Shape) for s in before.values()) and {"ground", "pillar", "ball"} <= set(before)
        world.body.locomote("forward")
        for _ in range(10):
            world.tick()
        after = {s.name: s for s in world.scene()}
        assert after["ball"].position == before["ball"].position
        assert after["khr3hv/l_foot"].position != before["khr3hv/l_foot"].position
        assert world.focus().distance > 0 and abs(world.focus().x - world.truth().pose[0]) < 1e-9
    finally:
        world.close()
