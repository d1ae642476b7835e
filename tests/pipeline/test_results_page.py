"""docs/results.md is generated from results/, never typed, and follows the record."""

from __future__ import annotations

import shutil

import pandas as pd
import pytest

from pushpath.pipeline.results_page import RESULTS_PAGE, results_page, write_results_page
from pushpath.runs import COMMITTED_RESULTS


@pytest.fixture
def record(tmp_path):
    """A copy of the committed record's tables and metrics (what the page reads)."""
    copy = tmp_path / "results"
    for part in ("tables", "metrics", "sweep/tables"):
        shutil.copytree(COMMITTED_RESULTS / part, copy / part)
    return copy


def test_the_committed_page_is_the_one_the_committed_record_generates():
    assert RESULTS_PAGE.read_text() == results_page(COMMITTED_RESULTS, "../results/figures"), (
        "docs/results.md is stale or was edited by hand: `pushpath results-page` regenerates it"
    )


def test_a_changed_table_changes_the_page(record):
    before = results_page(record)
    summary = pd.read_csv(record / "tables" / "comparison_summary.csv")
    row = (summary.criterion == "task_outcome") & (summary.label == "REINFORCE visual")
    summary.loc[row, "learned"] = 0.5
    summary.to_csv(record / "tables" / "comparison_summary.csv", index=False)
    after = results_page(record)
    assert before != after
    assert "| REINFORCE visual | 30 | 50% |" in after
    assert "| REINFORCE visual | 30 | 50% |" not in before


def test_a_section_whose_files_the_run_did_not_write_says_so(record):
    shutil.rmtree(record / "sweep")
    (record / "tables" / "robustness_verdicts.csv").unlink()
    page = results_page(record)
    assert "Not in this run (sweep/tables/sweep_verdicts.csv was not written)." in page
    assert "Not in this run (tables/robustness_verdicts.csv was not written)." in page
    assert "## The claims" in page and "| NAC faster than REINFORCE |" in page


def test_images_link_to_the_run_figures_from_where_the_page_is_written(tmp_path):
    page = write_results_page(COMMITTED_RESULTS, tmp_path / "nested" / "results.md").read_text()
    links = [line for line in page.splitlines() if line.startswith("![")]
    assert links
    for line in links:
        target = line[line.index("](") + 2 : -1]
        assert (tmp_path / "nested" / target).resolve().is_file()
