"""Notebook 08's step: the committed path study read, drawn and answered."""

from __future__ import annotations

import json

import matplotlib
import pytest

from pushpath.config import ConfigFamily
from pushpath.results import Results
from pushpath.runs import COMMITTED_RESULTS
from pushpath.steps import paths

matplotlib.use("Agg")


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = Results(tmp_path_factory.mktemp("paths"), COMMITTED_RESULTS)
    return out, paths.run(ConfigFamily([]), out)


def test_it_reads_the_committed_record_and_writes_its_numbers(written):
    out, result = written
    assert result.folder == COMMITTED_RESULTS / "paths"
    numbers = json.loads((out.root / "metrics" / "paths_in_physics.json").read_text())
    assert numbers["best_straight_r_stepV_deg"] == result.straight_deg
    assert 0 < numbers["apriltag_mean_error_deg"] < numbers["apriltag_max_error_deg"] < 1
    assert numbers["timestep_s"] == 0.002 and numbers["timestep_error_at_straight_deg"] > 0


def test_every_figure_is_drawn_from_the_record(written):
    out, _ = written
    figures = paths.figures(out)
    assert sorted(figures) == [
        "paths_dependence",
        "paths_learning",
        "paths_search",
        "paths_timestep",
    ]
    for figure in figures.values():
        assert all(ax.get_title() for ax in figure.axes if ax.get_label() != "<colorbar>")


def test_the_answers_quote_the_record(written):
    _, result = written
    text = paths.answers(result)
    assert f"{result.straight_deg:.2f} deg" in text
    assert f"{result.headline['search_episodes']} physics episodes" in text
    assert text.count("\n- ") == len(result.learning)  # one line per arm and condition


def test_a_missing_record_names_the_command(tmp_path, monkeypatch):
    monkeypatch.setattr(paths, "COMMITTED_RESULTS", tmp_path / "committed")
    with pytest.raises(paths.MissingPathStudy, match="run `pushpath paths`"):
        paths.record_folder(Results(tmp_path / "out", tmp_path / "in"))
