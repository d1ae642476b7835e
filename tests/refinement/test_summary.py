"""The refinement's tables on synthetic rounds: the arithmetic of each column."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from pushpath.config import load_config
from pushpath.refinement.dataset import BLIND, LOOP
from pushpath.refinement.loop import RoundResult, arm_medians
from pushpath.refinement.summary import arms_table, rounds_table, stacked, target_reached

METRICS = load_config(["metrics.bootstrap_resamples=200"]).metrics
BEST = 7.15


def synthetic_round(design: str, k: int, outcomes: list[float], valid: list[bool]) -> RoundResult:
    """A round whose paths reached ``outcomes`` (deg) in physics, half of them by each arm."""
    n = len(outcomes)
    paths = pd.DataFrame(
        {
            "arm": ["nac_standard"] * (n // 2) + ["reinforce_tuned"] * (n - n // 2),
            "seed": np.arange(n),
            "predicted_r_stepV": np.full(n, 6.3),
            "physics_r_stepV": outcomes,
            "valid": valid,
        }
    )
    simulator = {"error_at_own_optimum_deg": -0.5, "offgrid_rmse_r_stepV_deg": 0.2}
    frame = pd.DataFrame({"x": [k]})
    return RoundResult(design, k, 20 * k, frame, paths, simulator, frame, frame.iloc[:0], 1.0)


def test_the_round_table_has_the_simulators_measures():
    rounds = [synthetic_round(LOOP, 0, [6.0], [True]), synthetic_round(LOOP, 1, [7.0], [True])]
    table = rounds_table(rounds)
    assert table["pushes_fitted"].tolist() == [0, 20]
    assert table["predicted_median_deg"].tolist() == [6.3, 6.3]
    assert table["error_at_own_optimum_deg"].tolist() == [-0.5, -0.5]


def test_each_arms_median_leaves_invalid_paths_out():
    result = synthetic_round(LOOP, 0, [6.0, 99.0, 6.4, 6.8, 7.0], [True, False, True, True, True])
    # nac_standard: 6.0 and an invalid 99; reinforce_tuned: 6.4, 6.8, 7.0
    assert arm_medians(result, ["nac_standard", "reinforce_tuned", "cmaes"])[:2] == [6.0, 6.8]
    assert math.isnan(arm_medians(result, ["cmaes"])[0])


def test_the_arm_table_has_each_arms_own_median():
    result = synthetic_round(LOOP, 1, [6.0, 6.2, 7.0, 7.4, 99.0], [True] * 4 + [False])
    table = arms_table([result], BEST, METRICS, 0).set_index("arm")
    assert table["outcome_median_deg"].to_dict() == {
        "nac_standard": pytest.approx(6.1),
        "reinforce_tuned": pytest.approx(7.2),  # 99 lost the grasp: left out
    }
    assert table["gap_to_best_deg"].to_dict() == {
        "nac_standard": pytest.approx(6.1 - BEST),
        "reinforce_tuned": pytest.approx(7.2 - BEST),
    }
    assert table["valid_paths"].to_dict() == {"nac_standard": 2, "reinforce_tuned": 2}
    assert table["paths"].to_dict() == {"nac_standard": 2, "reinforce_tuned": 3}


def test_stacked_frames_carry_their_design_and_round_first():
    frame = stacked(
        [synthetic_round(LOOP, 0, [6.0], [True]), synthetic_round(BLIND, 2, [6.0], [True])],
        "learned",
    )
    assert list(frame.columns[:3]) == ["design", "round", "pushes_fitted"]
    assert frame["x"].tolist() == [0, 2]


def test_the_target_is_each_arms_first_round_within_the_gap():
    arms = pd.DataFrame(
        {
            "design": [LOOP] * 3 + [BLIND] * 3,
            "arm": ["nac_standard"] * 6,
            "round": [0, 1, 2] * 2,
            "pushes_fitted": [0, 20, 40] * 2,
            "gap_to_best_deg": [-0.9, -0.08, -0.02, -0.9, -0.5, -0.3],
        }
    )
    assert target_reached(arms, 0.1) == [
        {"design": LOOP, "arm": "nac_standard", "round": 1, "pushes_fitted": 20},
        {"design": BLIND, "arm": "nac_standard", "round": None, "pushes_fitted": None},
    ]
