"""PPO's hyper-parameter search: the score, the multirun table, one smoke job."""

from __future__ import annotations

import json

import pandas as pd
import pytest

from pushpath.baselines.ppo_search import (
    SCORE_NAME,
    collect,
    normalised_outcomes,
    score_configuration,
    search_score,
)
from pushpath.config import load_config


def evaluations(rows):
    return pd.DataFrame(rows, columns=["agent", "condition", "seed", "episode", "visual_outcome"])


def test_score_is_the_mean_area_under_the_normalised_outcome_curve():
    # optimum 6: seed 0 goes 2 -> 4 -> 6 (0, 1/2, 1), seed 1 stays at 0 (0, 0, 0)
    frame = evaluations(
        [("ppo", "visual", s, e, v) for s, vs in [(0, [2, 4, 6]), (1, [0, 0, 0])]
         for e, v in zip([0, 25, 50], vs, strict=True)]
    )  # fmt: skip
    assert list(normalised_outcomes(frame, 6.0)) == [0, 0.5, 1, 0, 0, 0]
    assert search_score(frame, 6.0) == pytest.approx((0.5 + 0.0) / 2, abs=1e-15)


def test_collect_reads_one_row_per_job_best_first(tmp_path):
    for job, (rate, score) in enumerate([(3e-4, 0.2), (1e-3, 0.5)]):
        folder = tmp_path / str(job)
        folder.mkdir()
        ppo = {"learning_rate": rate, "n_epochs": 10, "search_seeds": [1000]}
        result = {"overrides": [f"ppo.learning_rate={rate}"], "ppo": ppo, "score": score}
        (folder / SCORE_NAME).write_text(json.dumps({**result, "seconds": 1.5}))
    table = collect(tmp_path)
    assert list(table.columns) == ["ppo.learning_rate", "score", "seconds", "overrides"]
    assert list(table["ppo.learning_rate"]) == [1e-3, 3e-4] and list(table.score) == [0.5, 0.2]
    assert len(collect(tmp_path, tmp_path)) == 4  # several multirun folders: all their jobs
    with pytest.raises(FileNotFoundError):
        collect(tmp_path / "empty")


@pytest.mark.slow
def test_a_smoke_job_scores_both_conditions_on_the_search_seeds():
    overrides = ["profile=smoke", "metrics.eval_every=10", "ppo.search_seeds=[1000]"]
    result = score_configuration(load_config(overrides), overrides)
    frame = result["evaluations"]
    assert set(zip(frame.condition, frame.seed, strict=True)) == {
        ("visual", 1000),
        ("visual_haptic", 1000),
    }
    assert (
        list(frame.episode.unique()) == [0, 10, 20]
        and (frame[frame.episode == 0].normalised == 0).all()
    )
    assert result["score"] == pytest.approx(search_score(frame, result["optimum_visual_outcome"]))
    assert result["optimum_visual_outcome"] > 5.0  # the main lobe's ~6.3 deg (smoke CEM)
