"""The CMA-ES path search in physics: its families, its log, its seeds."""

from __future__ import annotations

import numpy as np
import pytest

from pushpath.config import load_config
from pushpath.pathstudy.search import (
    best_paths,
    directions_deg,
    family_units,
    legendre_basis,
    search_paths,
    search_run,
    straight_point,
)
from pushpath.pathstudy.task import PhysicsPushTask


@pytest.fixture(scope="module")
def task():
    with PhysicsPushTask(load_config([])) as physics:
        yield physics


def test_the_basis_is_a_constant_a_line_and_a_parabola_over_the_path():
    basis = legendre_basis(12)
    s = (np.arange(12) + 0.5) / 12
    assert np.allclose(basis[:, 0], 1.0)
    np.testing.assert_allclose(basis[::-1, 1], -basis[:, 1])  # P_1 odd about mid-path
    np.testing.assert_allclose(basis[::-1, 2], basis[:, 2])  # P_2 even
    assert basis[:, 1] @ basis[:, 0] == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(basis[:, 2], 6 * s**2 - 6 * s + 1)


@pytest.mark.parametrize("family", ["sequence", "smooth"])
def test_the_straight_point_is_a_straight_path(family, task):
    units = np.array([0.7, -0.1])
    paths = directions_deg(task, family_units(family, straight_point(family, units, 12), 12))
    assert paths.shape == (1, 12, 2)
    np.testing.assert_allclose(paths[0], np.tile([42.0, -6.0], (12, 1)), atol=1e-12)


def test_a_smooth_path_turns_gradually_and_stays_in_the_box(task):
    z = np.array([[0.0, 2.0, 1.0, 0.0, -0.5, 0.0]])
    paths = directions_deg(task, family_units("smooth", z, 12))[0]
    assert paths[:, 0].min() == pytest.approx(-60.0) and paths[:, 0].max() == pytest.approx(60.0)
    assert np.all(np.diff(paths[:, 1]) < 0)  # alpha = -30 P_1 deg: from +27.5 down to -27.5
    assert paths[0, 1] == pytest.approx(-30 * (2 * 0.5 / 12 - 1))
    with pytest.raises(ValueError, match="unknown path family"):
        family_units("zigzag", z, 12)


def test_a_run_logs_every_episode_and_is_seeded(task):
    start = straight_point("smooth", np.array([0.7, -0.1]), 12)
    one = search_run(task, "smooth", start, 0.1, 8, seed=3)
    two = search_run(task, "smooth", start, 0.1, 8, seed=3)
    assert len(one) == 8 and one["episode"].tolist() == list(range(1, 9))
    assert one.equals(two)
    assert one["valid"].all() and (one["r_stepV"] > 3.0).all()  # near the straight optimum
    other = search_run(task, "smooth", start, 0.1, 8, seed=4)
    assert not one["r_stepV"].equals(other["r_stepV"])


def test_the_search_runs_each_family_from_each_start(task):
    log = search_paths(task, (42.0, -6.0), random_starts=1, sigma0=0.1, episodes=3, seed=0)
    assert sorted(set(zip(log["family"], log["start"], strict=True))) == [
        ("sequence", "random_0"),
        ("sequence", "straight"),
        ("smooth", "random_0"),
        ("smooth", "straight"),
    ]
    best = best_paths(log)
    assert (best["episodes"] == 3).all() and len(best) == 4
    for _, row in best.iterrows():
        runs = log[(log["family"] == row["family"]) & (log["start"] == row["start"])]
        assert row["r_stepV"] == runs["r_stepV"].max()
