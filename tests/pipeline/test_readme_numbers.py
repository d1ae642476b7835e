"""The README's numbers are generated from the committed record and follow it."""

from __future__ import annotations

import shutil

import pandas as pd
import pytest

from pushpath.pipeline.readme_numbers import END, README, START, numbers_block, render
from pushpath.runs import COMMITTED_RESULTS


def test_the_committed_readme_holds_the_numbers_the_committed_record_generates():
    assert README.read_text() == render(README.read_text(), COMMITTED_RESULTS), (
        "README.md's numbers are stale or were edited by hand: `pushpath results-page` "
        "regenerates them"
    )


def test_a_changed_table_changes_the_numbers(tmp_path):
    record = tmp_path / "results"
    shutil.copytree(COMMITTED_RESULTS / "tables", record / "tables")
    shutil.copytree(COMMITTED_RESULTS / "sensitivity" / "tables", record / "sensitivity" / "tables")
    before = numbers_block(record)
    path = record / "sensitivity" / "tables" / "tuned_comparison.csv"
    tuned = pd.read_csv(path)
    tuned.loc[tuned.learner == "reinforce", "learned"] = 0.5
    tuned.to_csv(path, index=False)
    after = numbers_block(record)
    assert "50% learned" in after and "50% learned" not in before


def test_a_record_with_rows_missing_still_renders_with_dashes(tmp_path):
    record = tmp_path / "results"
    shutil.copytree(COMMITTED_RESULTS / "tables", record / "tables")
    tables = record / "sensitivity" / "tables"
    shutil.copytree(COMMITTED_RESULTS / "sensitivity" / "tables", tables)
    tuned = pd.read_csv(tables / "tuned_comparison.csv")
    keep = ~((tuned.learner == "reinforce") & (tuned.condition == "visual_haptic"))
    extra = tuned.iloc[[0]].assign(learner="ppo")  # a learner the block does not show
    pd.concat([tuned[keep], extra]).to_csv(tables / "tuned_comparison.csv", index=False)
    ratios = pd.read_csv(tables / "haptic_ratios.csv")
    ratios = ratios[~((ratios.learner == "reinforce") & (ratios.haptic_weight > 4))]
    ratios.to_csv(tables / "haptic_ratios.csv", index=False)
    block = numbers_block(record)
    reinforce = [line for line in block.splitlines() if line.startswith("| REINFORCE |")]
    assert reinforce[0].endswith("| – |")  # the tuned table's missing visual-haptic cell
    assert all(line.endswith("| – |") for line in reinforce[1:])  # claim 2 at w = 4.34
    assert "| ppo |" not in block and "PPO" not in block


def test_a_readme_without_its_markers_is_a_clear_error():
    with pytest.raises(ValueError, match="put both markers back"):
        render("# pushpath\n", COMMITTED_RESULTS)
    text = f"a\n{START}\nold\n{END}\nb\n"
    rendered = render(text, COMMITTED_RESULTS)
    assert rendered.startswith(f"a\n{START}\n") and rendered.endswith(f"\n{END}\nb\n")
    assert "old" not in rendered
