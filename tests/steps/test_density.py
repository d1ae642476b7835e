"""Notebook 02's step: the grid run, its tables and metrics, and figures from the written data."""

from __future__ import annotations

import json

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

from pushpath.density import load_dataset
from pushpath.results import Results
from pushpath.steps import density

pytestmark = pytest.mark.slow  # pushes the tiny density grid in pybullet


def test_run_writes_the_data_set_tables_and_metrics(density_run):
    cfg, out, result = density_run
    frame, meta = load_dataset(out.root / "data", cfg)  # the validating loader accepts it
    pd.testing.assert_frame_equal(frame, result.frame, check_dtype=False)
    assert len(frame) == 2 * 3 * 3 and meta == result.meta
    validity = pd.read_csv(out.root / "tables" / "density_push_validity.csv")
    assert validity.pushes.tolist() == [18] and validity.study_valid_of_405.tolist() == [380]
    assert validity.valid.tolist() == [int(frame.valid.sum())]
    assert (out.root / "tables" / "density_push_invalid_reasons.csv").is_file()
    signs = pd.read_csv(out.root / "data" / "density_push_yaw_vs_theta.csv")
    assert signs.theta_deg.tolist() == [-60.0, 0.0, 60.0]
    written = json.loads((out.root / "metrics" / "density_push.json").read_text())
    assert written == result.metrics and written["pushes"] == 18
    assert result.tracking is None and result.missed_detections == 0
    assert not (out.root / "data" / f"{density.TRACKING_ERROR}.csv").exists()


def test_metrics_are_counts_and_the_valid_yaw_range():
    frame = pd.DataFrame({"valid": [True, False, True], "yaw_deg": [-1.5, -9.0, 2.0]})
    assert density.density_metrics(frame, {"content_sha256": "abc"}) == {
        "pushes": 3,
        "valid": 2,
        "yaw_min_deg": -1.5,
        "yaw_max_deg": 2.0,
        "content_sha256": "abc",
    }


def test_figures_are_the_six_heat_maps_drawn_from_the_files(density_run):
    _, out, _ = density_run
    figures = density.figures(Results(out.root, out.inputs))
    assert set(figures) == {
        f"density_push_{c}" for c in ("yaw_deg", "pitch_deg", "roll_deg", "pk1", "pk2", "pk4")
    }
    panels = [ax for ax in figures["density_push_yaw_deg"].axes if ax.get_title()]
    assert [ax.get_title() for ax in panels] == ["length = 4 mm", "length = 10 mm"]
    for fig in figures.values():
        plt.close(fig)


def test_figures_add_the_tracking_error_histogram_when_measured(density_run, tmp_path):
    cfg, out, result = density_run
    frame = result.frame
    (tmp_path / "data").mkdir()
    for name in ("density_push.csv", "density_push.meta.json"):
        (tmp_path / "data" / name).write_bytes((out.root / "data" / name).read_bytes())
    errors = pd.DataFrame({"angle_error_deg": [0.1, 0.2, 0.4]})
    errors.to_csv(tmp_path / "data" / f"{density.TRACKING_ERROR}.csv", index=False)
    figures = density.figures(Results(tmp_path, tmp_path))
    assert density.TRACKING_ERROR in figures and len(figures) == 7 and len(frame) == 18
    for fig in figures.values():
        plt.close(fig)


@pytest.mark.parametrize("column", ["yaw_deg", "pk1"])
def test_feature_maps_blank_the_invalid_pushes(density_run, column):
    frame = density_run[2].frame.assign(valid=False)
    frame.loc[0, "valid"] = True
    (fig,) = density.feature_maps(frame, [column], "unit", "vlag").values()
    values = [np.asarray(ax.collections[0].get_array(), float) for ax in fig.axes if ax.collections]
    assert sum(int(np.isfinite(v).sum()) for v in values) == 1
    plt.close(fig)
