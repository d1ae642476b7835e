"""Notebook 01's step: config variants of the push set, summaries, the conclusion, the run."""

from __future__ import annotations

import json
import math

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

from pushpath.config import ConfigFamily
from pushpath.results import Results
from pushpath.scene.travel import TRAVEL_COLUMNS, push_travel, travel_summary
from pushpath.steps import evolution as step

PUSHES = [(30.0, 0.0, 4.0), (-30.0, 15.0, 8.0), (0.0, 0.0, 10.0)]
TINY = [
    "profile=smoke",
    "evolution.n_workers=1",
    "evolution.supports=[fixed,fixed_spring,hybrid]",
    "evolution.thetas_deg=[0.0,30.0]",
    "evolution.alphas_deg=[0.0]",
    "evolution.lengths_mm=[10.0]",
    "evolution.roll_alphas_deg=[0.0]",
    "evolution.objects=[box]",
    "evolution.tag_angles_deg=[5.0]",
]
"""A push set of two pushes per model on one object: the whole step in seconds."""


@pytest.fixture(scope="module")
def family():
    return ConfigFamily(TINY)


@pytest.fixture(scope="module")
def supports_table(family):
    return step.compare_supports(family, ["fixed", "fixed_spring", "hybrid"], PUSHES)


def test_one_table_row_per_push_and_model_in_order(supports_table):
    t = supports_table
    assert len(t) == 3 * len(PUSHES)
    assert list(t.support.unique()) == ["fixed", "fixed_spring", "hybrid"]
    for _, group in t.groupby("support"):
        assert list(zip(group.theta_deg, group.alpha_deg, group.length_mm, strict=True)) == PUSHES
    assert t.has_s2.tolist() == [False] * 3 + [True] * 6


@pytest.mark.slow  # starts worker processes
def test_the_push_sets_are_the_same_in_one_process_or_two(supports_table):
    two = ConfigFamily([*TINY, "evolution.n_workers=2"])  # supports_table: this process
    in_workers = step.compare_supports(two, ["fixed", "fixed_spring", "hybrid"], PUSHES)
    pd.testing.assert_frame_equal(in_workers, supports_table, check_exact=True)


def test_variants_keep_the_users_other_overrides():
    family = ConfigFamily(["scene/object=foam", "scene.physics.settle_s=0.5"])
    table = step.compare_supports(family, ["fixed"], PUSHES[:1])
    assert table.object.tolist() == ["foam"]
    assert family.variant(support="fixed").scene.physics.settle_s == 0.5


def test_summary_counts_grasp_losses_from_valid(supports_table):
    t = supports_table.copy()
    t.loc[t.index[[0, 4]], "valid"] = False  # pretend two pushes lost the grasp
    t.loc[t.index[[0, 4]], "reason"] = ["lost_contact_s1", "displacement;penetration"]
    s = step.summarize(t).set_index("support")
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
    assert step.recommend(summary) == "fixed_spring"
    assert step.recommend(summary, need_all_pressures=False) == "fixed"
    assert step.recommend(summary.assign(grasp_losses=1)) is None


def test_paired_difference(supports_table):
    d = step.paired_difference(supports_table, "hybrid", "fixed_spring")
    assert len(d) == len(PUSHES)
    assert np.allclose(d.yaw_deg_diff, d.yaw_deg_hybrid - d.yaw_deg_fixed_spring)
    short = supports_table.drop(index=supports_table.index[-1])
    with pytest.raises(ValueError, match="same pushes"):
        step.paired_difference(short, "hybrid", "fixed_spring")


def test_difference_line_means_over_pushes_valid_in_both():
    diff = pd.DataFrame(
        {
            "yaw_deg_hybrid": [1.0, -3.0, 100.0],
            "yaw_deg_ref": [2.0, -1.0, 0.0],
            "yaw_deg_diff": [-1.0, -2.0, 100.0],
            "slip_mm_diff": [0.5, 0.1, 9.0],
            "both_valid": [True, True, False],
        }
    )
    assert step.difference_line(diff, "ref") == (
        "hybrid minus ref over 2 pushes valid in both: yaw difference mean -1.500 deg, "
        "|yaw| change mean +0.500 deg; slip difference mean +0.300 mm"
    )


def test_summary_plot_data_rises_above_the_initial_grasp():
    summary = pd.DataFrame(
        {
            "support": ["a", "b"],
            **{f"mean_abs_{c}_per_mm": [1.0, 2.0] for c in ("yaw", "pitch", "roll")},
            "peak_pk1": [110.0, 120.0],
            "peak_pk2": [130.0, 140.0],
            "peak_pk4": [100.0, 100.0],
            "pk1_initial": [100.0, 100.0],
            "pk2_initial": [100.0, 100.0],
            "pk4_initial": [100.0, 90.0],
        }
    )
    rotation, peaks = step.summary_plot_data(summary)
    assert rotation.axis.tolist() == ["yaw", "yaw", "pitch", "pitch", "roll", "roll"]
    assert peaks.finger.tolist() == ["pk1", "pk1", "pk2", "pk2", "pk4", "pk4"]
    assert peaks.rise.tolist() == [10.0, 20.0, 30.0, 40.0, 0.0, 10.0]


def test_trace_models_stacks_one_trace_per_model(family):
    traces = step.trace_models(family, ["fixed_spring", "hybrid"], (0.0, 0.0, 10.0))
    spring = traces[traces.support == "fixed_spring"]
    hybrid = traces[traces.support == "hybrid"]
    assert len(spring) == len(hybrid) and set(traces.phase) == {"push", "settle"}
    assert np.abs(spring[["s2_setpoint_x_mm", "s2_setpoint_z_mm"]].to_numpy()).max() == 0.0
    assert hybrid.s2_setpoint_x_mm.iloc[-1] < -0.5


def test_tag_errors_per_object(family):
    poses = np.array([[0.0, 0.0, 5.0], [5.0, 0.0, 0.0]])
    table = step.tag_errors(family, ["box", "foam"], poses)
    assert table.object.tolist() == ["box", "box", "foam", "foam"]
    assert table.detected.all() and table.error_deg.max() < 1.0
    summary = step.tag_summary(table)
    assert summary.object.tolist() == ["box", "foam"]
    assert summary["count"].tolist() == [2, 2] and summary.missed.tolist() == [0, 0]


def _reading_columns(n: int, **values) -> dict:
    base = dict(
        n_pushes=[4] * n,
        grasp_losses=[0] * n,
        mean_abs_yaw_per_mm=[0.1] * n,
        max_abs_yaw_per_mm=[0.3] * n,
        min_yaw_per_mm=[-0.2] * n,
        max_yaw_per_mm=[0.3] * n,
        mean_slip_mm=[0.1] * n,
        max_centre_shift_mm=[1.0] * n,
    )
    base.update(values)
    return base


@pytest.fixture
def read_tables():
    summary = pd.DataFrame(
        {
            "support": ["fixed", "fixed_spring", "hybrid"],
            "has_s2": [False, True, True],
            **_reading_columns(3, mean_abs_yaw_per_mm=[0.5, 0.2, 0.1]),
        }
    )
    objects = pd.DataFrame(
        {
            "object": ["box", "box", "foam", "foam"],
            "support": ["hybrid", "fixed_spring", "hybrid", "fixed_spring"],
            **_reading_columns(
                4, mean_abs_yaw_per_mm=[0.1, 0.2, 0.3, 0.1], grasp_losses=[0, 0, 1, 2]
            ),
        }
    )
    diff = pd.DataFrame(
        {
            "theta_deg": [0.0, 30.0, 0.0],
            "alpha_deg": [-15.0, 15.0, 15.0],
            "length_mm": [10.0, 10.0, 4.0],
            "yaw_deg_fixed_spring": [1.0, 2.0, 3.0],
            "yaw_deg_hybrid": [0.5, 1.0, 1.5],
        }
    )
    tags = pd.DataFrame(
        {
            "object": ["box", "box", "foam"],
            "error_deg": [0.1, math.nan, 0.3],
            "detected": [True, False, True],
        }
    )
    return summary, objects, diff, tags


def test_conclusion_reads_the_tables(read_tables):
    c = step.conclude(*read_tables, reference="fixed_spring")
    assert c.recommended.name == "fixed_spring" and c.largest_yaw_any.name == "fixed"
    assert (c.hybrid.name, c.reference.name) == ("hybrid", "fixed_spring")
    # the flattest alpha is -15 (first of the two closest to 0); the longest length 10 mm
    assert (c.flat_alpha_deg, c.longest_mm) == (-15.0, 10.0)
    assert c.straight_yaw_deg == ((1.0, 0.5),)
    assert [o.name for o in c.hybrid_objects] == ["box", "foam"]
    assert c.more_yaw_objects == ("foam",)
    assert c.fewer_losses_objects == ("foam",) and c.more_losses_objects == ()
    assert (c.tag_mean_deg, c.tag_max_deg) == pytest.approx((0.2, 0.3))
    assert (c.tag_poses, c.tag_objects, c.tag_missed) == (3, 2, 1)
    lines = c.lines()
    assert lines[0].startswith("Recommended for the density push experiment: fixed_spring")
    assert "both signs of yaw" in lines[1]
    assert lines[2].startswith("fixed turns the box more (0.500 deg/mm)")
    assert "yaw +1.00 deg with fixed_spring, +0.50 deg with hybrid" in lines[4]
    assert lines[-1].endswith("1 missed: the visual feature is good to under a degree.")


def test_conclusion_without_a_qualifying_model(read_tables):
    summary, objects, diff, tags = read_tables
    lossy = summary.assign(grasp_losses=[1, 1, 1])
    only_hybrid = objects[objects.support == "hybrid"]
    c = step.conclude(lossy, only_hybrid, diff, tags, reference="fixed_spring")
    assert c.recommended is None and c.largest_yaw_any is None
    assert c.more_yaw_objects is None
    assert c.lines()[0].startswith("No support model with both supports kept the grasp")
    assert not any(line.startswith("Compared with") for line in c.lines())


def test_metrics_hold_the_choice_and_every_model(read_tables):
    summary = read_tables[0]
    for column in step.SUPPORT_METRICS:
        if column not in summary:
            summary = summary.assign(**{column: 1.0})
    c = step.conclude(summary, *read_tables[1:], reference="fixed_spring")
    metrics = step.evolution_metrics(summary, c, pushes_per_model=4)
    assert metrics["recommended_support"] == "fixed_spring"
    assert metrics["largest_yaw_support_any"] == "fixed"
    assert set(metrics["support"]) == {"fixed", "fixed_spring", "hybrid"}
    assert metrics["support"]["fixed"]["mean_abs_yaw_per_mm"] == 0.5
    assert metrics["hybrid_objects"]["foam"] == {"grasp_losses": 1, "mean_abs_yaw_per_mm": 0.3}
    assert metrics["apriltag_error_deg"]["missed"] == 1


@pytest.mark.slow
def test_run_writes_every_output_and_figures_redraw_from_them(family, tmp_path):
    out = Results(tmp_path, tmp_path)
    result = step.run(family, out)
    assert result.pushes_per_model == 2
    written = {p.relative_to(tmp_path).as_posix() for p in tmp_path.rglob("*.*")}
    for name in (
        "tables/evolution_support_summary.csv",
        "tables/evolution_object_summary.csv",
        "tables/evolution_apriltag_summary.csv",
        "data/evolution_support_pushes.csv",
        "data/evolution_hybrid_trace.csv",
        "data/evolution_scene_overview.png",
        "data/evolution_push_travel.csv",
        "tables/evolution_push_travel_summary.csv",
        "metrics/evolution.json",
    ):
        assert name in written, name
    assert result.metrics["pushes_per_model"] == 2
    assert list(result.summary.support) == ["fixed", "fixed_spring", "hybrid"]
    assert result.roll_shown().index.tolist() == [0.0]
    figures = step.figures(out)
    assert set(figures) == {
        "evolution_scene",
        "evolution_support_rotation_per_mm",
        "evolution_support_summary",
        "evolution_push_travel",
        "evolution_push_and_roll",
        "evolution_hybrid",
        "evolution_objects",
        "evolution_apriltag_errors",
    }
    for fig in figures.values():
        plt.close(fig)
    travel = result.travel_shown()
    assert travel.index.tolist() == ["fixed", "fixed_spring", "hybrid"]
    assert (travel.n_pushes == 2).all() and (travel.longest_mm == 10.0).all()
    # the compliant tip moves forwards but never past its set-point (TINY has theta 0, alpha 0)
    assert ((travel.mean_fraction > 0) & (travel.mean_fraction <= 1)).all()
    straight = travel.straight_tip_travel_at_longest_mm
    assert ((straight > 0) & (straight <= 10.0)).all()
    assert "travel" not in json.dumps(result.metrics)  # metrics/evolution.json is unchanged
    image = step._read_png(tmp_path / "data" / "evolution_scene_overview.png")
    assert image.dtype == np.uint8 and image.ndim == 3


def test_travel_by_support_summarises_each_model(supports_table):
    travel, summary = step.travel_by_support(supports_table)
    assert list(travel.columns) == [*step.TRAVEL_KEYS, *TRAVEL_COLUMNS]
    assert len(travel) == len(supports_table)
    assert summary.support.tolist() == ["fixed", "fixed_spring", "hybrid"]
    for support, row in summary.set_index("support").iterrows():
        part = supports_table[supports_table.support == support]
        assert row.to_dict() == travel_summary(part)
        # the straight 10 mm push of PUSHES, read back from its row
        straight = push_travel(part).query("theta_deg == 0 and alpha_deg == 0").iloc[0]
        assert row.straight_tip_travel_at_longest_mm == straight.tip_travel_mm
        assert 0 < straight.tip_travel_mm <= 10.0
    fig = step.travel_figure(travel)
    assert len(fig.axes) == 2
    plt.close(fig)


def test_tag_figure_jitter_is_seeded_and_stays_by_its_object():
    tags = pd.DataFrame(
        {"object": ["box", "box", "foam"], "pose": [0, 1, 0], "error_deg": [0.1, 0.2, 0.3]}
    )
    offsets = []
    for _ in range(2):
        fig = step.tag_figure(tags, jitter=0.2, seed=3)
        offsets.append(fig.axes[0].collections[0].get_offsets().data.copy())
        plt.close(fig)
    assert np.array_equal(offsets[0], offsets[1])
    assert np.all(np.abs(offsets[0][:, 0] - [0, 0, 1]) <= 0.2)
    assert offsets[0][:, 1].tolist() == [0.1, 0.2, 0.3]
