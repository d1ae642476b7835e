"""Notebook 06's first section: the committed sensitivity record, read, and the tables as
printed put beside each learner's tuned step."""

from __future__ import annotations

import shutil

import pandas as pd
import pytest

from pushpath.steps.comparison.fair import (
    SENSITIVITY_RECORD,
    as_printed_lines,
    read_fair_comparison,
)
from pushpath.vocabulary import PRIMARY_CRITERION


def test_the_committed_record_holds_every_table_and_figure_the_notebook_shows():
    fair = read_fair_comparison()
    # each learner's best step per reward; claim 1 for every NAC rule against REINFORCE
    assert sorted(fair.best.groupby("learner").condition.nunique().unique()) == [2]
    nac_rules = set(fair.best.learner) - {"reinforce"}
    first = fair.claims[fair.claims.claim.str.startswith("1")]
    assert set(zip(first.a, first.condition, strict=True)) == {
        (rule, c) for rule in nac_rules for c in ("visual", "visual_haptic")
    }
    assert set(fair.tuned.learner) == set(fair.best.learner)
    assert all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in fair.figures.values())


def test_a_missing_part_of_the_record_is_named_with_the_fix(tmp_path):
    record = tmp_path / "sensitivity"
    shutil.copytree(SENSITIVITY_RECORD, record)
    (record / "tables" / "haptic_ratios.csv").unlink()
    with pytest.raises(FileNotFoundError, match=r"tables/haptic_ratios.csv.*make sensitivity"):
        read_fair_comparison(record)


def test_the_tables_as_printed_stand_beside_the_tuned_step():
    summary = pd.DataFrame(
        {
            "criterion": [PRIMARY_CRITERION, PRIMARY_CRITERION, "return"],
            "agent": ["reinforce", "nac", "reinforce"],
            "condition": "visual",
            "label": ["REINFORCE visual", "NAC visual", "REINFORCE visual"],
            "seeds": 30,
            "learned": [0.0, 1.0, 0.5],
        }
    )
    best = pd.DataFrame(
        {
            "learner": ["reinforce", "nac_standard"],
            "condition": "visual",
            "learning_rate": [8.726646259971648e-05, 0.5],
            "learned": [0.9333, 1.0],
        }
    )
    printed = {"reinforce": ("reinforce", 0.005), "nac": ("nac_standard", 0.5)}
    assert as_printed_lines(summary, best, printed, "deg") == [
        "REINFORCE visual: as printed (alpha 0.005, returns in deg) it learns in 0% of 30 "
        "seeds; tuned with returns in deg its step is 8.73e-05 (0.0175 x the table's), where "
        "it learns in 93% of the tuning seeds",
        "NAC visual: as printed (alpha 0.5, returns in deg) it learns in 100% of 30 seeds; "
        "tuned with returns in deg its step is 0.5 (1 x the table's), where it learns in 100% "
        "of the tuning seeds",
    ]
