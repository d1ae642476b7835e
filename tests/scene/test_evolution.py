"""Model evolution: push tables, summaries, the hybrid trace, tag errors and the config group."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from pushpath.config import ConfigError, load_config
from pushpath.scene import PushScene
from pushpath.scene import evolution as ev

PUSHES = [(30.0, 0.0, 4.0), (-30.0, 15.0, 8.0), (0.0, 0.0, 10.0)]


@pytest.fixture(scope="module")
def supports_table():
    return ev.compare_supports([], ["fixed", "fixed_spring", "hybrid"], PUSHES)


def test_one_row_per_push_and_model_in_order(supports_table):
    t = supports_table
    assert len(t) == 3 * len(PUSHES)
    assert list(t.support.unique()) == ["fixed", "fixed_spring", "hybrid"]
    for _, group in t.groupby("support"):
        assert list(zip(group.theta_deg, group.alpha_deg, group.length_mm, strict=True)) == PUSHES
    assert (t.object == "box").all()
    assert t.has_s2.tolist() == [False] * 3 + [True] * 6


def test_rotation_per_mm_is_rotation_over_length(supports_table):
    t = supports_table
    for name, axis in (("yaw", "z"), ("pitch", "y"), ("roll", "x")):
        assert np.array_equal(t[f"{name}_per_mm"], t[f"visual_rotvec_{axis}_deg"] / t.length_mm)
    assert np.array_equal(t.yaw_deg, t.visual_rotvec_z_deg)
    assert (t.grasp_lost == ~t.valid).all()


def test_rows_are_the_scenes_own_pushes(supports_table):
    cfg = load_config(["scene/support=hybrid"])
    with PushScene(cfg.scene, cfg.sensors) as scene:
        direct = [scene.push(*push).as_row() for push in PUSHES]
    rows = supports_table[supports_table.support == "hybrid"]
    for row, want in zip(rows.to_dict("records"), direct, strict=True):
        for key, value in want.items():
            assert row[key] == value or (value != value and row[key] != row[key]), key


def test_same_config_gives_identical_tables(supports_table):
    again = ev.compare_supports([], ["fixed", "fixed_spring", "hybrid"], PUSHES)
    pd.testing.assert_frame_equal(supports_table, again, check_exact=True)


def test_peaks_bound_the_final_pressures_and_slip_is_measured(supports_table):
    t = supports_table
    for pk in ev.PK_NAMES:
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


def test_summary_counts_grasp_losses_from_valid(supports_table):
    t = supports_table.copy()
    t.loc[t.index[[0, 4]], "valid"] = False  # pretend two pushes lost the grasp
    t.loc[t.index[[0, 4]], "reason"] = ["lost_contact_s1", "displacement;penetration"]
    s = ev.summarize(t).set_index("support")
    assert s.grasp_losses.to_dict() == {"fixed": 1, "fixed_spring": 1, "hybrid": 0}
    assert s.n_pushes.tolist() == [3, 3, 3] and s.n_valid.tolist() == [2, 2, 3]
    assert s.loc["fixed_spring", "loss_reasons"] == "displacement:1 penetration:1"
    valid = t[t.valid & (t.support == "hybrid")]
    assert s.loc["hybrid", "mean_abs_yaw_per_mm"] == pytest.approx(valid.yaw_per_mm.abs().mean())
    assert s.loc["hybrid", "peak_pk4"] == valid.peak_pk4.max()


def test_recommend_picks_largest_yaw_without_losses():
    summary = pd.DataFrame(
        {
            "support": ["fixed", "fixed_spring", "two_fixed", "hybrid"],
            "grasp_losses": [0, 0, 2, 0],
            "has_s2": [False, True, True, True],
            "mean_abs_yaw_per_mm": [0.5, 0.2, 0.9, 0.1],
        }
    )
    assert ev.recommend(summary) == "fixed_spring"
    assert ev.recommend(summary, need_all_pressures=False) == "fixed"
    assert ev.recommend(summary.assign(grasp_losses=1)) is None


def test_paired_difference(supports_table):
    d = ev.paired_difference(supports_table, "hybrid", "fixed_spring")
    assert len(d) == len(PUSHES)
    assert np.allclose(d.yaw_deg_diff, d.yaw_deg_hybrid - d.yaw_deg_fixed_spring)
    short = supports_table.drop(index=supports_table.index[-1])
    with pytest.raises(ValueError, match="same pushes"):
        ev.paired_difference(short, "hybrid", "fixed_spring")


def test_bad_push_in_the_set_fails_before_any_push():
    cfg = load_config()
    with pytest.raises(ValueError, match=r"theta_deg=75.0 is outside the configured range"):
        ev.run_push_set(cfg.scene, cfg.sensors, [(0.0, 0.0, 2.0), (75.0, 0.0, 2.0)])


def test_variant_config_replaces_the_choice():
    cfg = ev.variant_config(
        ["scene/support=two_fixed", "scene.physics.settle_s=0.5"], support="hybrid", obj="foam"
    )
    assert cfg.scene.support.name == "hybrid" and cfg.scene.object.name == "foam"
    assert cfg.scene.physics.settle_s == 0.5


def test_hybrid_trace_moves_the_setpoint_against_the_object():
    traces = ev.trace_models([], ["fixed_spring", "hybrid"], (0.0, 0.0, 10.0))
    spring = traces[traces.support == "fixed_spring"]
    hybrid = traces[traces.support == "hybrid"]
    assert len(spring) == len(hybrid) and set(traces.phase) == {"push", "settle"}
    assert np.abs(spring[["s2_setpoint_x_mm", "s2_setpoint_z_mm"]].to_numpy()).max() == 0.0
    end = hybrid.iloc[-1]
    # the object drags the s2 fingertip forward (+x); its set-point goes the other way
    assert end.s2_tip_x_mm > 0.5 and end.s2_setpoint_x_mm < -0.5
    cfg = load_config(["scene/support=hybrid"])
    with PushScene(cfg.scene, cfg.sensors) as scene:
        trace, result = ev.trace_push(scene, 0.0, 0.0, 10.0)
        assert result.identical(scene.push(0.0, 0.0, 10.0))
    assert trace.yaw_deg.iloc[-1] == pytest.approx(result.true_rotvec_deg[2], abs=1e-9)


def test_tag_errors_small_and_poses_from_config():
    cfg = load_config(["profile=smoke"])
    poses = ev.tag_poses(cfg.evolution)
    assert poses.shape == (
        3 * len(cfg.evolution.tag_angles_deg) + cfg.evolution.tag_random_poses,
        3,
    )
    table = ev.tag_error_table(["profile=smoke"], ["box"], poses)
    assert len(table) == len(poses) and table.detected.all()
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
