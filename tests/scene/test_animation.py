"""The push animation: same physics as the push it shows, reproducible GIF bytes."""

from __future__ import annotations

import dataclasses

import numpy as np
from PIL import Image

from pushpath.config import load_config
from pushpath.scene.animation import record_path, side_by_side, write_gif

PATH = [(0.0, 0.0), (30.0, 10.0), (30.0, 10.0)]


def _small():
    return dataclasses.replace(
        load_config([]).animation, width_px=64, height_px=48, frames=5, hold_frames=2
    )


def test_recording_does_not_change_the_push(make_scene):
    scene = make_scene()
    plain = scene.push_path(PATH, 2.0)
    clip = record_path(scene, PATH, 2.0, _small(), "path")
    assert clip.yaw_deg == float(plain.true_rotvec_deg[2])  # bit for bit
    assert len(clip.frames) == 5
    assert all(f.shape == (48, 64, 3) and f.dtype == np.uint8 for f in clip.frames)
    assert not np.array_equal(clip.frames[0], clip.frames[-1])  # the fingers moved
    assert scene.push_path(PATH, 2.0).true_rotvec_deg[2] == clip.yaw_deg  # step restored


def test_gif_is_side_by_side_and_byte_reproducible(make_scene, tmp_path):
    cfg = _small()
    clips = [record_path(make_scene(), PATH, 2.0, cfg, name) for name in ("a", "b")]
    frames = side_by_side(clips, cfg)
    assert len(frames) == 5 and frames[0].shape == (48, 128, 3)
    first = write_gif(frames, tmp_path / "one.gif", cfg).read_bytes()
    second = write_gif(frames, tmp_path / "two.gif", cfg).read_bytes()
    assert first == second
    with Image.open(tmp_path / "one.gif") as gif:
        assert gif.n_frames == 5 and gif.size == (128, 48)
        gif.seek(4)
        assert gif.info["duration"] == cfg.frame_ms * (1 + cfg.hold_frames)
