"""The best continuous straight push, searched in physics: repeated pushes agree, the search
finds a known optimum, respects its push budget and the bounds, and repeats exactly."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import pytest

from pushpath.config import load_config
from pushpath.metrics.transfer import (
    FROM_GRID,
    FROM_SWEEP,
    SWEEP,
    best_push,
    best_straight_push,
)
from pushpath.scene import PushScene
from pushpath.surrogate.synthetic import synthetic_frame
from pushpath.transfer import (
    best_continuous_straight_push,
    initial_simplex,
    search_straight_push,
    straight_push_outcome,
)

from .known_search import BOX, known_response


@pytest.fixture(scope="module")
def scene(cfg):
    with PushScene(cfg.scene, cfg.sensors) as built:
        yield built


def test_repeated_pushes_give_identical_r_stepV(scene):
    desired = np.array([0.0, 0.0, -1.0])
    first = straight_push_outcome(scene, 42.577, -5.317, 10.0, desired)
    straight_push_outcome(scene, -20.0, 30.0, 6.0, desired)  # another push in between
    scene.push_path([(10.0, 0.0), (40.0, -10.0)], 4.0)
    again = straight_push_outcome(scene, 42.577, -5.317, 10.0, desired)
    assert again == first


@pytest.mark.parametrize("start", [(15.0, -15.0), (60.0, 60.0)])
def test_the_search_finds_a_known_optimum_inside_the_box(start):
    settings = load_config([]).metrics
    evaluations = search_straight_push(known_response, BOX, start, settings)
    sweep = evaluations[evaluations.stage == SWEEP]
    assert len(sweep) == 25 * 25  # -60..60 by 5 deg
    assert list(evaluations["push"]) == list(range(len(evaluations)))
    for stage in (FROM_GRID, FROM_SWEEP):
        part = evaluations[evaluations.stage == stage]
        assert 0 < len(part) <= settings.straight_max_pushes
    first = evaluations[evaluations.stage == FROM_GRID].iloc[0]
    assert (first.theta_deg, first.alpha_deg) == start  # Nelder-Mead's first push is the start
    assert evaluations.theta_deg.between(-60, 60).all()
    assert evaluations.alpha_deg.between(-60, 60).all()
    best = best_push(evaluations)
    assert best["valid"]
    assert best["theta_deg"] == pytest.approx(12.3, abs=0.1)
    assert best["alpha_deg"] == pytest.approx(-7.8, abs=0.1)
    assert best["r_stepV"] == pytest.approx(5.0, abs=settings.straight_fatol_deg)
    # the sweep's best node is (10, -10): its refinement reaches the optimum too
    from_sweep = evaluations[evaluations.stage == FROM_SWEEP]
    assert (from_sweep.iloc[0].theta_deg, from_sweep.iloc[0].alpha_deg) == (10.0, -10.0)
    assert from_sweep.r_stepV.max() == pytest.approx(5.0, abs=settings.straight_fatol_deg)


def test_the_pushes_per_start_are_capped_exactly():
    settings = dataclasses.replace(load_config([]).metrics, straight_max_pushes=7)
    evaluations = search_straight_push(known_response, BOX, (-40.0, 40.0), settings)
    counts = evaluations.groupby("stage").size()
    assert counts[FROM_GRID] == 7 and counts[FROM_SWEEP] == 7


def test_an_invalid_push_is_never_the_best():
    evaluations = pd.DataFrame(
        {
            "stage": SWEEP,
            "push": [0, 1, 2],
            "theta_deg": [0.0, 5.0, 10.0],
            "alpha_deg": 0.0,
            "length_mm": 10.0,
            **{v: 0.0 for v in ("roll_deg", "pitch_deg", "yaw_deg")},
            "r_stepV": [1.0, 9.0, 2.0],
            "valid": [True, False, True],
        }
    )
    assert best_push(evaluations)["theta_deg"] == 10.0


def test_the_initial_simplex_steps_inwards_at_the_bounds():
    simplex = initial_simplex((60.0, -60.0), BOX, 7.5)
    np.testing.assert_array_equal(simplex, [[60.0, -60.0], [52.5, -60.0], [60.0, -52.5]])


@pytest.mark.slow
def test_the_search_in_physics_is_deterministic_and_starts_at_the_grid_node(scene):
    settings = load_config(["profile=smoke"]).metrics  # sweep at 30 deg, 20 pushes per start
    frame = synthetic_frame()
    runs = [
        best_continuous_straight_push(scene, [0.0, 0.0, 1.0], 10.0, BOX, frame, settings)
        for _ in range(2)
    ]
    pd.testing.assert_frame_equal(runs[0].evaluations, runs[1].evaluations)
    grid = best_straight_push(frame, [0.0, 0.0, 1.0])
    first = runs[0].evaluations[runs[0].evaluations.stage == FROM_GRID].iloc[0]
    assert (first.theta_deg, first.alpha_deg) == (grid["theta_deg"], grid["alpha_deg"])
    assert runs[0].best["r_stepV"] >= first.r_stepV
    assert runs[0].seconds_per_push > 0
