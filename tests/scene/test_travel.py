"""Push geometry: travel of the fingertip and the object along the commanded direction."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from pushpath.scene import PushResult
from pushpath.scene.geometry import direction, directions
from pushpath.scene.travel import TRAVEL_COLUMNS, push_travel, travel_summary


def _rows(pushes, tips, objects, valid=None) -> pd.DataFrame:
    frame = pd.DataFrame(pushes, columns=["theta_deg", "alpha_deg", "length_mm"])
    for name, values in (("pusher_tip", tips), ("displacement", objects)):
        for j, axis in enumerate("xyz"):
            frame[f"{name}_{axis}_mm"] = np.asarray(values, float)[:, j]
    frame["valid"] = [True] * len(frame) if valid is None else valid
    return frame


@pytest.fixture
def synthetic():
    """Known tip displacements along and across known directions (+x, +y, -z, 45 deg)."""
    return _rows(
        pushes=[(0, 0, 10), (90, 0, 5), (0, 90, 4), (45, 0, 2), (0, 0, 10)],
        tips=[(4, 3, 0), (0.5, 2, 0), (0, 4, -3), (1, 1, 0), (9, 0, 0)],
        objects=[(1, 0, 2), (0, -1, 0), (0, 0, 0.5), (0, 0, 0), (7, 0, 0)],
        valid=[True, True, True, True, False],
    )


def test_directions_are_direction_per_row():
    theta, alpha = np.array([0.0, 90.0, -30.0]), np.array([0.0, 0.0, 15.0])
    d = directions(theta, alpha)
    assert d.shape == (3, 3)
    for row, t, a in zip(d, theta, alpha, strict=True):
        assert row.tobytes() == direction(t, a).tobytes()
    assert directions(np.array([]), np.array([])).shape == (0, 3)


def test_projections_along_and_across_the_direction(synthetic):
    t = push_travel(synthetic)
    assert set(TRAVEL_COLUMNS) <= set(t.columns) and len(t) == len(synthetic)
    exact = dict(rel=0, abs=1e-12)  # cos(90 deg) is 6e-17 in floating point
    assert t.tip_travel_mm.tolist() == pytest.approx([4, 2, 3, math.sqrt(2), 9], **exact)
    assert t.tip_off_direction_mm.tolist() == pytest.approx([3, 0.5, 4, 0, 0], **exact)
    assert t.tip_travel_fraction.tolist() == pytest.approx(
        [0.4, 0.4, 0.75, math.sqrt(2) / 2, 0.9], **exact
    )
    assert t.object_travel_mm.tolist() == pytest.approx([1, -1, -0.5, 0, 7], **exact)
    assert synthetic.columns.tolist() == t.columns[: synthetic.shape[1]].tolist()


def test_zero_length_has_no_fraction():
    t = push_travel(_rows([(0, 0, 0)], [(0, 0, 0)], [(0, 0, 0)]))
    assert t.tip_travel_mm.iloc[0] == 0.0 and math.isnan(t.tip_travel_fraction.iloc[0])


def test_summary_reads_the_valid_pushes(synthetic):
    s = travel_summary(synthetic)  # the invalid fifth push (9 of 10 mm) is left out
    exact = dict(rel=0, abs=1e-12)
    assert s["n_pushes"] == 4 and s["longest_mm"] == 10.0
    assert s["mean_fraction"] == pytest.approx((0.4 + 0.4 + 0.75 + math.sqrt(2) / 2) / 4, **exact)
    assert s["mean_fraction_at_longest"] == 0.4
    assert s["mean_tip_travel_at_longest_mm"] == 4.0
    assert s["max_tip_travel_at_longest_mm"] == 4.0
    assert s["straight_tip_travel_at_longest_mm"] == 4.0
    assert s["max_object_travel_mm"] == pytest.approx(1.0, **exact)
    assert s["max_tip_off_direction_mm"] == pytest.approx(4.0, **exact)
    assert travel_summary(push_travel(synthetic)) == s
    no_straight = travel_summary(synthetic.iloc[1:4])
    assert no_straight["longest_mm"] == 5.0
    assert math.isnan(no_straight["straight_tip_travel_at_longest_mm"])


def _travel(result: PushResult) -> float:
    return float(push_travel(pd.DataFrame([result.as_row()])).tip_travel_mm.iloc[0])


def test_the_compliant_tip_stops_short_and_a_stiffer_mount_follows_closer(make_scene):
    """A physics invariant: the tip moves forwards, never past its set-point, and the spring's
    deflection (the shortfall) shrinks with its stiffness."""
    length = 4.0
    soft = _travel(make_scene().push(0.0, 0.0, length))
    stiff = _travel(
        make_scene("scene.physics.pusher_stiffness_n_per_m=3000").push(0.0, 0.0, length)
    )
    assert 0.0 < soft < stiff <= length, (soft, stiff)
