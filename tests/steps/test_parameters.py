"""Notebook 00's step: the study's tables beside the composed config."""

from __future__ import annotations

import pandas as pd
import pytest

from pushpath.config import ConfigFamily
from pushpath.results import Results
from pushpath.steps import parameters


@pytest.fixture(scope="module")
def default():
    return parameters.parameter_table(ConfigFamily())


def test_defaults_match_every_study_value(default):
    assert len(default) == 27 and default.matches.all()
    assert set(default.table) == {
        "reinforce",
        "nac",
        "reward visual",
        "reward visual_haptic",
        "density push grid",
    }
    k = default.set_index(["table", "config_key"]).composed
    assert k[("reward visual_haptic", "reward.k[1]")] == 0.01


def test_an_agent_override_reaches_only_the_selected_agent(tmp_path):
    out = Results(tmp_path, tmp_path)
    result = parameters.run(ConfigFamily(["agent.sigma=0.3"]), out)
    assert result.differing[["table", "config_key"]].values.tolist() == [
        ["reinforce", "agent.sigma"]
    ]
    written = pd.read_csv(tmp_path / "tables" / "parameters.csv")
    assert len(written) == 27 and (~written.matches).sum() == 1
    assert result.verdict().splitlines()[0] == "1 of 27 parameters differ from the study:"
    assert parameters.figures(out) == {}


def test_verdict_when_all_match(default):
    assert parameters.ParametersResult(default).verdict() == (
        "All 27 parameters equal the study's values."
    )
