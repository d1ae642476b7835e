"""Model evolution's measurements on one scene: push rows, peaks and slips, traces, tag errors."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from pushpath.config import ConfigError, load_config
from pushpath.scene import PushScene
from pushpath.scene import evolution as ev
from pushpath.study import HAPTIC

PUSHES = [(30.0, 0.0, 4.0), (-30.0, 15.0, 8.0), (0.0, 0.0, 10.0)]


@pytest.fixture(scope="module")
def hybrid_table():
    cfg = load_config(["scene/support=hybrid"])
    return ev.run_push_set(cfg.scene, cfg.sensors, PUSHES)


@pytest.fixture(scope="module")
def fixed_table():
    cfg = load_config(["scene/support=fixed"])
    return ev.run_push_set(cfg.scene, cfg.sensors, PUSHES)


def test_one_row_per_push_in_order(hybrid_table, fixed_table):
    for table, support, has_s2 in ((hybrid_table, "hybrid", True), (fixed_table, "fixed", False)):
        assert list(zip(table.theta_deg, table.alpha_deg, table.length_mm, strict=True)) == PUSHES
        assert (table.support == support).all() and (table.object == "box").all()
        assert (table.has_s2 == has_s2).all()


def test_push_set_is_the_product_theta_slowest():
    assert ev.push_set([1, 2], [3], [4, 5]) == [
        (1.0, 3.0, 4.0),
        (1.0, 3.0, 5.0),
        (2.0, 3.0, 4.0),
        (2.0, 3.0, 5.0),
    ]


def test_rotation_per_mm_is_rotation_over_length(hybrid_table):
    t = hybrid_table
    for name, axis in (("yaw", "z"), ("pitch", "y"), ("roll", "x")):
        assert np.array_equal(t[f"{name}_per_mm"], t[f"visual_rotvec_{axis}_deg"] / t.length_mm)
    assert np.array_equal(t.yaw_deg, t.visual_rotvec_z_deg)
    assert (t.grasp_lost == ~t.valid).all()


def test_rows_are_the_scenes_own_pushes(hybrid_table):
    cfg = load_config(["scene/support=hybrid"])
    with PushScene(cfg.scene, cfg.sensors) as scene:
        direct = [scene.push(*push).as_row() for push in PUSHES]
    for row, want in zip(hybrid_table.to_dict("records"), direct, strict=True):
        for key, value in want.items():
            assert row[key] == value or (value != value and row[key] != row[key]), key


def test_same_config_gives_identical_tables(hybrid_table):
    cfg = load_config(["scene/support=hybrid"])
    again = ev.run_push_set(cfg.scene, cfg.sensors, PUSHES)
    pd.testing.assert_frame_equal(hybrid_table, again, check_exact=True)


def test_peaks_bound_the_final_pressures_and_slip_is_measured(hybrid_table, fixed_table):
    t = pd.concat([fixed_table, hybrid_table], ignore_index=True)
    for pk in HAPTIC:
        assert (t[f"peak_{pk}"] >= t[pk] - 1e-9).all()
    assert t.loc[~t.has_s2, "slip_s2_mm"].isna().all()
    assert (t.slip_mm >= t.slip_s1_mm).all()
    assert (t.slip_mm >= 0).all()


def test_zero_push_neither_slips_nor_rotates():
    cfg = load_config()
    with PushScene(cfg.scene, cfg.sensors) as scene:
        result, extra = ev.measured_push(scene, 20.0, 10.0, 0.0)
    assert result.rotation_deg < 0.05
    assert extra["slip_mm"] < 0.05


def test_bad_push_in_the_set_fails_before_any_push():
    cfg = load_config()
    with pytest.raises(ValueError, match=r"theta_deg=75.0 is outside the configured range"):
        ev.run_push_set(cfg.scene, cfg.sensors, [(0.0, 0.0, 2.0), (75.0, 0.0, 2.0)])


def test_trace_is_the_scenes_own_push():
    cfg = load_config(["scene/support=hybrid"])
    with PushScene(cfg.scene, cfg.sensors) as scene:
        trace, result = ev.trace_push(scene, 0.0, 0.0, 10.0)
        assert result.identical(scene.push(0.0, 0.0, 10.0))
    assert set(trace.phase) == {"push", "settle"}
    assert trace.yaw_deg.iloc[-1] == pytest.approx(result.true_rotvec_deg[2], abs=1e-9)
    end = trace.iloc[-1]
    # the object drags the s2 fingertip forward (+x); the hybrid set-point goes the other way
    assert end.s2_tip_x_mm > 0.5 and end.s2_setpoint_x_mm < -0.5


def test_tag_errors_small_and_poses_from_config():
    cfg = load_config(["profile=smoke"])
    poses = ev.tag_poses(cfg.evolution)
    assert poses.shape == (
        3 * len(cfg.evolution.tag_angles_deg) + cfg.evolution.tag_random_poses,
        3,
    )
    with PushScene(cfg.scene, cfg.sensors) as scene:
        table = ev.tag_error_table(scene, poses)
    assert table.pose.tolist() == list(range(len(poses)))
    assert np.array_equal(table[["true_x_deg", "true_y_deg", "true_z_deg"]].to_numpy(), poses)
    assert table.detected.all()
    assert table.error_deg.max() < 1.0


def test_scene_images_show_the_tag():
    cfg = load_config()
    with PushScene(cfg.scene, cfg.sensors) as scene:
        images = ev.scene_images(scene, overview_px=(160, 120))
    assert images["tag_camera"].shape == (480, 640, 3)
    assert images["overview"].shape == (120, 160, 3)
    assert images["tag_corners"] is not None and images["tag_corners"].shape == (4, 2)


def test_evolution_config_group():
    full, smoke = load_config().evolution, load_config(["profile=smoke"]).evolution
    assert full.supports == ["fixed", "fixed_spring", "two_fixed", "hybrid"]
    assert set(full.objects) == {"box", "bottle", "remote", "coffee_pack", "foam"}
    assert len(ev.evolution_pushes(full)) == 9 * 9 * 3
    assert len(ev.evolution_pushes(smoke)) < len(ev.evolution_pushes(full))
    assert len(ev.roll_pushes(full)) == len(full.roll_alphas_deg) * len(full.lengths_mm)


@pytest.mark.parametrize(
    ("override", "named"),
    [
        ("evolution.supports=[fixed,fixed]", "repeated"),
        ("evolution.supports=[spring]", "evolution.supports"),
        ("evolution.lengths_mm=[-2]", "evolution.lengths_mm"),
        ("evolution.trace_push=[0,0]", "evolution.trace_push"),
        ("evolution.hybrid_reference=hybrid", "another model"),
    ],
)
def test_bad_evolution_config_fails_at_load(override, named):
    with pytest.raises(ConfigError, match=named.replace("[", r"\[")):
        load_config([override])
