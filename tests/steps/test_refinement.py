"""Notebook 09's step: the committed refinement record read, drawn and answered."""

from __future__ import annotations

import json

import matplotlib
import pytest

from pushpath.config import ConfigFamily
from pushpath.results import Results
from pushpath.runs import COMMITTED_RESULTS
from pushpath.steps import refinement

matplotlib.use("Agg")


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = Results(tmp_path_factory.mktemp("refinement"), COMMITTED_RESULTS)
    return out, refinement.run(ConfigFamily([]), out)


def test_it_writes_each_designs_last_round(written):
    out, result = written
    numbers = json.loads((out.root / "metrics" / "refinement_record.json").read_text())
    last = {(r["design"], r["arm"]): r for r in numbers["last_rounds"]}
    assert {d for d, _ in last} == {"loop", "blind"}
    loop_rounds = result.rounds[result.rounds["design"] == "loop"]
    for (design, _), row in last.items():
        assert row["pushes_fitted"] == loop_rounds["pushes_fitted"].max(), design


def test_the_figures_are_the_commands_own(written):
    """The step draws with the command's function, from the command's files: the same PNGs."""
    out, _ = written
    for name, figure in refinement.figures(out).items():
        drawn = out.figure(figure, name).read_bytes()
        assert drawn == (COMMITTED_RESULTS / "refinement" / "figures" / f"{name}.png").read_bytes()


def test_the_answer_quotes_the_record(written):
    _, result = written
    text = refinement.answers(result)
    assert f"{result.headline['best_straight']['r_stepV']:.2f} deg" in text
    assert text.count("\n- ") == result.arms["arm"].nunique()


def test_a_missing_record_names_the_command(tmp_path, monkeypatch):
    monkeypatch.setattr(refinement, "COMMITTED_RESULTS", tmp_path / "committed")
    with pytest.raises(refinement.MissingRefinement, match="run `pushpath refine`"):
        refinement.record_folder(Results(tmp_path / "out", tmp_path / "in"))
